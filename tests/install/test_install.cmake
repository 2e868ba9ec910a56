# SPDX-License-Identifier: Apache-2.0
# cmake --install into a clean prefix, then, from that prefix moved elsewhere (it is relocatable): the installed
# binary finds its data beside itself without HFPC_DATA_DIR, and examples/ configures with find_package(hfpc),
# builds against the installed headers and libraries, and runs. Usage:
#   cmake -DBINARY_DIR=build -DSOURCE_DIR=. -DWORK_DIR=build/install-test [-DLAUNCHER=ccache] -P test_install.cmake
cmake_minimum_required(VERSION 3.25)

function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${what} failed (${result}):\n${output}")
  endif()
  set(step_output "${output}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
run_step("cmake --install" ${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${WORK_DIR}/prefix)
file(RENAME ${WORK_DIR}/prefix ${WORK_DIR}/moved)
set(prefix ${WORK_DIR}/moved)
foreach(installed bin/hfpc include/control/hybrid_controller.hpp share/hfpc/models/lwr4plus.urdf
                  share/hfpc/scenarios/press_button.yaml lib/cmake/hfpc/hfpcConfig.cmake)
  if(NOT EXISTS ${prefix}/${installed})
    message(FATAL_ERROR "not installed: ${installed}")
  endif()
endforeach()

run_step("the installed hfpc model-check" ${CMAKE_COMMAND} -E env --unset=HFPC_DATA_DIR ${prefix}/bin/hfpc model-check)
if(NOT step_output MATCHES "palm")
  message(FATAL_ERROR "model-check printed no palm frame:\n${step_output}")
endif()
run_step("the installed hfpc config --dump" ${CMAKE_COMMAND} -E env --unset=HFPC_DATA_DIR ${prefix}/bin/hfpc config
         --dump ${prefix}/share/hfpc/scenarios/drag_ruler.yaml)
# A wrong HFPC_DATA_DIR is bad input (exit 2), not a silent fallback.
execute_process(COMMAND ${CMAKE_COMMAND} -E env HFPC_DATA_DIR=${WORK_DIR}/nowhere ${prefix}/bin/hfpc model-check
                RESULT_VARIABLE result OUTPUT_QUIET ERROR_QUIET)
if(NOT result EQUAL 2)
  message(FATAL_ERROR "hfpc with HFPC_DATA_DIR pointing nowhere exited ${result}, not 2")
endif()

set(launcher)
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run_step("configuring examples/ with find_package(hfpc)" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B
         ${WORK_DIR}/example -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release ${launcher})
run_step("building examples/" ${CMAKE_COMMAND} --build ${WORK_DIR}/example -j2)
run_step("running the example" ${CMAKE_COMMAND} -E env --unset=HFPC_DATA_DIR ${WORK_DIR}/example/press_example)
if(NOT step_output MATCHES "largest force error in the windows: -?[0-9.]+ N")
  message(FATAL_ERROR "the example printed no force error:\n${step_output}")
endif()
message(STATUS "install + find_package(hfpc) + example: ok\n${step_output}")
file(REMOVE_RECURSE ${WORK_DIR})
