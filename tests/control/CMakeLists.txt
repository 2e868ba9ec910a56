# SPDX-License-Identifier: Apache-2.0
hfpc_add_test(test_control_unit SOURCES test_control_unit.cpp test_dual_force.cpp LIBS hfpc_control hfpc_model)
hfpc_add_test(test_control_closed_loop SOURCES test_control_closed_loop.cpp LIBS hfpc_control hfpc_model)
hfpc_add_test(test_force_loop_model SOURCES test_force_loop_model.cpp LIBS hfpc_control hfpc_model)
hfpc_add_test(test_kdl_route SOURCES test_kdl_route.cpp LIBS hfpc_control hfpc_model hfpc_kdl_route)
hfpc_add_test(test_disturbance_observer SOURCES test_disturbance_observer.cpp LIBS hfpc_control hfpc_model)
