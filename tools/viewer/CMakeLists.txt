# gridshadow-view: the interactive viewer (GLFW window, imgui HUD). Its logic lives in small
# files by concept; main.cpp only parses the command line.
find_package(PkgConfig REQUIRED)
# Debian's libimgui.a already holds the GLFW and OpenGL 3 backends (docs/design.md §8). Imported
# pkg-config targets make their include folders SYSTEM, so imgui's and GLFW's headers bring no
# warnings into ours.
pkg_check_modules(GRIDSHADOW_VIEW_IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GRIDSHADOW_VIEW_GLFW REQUIRED IMPORTED_TARGET glfw3)
find_package(CLI11 CONFIG REQUIRED)

add_executable(gridshadow-view
  accumulator.cpp
  grid_overlay.cpp
  hud.cpp
  image_display.cpp
  key_bindings.cpp
  main.cpp
  orbit_camera.cpp
  scene_job.cpp
  screenshot.cpp
  viewer_app.cpp
  viewer_input.cpp
  viewer_options.cpp
)
target_link_libraries(gridshadow-view PRIVATE
  gridshadow_tools CLI11::CLI11 PkgConfig::GRIDSHADOW_VIEW_IMGUI PkgConfig::GRIDSHADOW_VIEW_GLFW
  ${CMAKE_DL_LIBS} gridshadow_warnings)
# The default input and the shaders R reloads come from the source tree the viewer was built
# from, so it works from any directory.
target_compile_definitions(gridshadow-view PRIVATE GRIDSHADOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
