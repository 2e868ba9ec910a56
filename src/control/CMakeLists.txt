# SPDX-License-Identifier: Apache-2.0
# Layer 'control': hybrid impedance control, operational-space inner loop, approach controller (depends on model).
add_library(hfpc_control status.cpp operational_space.cpp hybrid_controller.cpp hybrid_controller_config.cpp approach_controller.cpp
                         disturbance_observer.cpp contact_stiffness.cpp)
target_include_directories(hfpc_control PUBLIC $<BUILD_INTERFACE:${HFPC_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_link_libraries(hfpc_control PUBLIC hfpc_model hfpc_signal PRIVATE hfpc_strict_warnings)
