hfpc_add_test(test_supervisor SOURCES test_supervisor.cpp test_supervisor_sim.cpp LIBS hfpc_task hfpc_sim hfpc_model)
