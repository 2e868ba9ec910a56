# SPDX-License-Identifier: Apache-2.0
# Closed-loop tests of the control layer in the MuJoCo world (issue 4): tests may wire sim to control. The rigs
# drive their cycles through app::run_control_loop (hfpc_app_lib).
hfpc_add_test(test_control_sim_hybrid SOURCES test_hybrid_sim.cpp LIBS hfpc_app_lib)
target_link_libraries(test_control_sim_hybrid PRIVATE mujoco::mujoco)
hfpc_add_test(test_control_sim_approach SOURCES test_approach_sim.cpp LIBS hfpc_app_lib)
hfpc_add_test(test_control_sim_clearance SOURCES test_link_clearance_sim.cpp LIBS hfpc_app_lib)
target_link_libraries(test_control_sim_clearance PRIVATE mujoco::mujoco)
