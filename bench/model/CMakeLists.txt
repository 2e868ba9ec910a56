# SPDX-License-Identifier: Apache-2.0
hfpc_add_bench(bench_model SOURCES bench_model.cpp LIBS hfpc_model hfpc_kdl_route)
