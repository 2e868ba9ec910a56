# SPDX-License-Identifier: Apache-2.0
# A program built against an installed hfpc: cmake -S examples -B build-example -DCMAKE_PREFIX_PATH=<prefix>
# (tests/install/test_install.cmake does this in a clean prefix).
cmake_minimum_required(VERSION 3.25)
project(hfpc_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(hfpc 0.1 REQUIRED)
add_executable(press_example press_example.cpp)
target_link_libraries(press_example PRIVATE hfpc::hfpc_app_lib)
target_compile_definitions(press_example PRIVATE HFPC_EXAMPLE_DATA_DIR="${hfpc_DATA_DIR}")
