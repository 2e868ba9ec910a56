// SPDX-License-Identifier: Apache-2.0
#pragma once
#include <filesystem>
#include <iosfwd>

namespace hfpc::app {

/// Print the robot's frames, body masses and the joint-space inertia at a reference pose; 0 on success.
/// urdf_path empty: the URDF of the data folder's default arm (arms/lwr4plus.yaml).
int run_model_check(const std::filesystem::path& urdf_path, std::ostream& out);

}  // namespace hfpc::app
