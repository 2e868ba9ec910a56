# SPDX-License-Identifier: Apache-2.0
# Layer 'sensing': F/T payload identification and contact-wrench compensation (report section 4). Depends on model only.
add_library(hfpc_sensing payload.cpp identification.cpp compensation.cpp calibration.cpp)
target_include_directories(hfpc_sensing PUBLIC $<BUILD_INTERFACE:${HFPC_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_link_libraries(hfpc_sensing PUBLIC hfpc_model PRIVATE hfpc_strict_warnings)
