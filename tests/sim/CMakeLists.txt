# SPDX-License-Identifier: Apache-2.0
hfpc_add_test(test_sim SOURCES test_world.cpp test_contact.cpp test_sensor_render.cpp test_force_loop.cpp test_contact_filter.cpp
              test_logged_state.cpp
              LIBS hfpc_sim hfpc_model)
target_link_libraries(test_sim PRIVATE mujoco::mujoco)
hfpc_add_test(test_sim_faults SOURCES test_faults.cpp LIBS hfpc_sim hfpc_model)
target_link_libraries(test_sim_faults PRIVATE mujoco::mujoco)
hfpc_add_test(test_sim_plant SOURCES test_plant.cpp LIBS hfpc_sim hfpc_model)
target_link_libraries(test_sim_plant PRIVATE mujoco::mujoco)
hfpc_add_test(test_sim_softhand SOURCES test_softhand.cpp LIBS hfpc_sim hfpc_model)
target_link_libraries(test_sim_softhand PRIVATE mujoco::mujoco)
