# Fuzz targets: one per mesh format (the scan in memory, then the whole preprocess path on a file),
# one for glTF through assimp (the import path on a .glb) and one for the .gsg reader. Every build gets a replay executable per target that runs its
# committed corpus (corpus/<target>/) through LLVMFuzzerTestOneInput without libFuzzer, as a CTest
# test; with -DGRIDSHADOW_FUZZ=ON (clang, its own build directory) the libFuzzer executables
# gridshadow_fuzz_<target> are built too (target gridshadow_fuzz_targets). See docs/errors.md.
set(GRIDSHADOW_FUZZ_MESH_FORMATS obj off ply stl)

add_custom_target(gridshadow_fuzz_targets)
# Every replay executable, for tools/test_asan.sh.
add_custom_target(gridshadow_fuzz_replays)

function(gridshadow_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;DEFINITIONS" ${ARGN})
  add_executable(gridshadow_fuzz_replay_${name} ${ARG_SOURCES} replay_main.cpp)
  add_dependencies(gridshadow_fuzz_replays gridshadow_fuzz_replay_${name})
  target_link_libraries(gridshadow_fuzz_replay_${name} PRIVATE ${ARG_LIBRARIES} gridshadow_warnings)
  target_compile_definitions(gridshadow_fuzz_replay_${name} PRIVATE ${ARG_DEFINITIONS})
  add_test(NAME fuzz_replay_${name}
           COMMAND gridshadow_fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  if(GRIDSHADOW_FUZZ)
    add_executable(gridshadow_fuzz_${name} ${ARG_SOURCES})
    target_link_libraries(gridshadow_fuzz_${name} PRIVATE ${ARG_LIBRARIES} gridshadow_warnings)
    target_compile_definitions(gridshadow_fuzz_${name} PRIVATE ${ARG_DEFINITIONS})
    target_link_options(gridshadow_fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(gridshadow_fuzz_targets gridshadow_fuzz_${name})
  endif()
endfunction()

foreach(format IN LISTS GRIDSHADOW_FUZZ_MESH_FORMATS)
  gridshadow_add_fuzz_target(${format} SOURCES fuzz_mesh.cpp LIBRARIES gridshadow_preprocess
                             DEFINITIONS GRIDSHADOW_FUZZ_FORMAT=${format})
endforeach()
gridshadow_add_fuzz_target(gsg SOURCES fuzz_gsg.cpp LIBRARIES gridshadow_trace)
gridshadow_add_fuzz_target(gltf SOURCES fuzz_gltf.cpp LIBRARIES gridshadow_preprocess)
