# cmake --install: public headers, the static libraries, the shaders, the tools and the CMake
# package (find_package(gridshadow CONFIG COMPONENTS runtime preprocess)). The runtime's targets
# go in one export set, the preprocess component's in another, so a runtime-only install
# (-DGRIDSHADOW_BUILD_PREPROCESS=OFF) is a complete package too.
include(CMakePackageConfigHelpers)

set(GRIDSHADOW_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/gridshadow)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/gridshadow DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
if(NOT GRIDSHADOW_BUILD_PREPROCESS)
  install(CODE "file(REMOVE \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_INCLUDEDIR}/gridshadow/build.hpp\")")
endif()
install(FILES ${PROJECT_BINARY_DIR}/include/gridshadow/config.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gridshadow)
# The shaders are embedded in the library; the files are for reading and for --shader-dir.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/shaders/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gridshadow/shaders)

install(TARGETS gridshadow_warnings gridshadow_base gridshadow_format gridshadow_trace gridshadow_glad gridshadow_gl
        gridshadow_runtime
        EXPORT gridshadow-runtime-targets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT gridshadow-runtime-targets NAMESPACE gridshadow:: DESTINATION ${GRIDSHADOW_CMAKE_DIR})
if(GRIDSHADOW_BUILD_PREPROCESS)
  install(TARGETS gridshadow_preprocess EXPORT gridshadow-preprocess-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT gridshadow-preprocess-targets NAMESPACE gridshadow:: DESTINATION ${GRIDSHADOW_CMAKE_DIR})
  install(TARGETS gridshadow-preprocess gridshadow-render gridshadow-check gridshadow-view gridshadow-teapot gridshadow-scenes
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  if(TARGET gridshadow-bench)  # where Embree was found
    install(TARGETS gridshadow-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gridshadowConfig.cmake.in
  ${PROJECT_BINARY_DIR}/gridshadowConfig.cmake INSTALL_DESTINATION ${GRIDSHADOW_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gridshadowConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gridshadowConfig.cmake ${PROJECT_BINARY_DIR}/gridshadowConfigVersion.cmake
        DESTINATION ${GRIDSHADOW_CMAKE_DIR})
