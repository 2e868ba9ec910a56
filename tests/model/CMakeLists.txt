hfpc_add_test(test_model SOURCES test_kdl_crosscheck.cpp LIBS hfpc_model hfpc_kdl)
