# SPDX-License-Identifier: Apache-2.0
# Layer 'sim': the MuJoCo world behind an FRI-like torque interface (docs/sim.md). May use 'model'; 'control'
# and 'sensing' never include it.
find_package(PNG REQUIRED)
find_library(HFPC_OSMESA_LIBRARY OSMesa REQUIRED)
find_library(HFPC_TINYXML_LIBRARY tinyxml REQUIRED)
add_library(hfpc_sim world_config.cpp mjcf_builder.cpp mjcf_hand.cpp mjcf_scene.cpp ft_sensor_model.cpp simulated_robot.cpp simulated_robot_truth.cpp palm_down_ik.cpp
                     offscreen_renderer.cpp fault_injection.cpp contact_filter.cpp softhand.cpp)
target_include_directories(hfpc_sim PUBLIC $<BUILD_INTERFACE:${HFPC_SOURCE_DIR}/src> $<INSTALL_INTERFACE:include>)
target_link_libraries(hfpc_sim PUBLIC hfpc_model hfpc_signal mujoco::mujoco PRIVATE PNG::PNG ${HFPC_OSMESA_LIBRARY} ${HFPC_TINYXML_LIBRARY}
                                                                        hfpc_strict_warnings)
# Re-rendering a run from its log (hfpc replay).
target_sources(hfpc_sim PRIVATE logged_state.cpp)
# The interactive window of `hfpc view` (GLFW), linked into the hfpc binary only; not installed as a library.
if(HFPC_BUILD_VIEWER AND glfw3_FOUND)
  add_library(hfpc_sim_viewer STATIC window_viewer.cpp)
  target_link_libraries(hfpc_sim_viewer PUBLIC hfpc_sim PRIVATE glfw hfpc_strict_warnings)
endif()
