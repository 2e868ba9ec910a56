// SPDX-License-Identifier: Apache-2.0
#include "app/data_dir.hpp"

#include <cstdlib>
#include <string>
#include <system_error>
#include <vector>

namespace hfpc::app {

namespace {

constexpr const char* kUrdf = "arms/lwr4plus.yaml";  // the default arm: what marks a data folder

bool holds_data(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_regular_file(dir / kUrdf, ec);
}

}  // namespace

std::filesystem::path find_data_dir(const char* environment_value, const std::filesystem::path& exe_dir) {
  std::vector<std::filesystem::path> candidates;
  const bool from_environment = environment_value != nullptr && environment_value[0] != '\0';
  if (from_environment) {
    // An explicit folder is the only one looked at: a wrong HFPC_DATA_DIR is an error, not a fallback.
    const std::filesystem::path dir(environment_value);
    if (holds_data(dir)) return dir;
    throw DataDirError("HFPC_DATA_DIR=" + dir.string() + " holds no " + kUrdf);
  }
  candidates = {exe_dir / ".." / "share" / "hfpc", exe_dir / "share" / "hfpc"};
  std::string looked;
  for (const std::filesystem::path& dir : candidates) {
    if (holds_data(dir)) return dir.lexically_normal();
    looked += (looked.empty() ? "" : ", ") + dir.lexically_normal().string();
  }
  throw DataDirError("cannot find hfpc's data (" + std::string(kUrdf) + ") in " + looked +
                     "; set HFPC_DATA_DIR to the folder that holds arms/, models/ and scenarios/");
}

std::filesystem::path data_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return find_data_dir(std::getenv("HFPC_DATA_DIR"), ec ? std::filesystem::current_path() : exe.parent_path());
}

std::filesystem::path default_arm_path() { return data_dir() / kUrdf; }

}  // namespace hfpc::app
