hfpc_add_test(test_app_sweep SOURCES test_sweep.cpp LIBS hfpc_app_lib)
add_dependencies(test_app_sweep hfpc)
target_compile_definitions(test_app_sweep PRIVATE HFPC_BINARY="$<TARGET_FILE:hfpc>")

hfpc_add_test(test_fuzz_regressions SOURCES test_fuzz_regressions.cpp LIBS hfpc_io)
