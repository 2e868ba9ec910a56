# SPDX-License-Identifier: Apache-2.0
# hfpc_add_bench(NAME SOURCES... LIBS libs...): one Google Benchmark binary under build/bench/.
function(hfpc_add_bench name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark benchmark::benchmark_main hfpc_warnings)
  target_compile_definitions(${name} PRIVATE HFPC_SOURCE_DIR="${HFPC_SOURCE_DIR}")
  # tests/support/robot_files.hpp: the robot description, named once for the tests and the benchmarks
  target_include_directories(${name} PRIVATE ${HFPC_SOURCE_DIR}/tests)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()

file(GLOB HFPC_BENCH_LAYERS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(layer_dir ${HFPC_BENCH_LAYERS})
  if(IS_DIRECTORY ${layer_dir} AND EXISTS ${layer_dir}/CMakeLists.txt)
    add_subdirectory(${layer_dir})
  endif()
endforeach()
