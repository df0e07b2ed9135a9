# gridshadow_embed_files(<target>
#     NAMESPACE <C++ namespace, e.g. gridshadow::shaders>
#     BASENAME  <stem of the generated files, e.g. embedded_shaders>
#     FILES     <file>...)
#
# Embeds the text of each file into <target> at build time, so executables find their shaders from
# any working directory (docs/design.md §6). Generates <BASENAME>.hpp and <BASENAME>.cpp in the
# current binary directory, adds the .cpp to <target>'s sources and the directory to its PUBLIC
# include path. The header declares, inside NAMESPACE:
#
#   /// Text of the embedded file called `name` (file name only, no directories), or nullopt.
#   std::optional<std::string_view> embedded_file(std::string_view name);
#   /// Names of all embedded files, sorted.
#   std::span<const std::string_view> embedded_file_names();
#
# Files are keyed by their file name, so names must be unique within one call. Contents are
# emitted as escaped bytes (not raw string literals), so any byte sequence survives, including
# `)"`, NUL and CR. The generated sources are rebuilt whenever one of the files changes.
# The generator runs in CMake script mode, so no tool beyond CMake is needed.
# Pass the result to gridshadow::load_shader_text (shader_loader.hpp) to allow reloading from disk.

set(GRIDSHADOW_EMBED_FILES_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/embed_files_generate.cmake
    CACHE INTERNAL "cmake -P script behind gridshadow_embed_files")

function(gridshadow_embed_files target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "NAMESPACE;BASENAME" "FILES")
  if(arg_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "gridshadow_embed_files: unknown arguments: ${arg_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT arg_NAMESPACE OR NOT arg_BASENAME)
    message(FATAL_ERROR "gridshadow_embed_files: NAMESPACE and BASENAME are required")
  endif()
  if(NOT arg_NAMESPACE MATCHES "^[A-Za-z_][A-Za-z0-9_]*(::[A-Za-z_][A-Za-z0-9_]*)*$")
    message(FATAL_ERROR "gridshadow_embed_files: '${arg_NAMESPACE}' is not a C++ namespace")
  endif()

  set(absolute_files "")
  set(names "")
  foreach(file IN LISTS arg_FILES)
    cmake_path(ABSOLUTE_PATH file BASE_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
               NORMALIZE OUTPUT_VARIABLE absolute)
    if(NOT EXISTS ${absolute})
      message(FATAL_ERROR "gridshadow_embed_files: ${absolute} does not exist")
    endif()
    cmake_path(GET absolute FILENAME name)
    if(name IN_LIST names)
      message(FATAL_ERROR "gridshadow_embed_files: two files are called '${name}'")
    endif()
    list(APPEND names ${name})
    list(APPEND absolute_files ${absolute})
  endforeach()

  list(JOIN names ", " names_text)
  set(header ${CMAKE_CURRENT_BINARY_DIR}/${arg_BASENAME}.hpp)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/${arg_BASENAME}.cpp)
  # Files travel as trailing arguments (CMAKE_ARGV<n>) so paths with ';' need no escaping.
  add_custom_command(
    OUTPUT ${header} ${source}
    COMMAND ${CMAKE_COMMAND} -DHEADER=${header} -DSOURCE=${source} -DNAMESPACE=${arg_NAMESPACE}
            -P ${GRIDSHADOW_EMBED_FILES_SCRIPT} ${absolute_files}
    DEPENDS ${absolute_files} ${GRIDSHADOW_EMBED_FILES_SCRIPT}
    COMMENT "Embedding ${names_text} into ${arg_BASENAME}.cpp"
    VERBATIM)
  target_sources(${target} PRIVATE ${source} ${header})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()
