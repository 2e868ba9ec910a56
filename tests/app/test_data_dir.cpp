// SPDX-License-Identifier: Apache-2.0
// Where hfpc finds its data (app/data_dir.hpp), on made-up folders: HFPC_DATA_DIR first and alone, then
// <exe>/../share/hfpc (installed), then <exe>/share/hfpc (the build tree); nothing found names where it looked.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "app/data_dir.hpp"

namespace hfpc::app {
namespace {

namespace fs = std::filesystem;

fs::path with_model(const fs::path& data) {
  fs::create_directories(data / "arms");
  std::ofstream(data / "arms" / "lwr4plus.yaml") << "name: lwr4plus\n";
  return data;
}

TEST(DataDir, EnvironmentThenInstalledThenBuildTree) {
  const fs::path root = fs::temp_directory_path() / ("hfpc_test_data_dir_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path bin = root / "prefix" / "bin";
  fs::create_directories(bin);
  // Nothing yet: the error names both places.
  try {
    find_data_dir(nullptr, bin);
    ADD_FAILURE() << "no data folder, no error";
  } catch (const DataDirError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find((root / "prefix" / "share" / "hfpc").string()), std::string::npos) << what;
    EXPECT_NE(what.find((bin / "share" / "hfpc").string()), std::string::npos) << what;
    EXPECT_NE(what.find("HFPC_DATA_DIR"), std::string::npos) << what;
  }
  const fs::path build_tree = with_model(bin / "share" / "hfpc");
  EXPECT_EQ(find_data_dir(nullptr, bin), build_tree);
  EXPECT_EQ(find_data_dir("", bin), build_tree);  // set but empty: unset
  const fs::path installed = with_model(root / "prefix" / "share" / "hfpc");
  EXPECT_EQ(find_data_dir(nullptr, bin), installed);  // <exe>/../share/hfpc comes first
  const fs::path elsewhere = with_model(root / "elsewhere");
  EXPECT_EQ(find_data_dir(elsewhere.c_str(), bin), elsewhere);
  // A wrong HFPC_DATA_DIR is an error, not a fallback to the installed data.
  EXPECT_THROW(find_data_dir((root / "nowhere").c_str(), bin), DataDirError);
  fs::remove_all(root);
}

TEST(DataDir, TheTestsFindTheSourceTree) {
  // ctest sets HFPC_DATA_DIR to the source tree for every test binary (tests/CMakeLists.txt).
  EXPECT_EQ(fs::canonical(default_arm_path()), fs::canonical(fs::path(HFPC_SOURCE_DIR) / "arms" / "lwr4plus.yaml"));
}

}  // namespace
}  // namespace hfpc::app
