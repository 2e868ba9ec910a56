# SPDX-License-Identifier: Apache-2.0
# The task layer's unit tests, and its supervisor and calibration task on the simulator: those drive their cycles
# through app::run_control_loop (hfpc_app_lib), the loop that run, tare and calibration use.
hfpc_add_test(test_supervisor SOURCES test_supervisor.cpp test_supervisor_sim.cpp LIBS hfpc_app_lib)
hfpc_add_test(test_calibration_task SOURCES test_calibration_task.cpp LIBS hfpc_app_lib)
hfpc_add_test(test_approach_path SOURCES test_approach_path.cpp LIBS hfpc_task hfpc_sim hfpc_model)
hfpc_add_test(test_contact_task_input SOURCES test_contact_task_input.cpp LIBS hfpc_task)
