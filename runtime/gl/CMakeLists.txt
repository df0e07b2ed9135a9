# gridshadow_gl: GL loader, context backends (OSMesa, EGL, GLFW), shader programs, offscreen
# framebuffers, GPU timers and the .npy/.png writers. Needs GL, GLM, fmt and stb only
# (docs/design.md §1: no CGAL/OpenMesh in runtime/).

find_package(PkgConfig REQUIRED)
if(GRIDSHADOW_OSMESA)
  pkg_check_modules(GRIDSHADOW_OSMESA REQUIRED IMPORTED_TARGET osmesa)
endif()
pkg_check_modules(GRIDSHADOW_EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GRIDSHADOW_GLFW REQUIRED IMPORTED_TARGET glfw3)

include(${CMAKE_CURRENT_SOURCE_DIR}/embed_files.cmake)

# --- glad2 loader, generated offline at build time --------------------------------------------
# --reproducible makes glad use the Khronos XML it ships with instead of downloading the latest,
# so the build never touches the network and the output only changes with the glad package.
find_program(GRIDSHADOW_GLAD_EXECUTABLE glad REQUIRED
  DOC "glad2 generator (Debian package python3-glad)")
set(GRIDSHADOW_GLAD_API "gl:core=4.5" CACHE STRING "glad --api value for the generated GL loader")
# Only the extensions the runtime may query; all of them would make gl.h four times larger.
set(GRIDSHADOW_GLAD_EXTENSIONS
  "GL_KHR_debug,GL_ARB_debug_output,GL_ARB_parallel_shader_compile,GL_ARB_shader_clock,GL_ARB_gpu_shader_int64,GL_EXT_texture_filter_anisotropic,GL_NVX_gpu_memory_info,GL_ATI_meminfo"
  CACHE STRING "Comma-separated GL extensions the generated glad loader knows")

set(glad_dir ${CMAKE_CURRENT_BINARY_DIR}/glad)
add_custom_command(
  OUTPUT ${glad_dir}/include/glad/gl.h ${glad_dir}/include/KHR/khrplatform.h ${glad_dir}/src/gl.c
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${glad_dir}
  COMMAND ${GRIDSHADOW_GLAD_EXECUTABLE} --reproducible --quiet --api ${GRIDSHADOW_GLAD_API}
          --extensions ${GRIDSHADOW_GLAD_EXTENSIONS} --out-path ${glad_dir} c
  COMMAND ${CMAKE_COMMAND} -DGLAD_DIR=${glad_dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/glad_private.cmake
  DEPENDS ${CMAKE_CURRENT_LIST_FILE} ${CMAKE_CURRENT_SOURCE_DIR}/glad_private.cmake
  COMMENT "Generating the glad GL loader (${GRIDSHADOW_GLAD_API})"
  VERBATIM)
add_library(gridshadow_glad STATIC ${glad_dir}/src/gl.c)
set_target_properties(gridshadow_glad PROPERTIES LINKER_LANGUAGE C POSITION_INDEPENDENT_CODE ON)
# SYSTEM: users see glad's header but not its warnings.
# Only in the build tree: an installed gridshadow never puts its (prefixed, private) glad header
# on a caller's include path.
target_include_directories(gridshadow_glad SYSTEM PUBLIC $<BUILD_INTERFACE:${glad_dir}/include>)
set_target_properties(gridshadow_glad PROPERTIES EXPORT_NAME glad)

# --- the runtime GL library -------------------------------------------------------------------
add_library(gridshadow_gl STATIC
  context_egl.cpp
  context_glfw.cpp
  $<IF:$<BOOL:${GRIDSHADOW_OSMESA}>,context_osmesa.cpp,context_osmesa_absent.cpp>
  framebuffer.cpp
  gl_check.cpp
  gl_context.cpp
  gpu_timer.cpp
  shader_loader.cpp
  shader_program.cpp
)
target_include_directories(gridshadow_gl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(gridshadow_gl PROPERTIES EXPORT_NAME gl)
target_link_libraries(gridshadow_gl
  PUBLIC gridshadow_base gridshadow_glad
  PRIVATE PkgConfig::GRIDSHADOW_EGL PkgConfig::GRIDSHADOW_GLFW gridshadow_warnings)
if(GRIDSHADOW_OSMESA)
  target_link_libraries(gridshadow_gl PRIVATE PkgConfig::GRIDSHADOW_OSMESA)
endif()

# --- tiny shader set for the GL tests ---------------------------------------------------------
# Built only when something links it (the tests); the product shaders live in shaders/.
add_library(gridshadow_gl_test_shaders STATIC EXCLUDE_FROM_ALL)
gridshadow_embed_files(gridshadow_gl_test_shaders
  NAMESPACE gridshadow::test_shaders
  BASENAME embedded_test_shaders
  FILES
    test_shaders/common.glsl
    test_shaders/prelude.glsl
    test_shaders/triangle_ids.frag
    test_shaders/triangle_ids.vert
)
target_link_libraries(gridshadow_gl_test_shaders PRIVATE gridshadow_warnings)
# Lets the tests compare the embedded copies with the files on disk (shader reloading).
target_compile_definitions(gridshadow_gl_test_shaders INTERFACE
  GRIDSHADOW_GL_TEST_SHADER_DIR="${CMAKE_CURRENT_SOURCE_DIR}/test_shaders")
