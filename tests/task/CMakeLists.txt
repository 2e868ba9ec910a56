# SPDX-License-Identifier: Apache-2.0
hfpc_add_test(test_supervisor SOURCES test_supervisor.cpp test_supervisor_sim.cpp LIBS hfpc_task hfpc_sim hfpc_model)
hfpc_add_test(test_calibration_task SOURCES test_calibration_task.cpp LIBS hfpc_task hfpc_sim hfpc_model)
hfpc_add_test(test_approach_path SOURCES test_approach_path.cpp LIBS hfpc_task hfpc_sim hfpc_model)
