# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
project(hfpc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HFPC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(HFPC_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(HFPC_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (needs clang; see scripts/fuzz)" OFF)
option(HFPC_WERROR "Treat the warnings of hfpc_warnings as errors on the project's own targets" ON)

# Dependencies: Debian 12 packages only (see README, "Dependencies").
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(orocos_kdl REQUIRED)
find_package(urdfdom REQUIRED)
find_package(mujoco REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
# `hfpc view`, the interactive MuJoCo window: only where GLFW is (Debian libglfw3-dev).
option(HFPC_BUILD_VIEWER "Build hfpc view, the interactive MuJoCo window (needs GLFW)" ON)
if(HFPC_BUILD_VIEWER)
  find_package(glfw3 3.3 QUIET)
  if(NOT glfw3_FOUND)
    message(STATUS "hfpc view is not built: GLFW not found (Debian package libglfw3-dev)")
  endif()
endif()

# KDL 1.5 defines variables, not a target: wrap them once.
add_library(hfpc_kdl INTERFACE)
target_include_directories(hfpc_kdl SYSTEM INTERFACE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(hfpc_kdl INTERFACE ${orocos_kdl_LIBRARIES} Eigen3::Eigen)

add_library(hfpc_urdfdom INTERFACE)
target_include_directories(hfpc_urdfdom SYSTEM INTERFACE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(hfpc_urdfdom INTERFACE ${urdfdom_LIBRARIES})

add_library(hfpc_warnings INTERFACE)
target_compile_options(hfpc_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(HFPC_WERROR)
  target_compile_options(hfpc_warnings INTERFACE -Werror)
endif()
# The libraries and the binary (src/) also keep shadowing, narrowing, sign changes and C casts out; the tests,
# benchmarks and fuzzers, written around GoogleTest's and libFuzzer's macros and signatures, keep the set above.
add_library(hfpc_strict_warnings INTERFACE)
target_compile_options(hfpc_strict_warnings INTERFACE -Wshadow -Wconversion -Wsign-conversion -Wold-style-cast)
target_link_libraries(hfpc_strict_warnings INTERFACE hfpc_warnings)

set(HFPC_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# Layers, one folder each; dependencies point one way (see README, "Layout").
add_subdirectory(src/signal)
add_subdirectory(src/model)
add_subdirectory(src/control)
add_subdirectory(src/sensing)
add_subdirectory(src/io)
add_subdirectory(src/sim)
add_subdirectory(src/task)
add_subdirectory(src/app)

# The build tree's data folder (app/data_dir.hpp): build/hfpc finds share/hfpc beside itself, as an installed
# <prefix>/bin/hfpc finds <prefix>/share/hfpc.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/hfpc)
foreach(data arms models scenarios)
  if(NOT EXISTS ${CMAKE_BINARY_DIR}/share/hfpc/${data})
    file(CREATE_LINK ${HFPC_SOURCE_DIR}/${data} ${CMAKE_BINARY_DIR}/share/hfpc/${data} SYMBOLIC)
  endif()
endforeach()

# cmake --install: the binary, the libraries and their headers, hfpcConfig.cmake (find_package(hfpc)), the models
# and the scenarios, under a relocatable prefix.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(HFPC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/hfpc)
set(HFPC_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/hfpc)
set(HFPC_EXPORTED_TARGETS hfpc_signal hfpc_model hfpc_control hfpc_sensing hfpc_io hfpc_sim hfpc_task hfpc_app_lib
                          hfpc_urdfdom hfpc_warnings hfpc_strict_warnings)
install(TARGETS hfpc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${HFPC_EXPORTED_TARGETS} EXPORT hfpcTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY arms models scenarios DESTINATION ${HFPC_INSTALL_DATADIR})
install(EXPORT hfpcTargets NAMESPACE hfpc:: DESTINATION ${HFPC_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/hfpcConfig.cmake.in ${CMAKE_BINARY_DIR}/hfpcConfig.cmake
                              INSTALL_DESTINATION ${HFPC_INSTALL_CMAKEDIR} PATH_VARS HFPC_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/hfpcConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/hfpcConfig.cmake ${CMAKE_BINARY_DIR}/hfpcConfigVersion.cmake
        DESTINATION ${HFPC_INSTALL_CMAKEDIR})

# KDL 1.5, the second library the tests and the benchmarks check this library's kinematics and dynamics against
# (tests/support/kdl_*.hpp); nothing under src/ uses it.
if(HFPC_BUILD_TESTS OR HFPC_BUILD_BENCH)
  add_library(hfpc_kdl_route STATIC tests/support/kdl_chain.cpp tests/support/kdl_cycle_terms.cpp)
  target_include_directories(hfpc_kdl_route PUBLIC ${HFPC_SOURCE_DIR}/tests)
  target_compile_definitions(hfpc_kdl_route PRIVATE HFPC_SOURCE_DIR="${HFPC_SOURCE_DIR}")
  target_link_libraries(hfpc_kdl_route PUBLIC hfpc_model hfpc_kdl PRIVATE hfpc_urdfdom hfpc_warnings)
endif()
if(HFPC_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(HFPC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(HFPC_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
