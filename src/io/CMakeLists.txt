# SPDX-License-Identifier: Apache-2.0
# Several files in this layer are written independently (config, logs, plots, calibration files): glob them.
file(GLOB HFPC_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(HFPC_IO_SOURCES)
  add_library(hfpc_io ${HFPC_IO_SOURCES})
  target_include_directories(hfpc_io PUBLIC $<BUILD_INTERFACE:${HFPC_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
  target_link_libraries(hfpc_io PUBLIC hfpc_model yaml-cpp nlohmann_json::nlohmann_json PRIVATE hfpc_strict_warnings)

  # io/version.hpp: PROJECT_VERSION, and the git description of the source tree captured at every build (the
  # header is rewritten only when it changed; "unknown" without git, never a failed build).
  set(HFPC_GENERATED_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
  add_custom_target(hfpc_git_describe
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${HFPC_SOURCE_DIR} -DOUTPUT=${HFPC_GENERATED_DIR}/hfpc_git_describe.hpp
            -P ${HFPC_SOURCE_DIR}/cmake/write_git_describe.cmake
    BYPRODUCTS ${HFPC_GENERATED_DIR}/hfpc_git_describe.hpp
    COMMENT "hfpc: git describe of the source tree"
    VERBATIM)
  add_dependencies(hfpc_io hfpc_git_describe)
  target_include_directories(hfpc_io PRIVATE ${HFPC_GENERATED_DIR})
  target_compile_definitions(hfpc_io PRIVATE HFPC_VERSION="${PROJECT_VERSION}")
endif()
