// SPDX-License-Identifier: Apache-2.0
#pragma once
// A whole text file as a string, for the tests that read back what hfpc wrote (empty when it cannot be read).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace hfpc::test {

inline std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace hfpc::test
