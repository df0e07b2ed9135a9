# An application with its own glad (default, unprefixed names) linked beside gridshadow: no
# duplicate symbols, and both tables work in one process.
cmake_minimum_required(VERSION 3.25)
project(gridshadow_own_glad LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(gridshadow 0.1 CONFIG REQUIRED COMPONENTS runtime preprocess)
find_program(GLAD glad REQUIRED)
set(glad_dir ${CMAKE_CURRENT_BINARY_DIR}/glad)
execute_process(COMMAND ${GLAD} --reproducible --quiet --api gl:core=4.5 --out-path ${glad_dir} c
                COMMAND_ERROR_IS_FATAL ANY)
add_executable(own_glad main.cpp ${glad_dir}/src/gl.c)
target_include_directories(own_glad PRIVATE ${glad_dir}/include)
target_link_libraries(own_glad PRIVATE gridshadow::runtime gridshadow::preprocess)
