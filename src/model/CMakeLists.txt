# SPDX-License-Identifier: Apache-2.0
add_library(hfpc_model robot_model.cpp kinematics.cpp zyz.cpp collision_geometry.cpp arm_description.cpp)
target_include_directories(hfpc_model PUBLIC $<BUILD_INTERFACE:${HFPC_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_link_libraries(hfpc_model PUBLIC Eigen3::Eigen PRIVATE hfpc_urdfdom hfpc_strict_warnings)
