# SPDX-License-Identifier: Apache-2.0
include(GoogleTest)

# Global operator new/delete that count heap allocations (tests/support/alloc_counter.hpp).
add_library(hfpc_alloc_counter STATIC support/alloc_counter.cpp)
target_include_directories(hfpc_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hfpc_alloc_counter PRIVATE hfpc_warnings)

# The unit tests of the layers (signal and up; not control_sim, app or the scenarios' end-to-end runs): what .ci/run
# builds and runs under ASan + UBSan (`cmake --build --preset debug-unit`, `ctest --preset debug-unit`). Every test
# binary of those folders joins it, so the build target and the test preset's label filter name the same layers.
set(HFPC_UNIT_TEST_LAYERS signal model control sensing io task sim)
add_custom_target(hfpc_unit_tests)

# hfpc_add_test(NAME SOURCES... LIBS libs...): one GoogleTest binary, registered test by test with ctest and
# labelled with its folder under tests/ (model, control, ..., scenarios), so that a preset can pick layers.
# SERIAL: ctest runs its tests alone (real-time exchanges between processes that a parallel load would disturb).
function(hfpc_add_test name)
  cmake_parse_arguments(ARG "SERIAL" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} hfpc_alloc_counter GTest::gtest GTest::gtest_main hfpc_warnings)
  target_compile_definitions(${name} PRIVATE HFPC_SOURCE_DIR="${HFPC_SOURCE_DIR}")
  get_filename_component(layer ${CMAKE_CURRENT_SOURCE_DIR} NAME)
  if(layer IN_LIST HFPC_UNIT_TEST_LAYERS)
    add_dependencies(hfpc_unit_tests ${name})
  endif()
  set(serial FALSE)
  if(ARG_SERIAL)
    set(serial TRUE)
  endif()
  # The data folder (app/data_dir.hpp) of a test binary, which lives in no share/hfpc of its own: the source tree.
  gtest_discover_tests(${name} WORKING_DIRECTORY ${HFPC_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS ${layer} RUN_SERIAL ${serial}
                                  ENVIRONMENT "HFPC_DATA_DIR=${HFPC_SOURCE_DIR}")
endfunction()

file(GLOB HFPC_TEST_LAYERS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(layer_dir ${HFPC_TEST_LAYERS})
  if(IS_DIRECTORY ${layer_dir} AND EXISTS ${layer_dir}/CMakeLists.txt)
    add_subdirectory(${layer_dir})
  endif()
endforeach()

# Licence and source headers (scripts/check_headers): the tree itself, and the checker on a made-up tree.
add_test(NAME check_headers COMMAND ${HFPC_SOURCE_DIR}/scripts/check_headers ${HFPC_SOURCE_DIR})
add_test(NAME check_headers_reports_missing_headers
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/headers/test_check_headers.sh ${HFPC_SOURCE_DIR}/scripts/check_headers)

# CHANGELOG.md has an entry for the version being built (Keep a Changelog: "## [x.y.z] - date").
add_test(NAME changelog_has_project_version
         COMMAND grep -q "^## \\[${PROJECT_VERSION}\\] - " ${HFPC_SOURCE_DIR}/CHANGELOG.md)

# Formatting (scripts/check_format), layering (scripts/check_layering) and sizes (scripts/check_sizes): the tree
# itself, and each checker on a made-up tree with a violation it must catch.
add_test(NAME check_format COMMAND ${HFPC_SOURCE_DIR}/scripts/check_format ${HFPC_SOURCE_DIR})
add_test(NAME check_format_reports_unformatted_files
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/checks/test_check_format.sh ${HFPC_SOURCE_DIR}/scripts/check_format)
add_test(NAME check_layering COMMAND ${HFPC_SOURCE_DIR}/scripts/check_layering ${HFPC_SOURCE_DIR})
add_test(NAME check_layering_reports_violations
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/checks/test_check_layering.sh ${HFPC_SOURCE_DIR}/scripts/check_layering)
# No robot's link named under src/ (issue 16: arms/*.yaml and their URDFs name them).
add_test(NAME check_arm_names COMMAND ${HFPC_SOURCE_DIR}/scripts/check_arm_names ${HFPC_SOURCE_DIR})
add_test(NAME check_arm_names_reports_link_names
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/checks/test_check_arm_names.sh ${HFPC_SOURCE_DIR}/scripts/check_arm_names)
add_test(NAME check_sizes COMMAND ${HFPC_SOURCE_DIR}/scripts/check_sizes ${HFPC_SOURCE_DIR})
add_test(NAME check_sizes_reports_long_files_and_functions
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/checks/test_check_sizes.sh ${HFPC_SOURCE_DIR}/scripts/check_sizes)

# cmake --install, find_package(hfpc) and examples/ built against the installed package in a clean, moved prefix;
# the installed binary finding its data beside itself (issue 15, item 8).
add_test(NAME install_find_package_example
         COMMAND ${CMAKE_COMMAND} -DBINARY_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${HFPC_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_BINARY_DIR}/install-test -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.cmake)
set_tests_properties(install_find_package_example PROPERTIES LABELS install TIMEOUT 1200)
