# SPDX-License-Identifier: Apache-2.0
# Layer 'signal': header-only signal filters below control and sim (includes nothing of hfpc).
add_library(hfpc_signal INTERFACE)
target_include_directories(hfpc_signal INTERFACE $<BUILD_INTERFACE:${HFPC_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_link_libraries(hfpc_signal INTERFACE Eigen3::Eigen)
