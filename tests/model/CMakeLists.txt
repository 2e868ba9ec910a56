# SPDX-License-Identifier: Apache-2.0
hfpc_add_test(test_model
  SOURCES test_kdl_crosscheck.cpp test_kinematics.cpp test_dynamics.cpp test_zyz.cpp test_table_frame_inertia.cpp
          test_bad_urdf.cpp test_allocations.cpp test_require_enum_names.cpp test_random_chains.cpp
  LIBS hfpc_model hfpc_kdl_route hfpc_urdfdom)
