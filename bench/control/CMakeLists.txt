# SPDX-License-Identifier: Apache-2.0
hfpc_add_bench(bench_control SOURCES bench_control.cpp LIBS hfpc_control hfpc_model hfpc_kdl_route)
