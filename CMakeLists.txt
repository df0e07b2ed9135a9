cmake_minimum_required(VERSION 3.25)
project(gridshadow VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRIDSHADOW_BUILD_PREPROCESS "Build the CGAL/OpenMesh preprocessor and the tools that use it" ON)
option(GRIDSHADOW_BUILD_TESTS "Build the test suite (top-level builds only)" ${PROJECT_IS_TOP_LEVEL})
# OFF leaves Mesa's OSMesa (and the 100 MB of LLVM it loads) out of every binary, for a GPU
# machine that renders through EGL only (tools/device/); the tests need OSMesa, so OFF skips them.
option(GRIDSHADOW_OSMESA "Build the OSMesa backend (the default GL backend, and the tests' one)" ON)
option(GRIDSHADOW_BUILD_EXAMPLES "Build examples/ in the tree (the tests also build them against the installed package)" ${PROJECT_IS_TOP_LEVEL})
option(GRIDSHADOW_FUZZ "Build the libFuzzer targets in tests/fuzz with ASan and UBSan (clang only; use a separate build directory)" OFF)

if(GRIDSHADOW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GRIDSHADOW_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation and sanitizers for all our C++ code, so libFuzzer sees into the
  # libraries; the fuzz executables add -fsanitize=fuzzer (libFuzzer's main) at link time.
  add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:-fsanitize=fuzzer-no-link,address,undefined>"
                      "$<$<COMPILE_LANGUAGE:CXX>:-fno-sanitize-recover=undefined>"
                      "$<$<COMPILE_LANGUAGE:CXX>:-fno-omit-frame-pointer>")
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own code only; dependencies are included as SYSTEM.
add_library(gridshadow_warnings INTERFACE)
target_compile_options(gridshadow_warnings INTERFACE -Wall -Wextra -Wpedantic)
# The CPU must evaluate cell-box expressions exactly as written (no fused multiply-add),
# because the shader marks the same expressions `precise` (docs/design.md §2 C1).
target_compile_options(gridshadow_warnings INTERFACE -ffp-contract=off)

find_package(glm CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
include(GNUInstallDirs)

# What the umbrella header <gridshadow/gridshadow.hpp> may include.
if(GRIDSHADOW_BUILD_PREPROCESS)
  set(GRIDSHADOW_HAS_PREPROCESS_01 1)
else()
  set(GRIDSHADOW_HAS_PREPROCESS_01 0)
endif()
configure_file(include/gridshadow/config.hpp.in ${PROJECT_BINARY_DIR}/include/gridshadow/config.hpp @ONLY)

add_subdirectory(runtime)
if(GRIDSHADOW_BUILD_PREPROCESS)
  add_subdirectory(preprocess)
  add_subdirectory(tools)
endif()

include(cmake/install.cmake)

if(GRIDSHADOW_BUILD_EXAMPLES AND GRIDSHADOW_BUILD_PREPROCESS)
  add_subdirectory(examples/embed)
  add_subdirectory(examples/deferred)
endif()

if(GRIDSHADOW_BUILD_TESTS AND GRIDSHADOW_BUILD_PREPROCESS AND GRIDSHADOW_OSMESA)
  enable_testing()
  add_subdirectory(tests)
endif()
