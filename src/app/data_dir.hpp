// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where hfpc finds its data (arms/, models/, scenarios/), so that the binary can be moved and installed: the folder
// named by the environment variable HFPC_DATA_DIR; else <prefix>/share/hfpc beside an installed binary
// (<prefix>/bin/hfpc); else share/hfpc beside a build tree's binary (build/hfpc; CMake links it to the source
// tree's arms/, models/ and scenarios/).
#include <filesystem>
#include <stdexcept>

namespace hfpc::app {

/// The data folder found by the rule above; throws DataDirError naming every place it looked.
std::filesystem::path data_dir();

/// data_dir() / "arms" / "lwr4plus.yaml": the arm of the commands run without a scenario (`hfpc calibrate`,
/// `hfpc model-check`); a scenario names its own (`robot`).
std::filesystem::path default_arm_path();

/// The first of: $HFPC_DATA_DIR (when set and not empty), exe_dir/../share/hfpc, exe_dir/share/hfpc, that holds
/// arms/lwr4plus.yaml; throws DataDirError otherwise. The rule of data_dir(), for any executable folder.
std::filesystem::path find_data_dir(const char* environment_value, const std::filesystem::path& exe_dir);

class DataDirError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hfpc::app
