// SPDX-License-Identifier: Apache-2.0
// hfpc sweep: range parsing and reproducible draws (unit), and a small sweep through the real binary (end to end).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/sweep.hpp"
#include "io/config.hpp"

namespace fs = std::filesystem;
using hfpc::app::draw_values;
using hfpc::app::parse_vary;
using hfpc::app::VaryRange;

namespace {

// Exit code of `hfpc ARGS` run through the shell from the repository root.
int run_hfpc(const std::string& args) {
  const std::string command = std::string("\"") + HFPC_BINARY + "\" " + args;
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hfpc_test_sweep_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  return dir;
}

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, separator)) cells.push_back(cell);
  if (!line.empty() && line.back() == separator) cells.push_back("");
  return cells;
}

// Fast drag_ruler: a short calibration; the task itself is the shipped one.
const std::string kFastSets =
    " --set calibration.poses=4 --set calibration.samples_per_pose=5 --set calibration.settle_hold_s=0.05";

}  // namespace

TEST(SweepVary, ParsesKeyAndRange) {
  const VaryRange r = parse_vary("world.table.friction=0.2:0.6");
  EXPECT_EQ(r.key, "world.table.friction");
  EXPECT_DOUBLE_EQ(r.lo, 0.2);
  EXPECT_DOUBLE_EQ(r.hi, 0.6);
  const VaryRange negative = parse_vary("world.table.height_offset_m=-0.02:-1e-3");
  EXPECT_DOUBLE_EQ(negative.lo, -0.02);
  EXPECT_DOUBLE_EQ(negative.hi, -0.001);
}

TEST(SweepVary, RejectsMalformedRangesNamingThem) {
  for (const std::string bad : {"world.table.friction", "=0:1", "world.table.friction=0.2", "k=a:1", "k=0:b",
                                "k=0.6:0.2", "k=nan:1", "k=0:inf", "k=:1"}) {
    try {
      parse_vary(bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const hfpc::io::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("--vary " + bad), std::string::npos) << e.what();
    }
  }
}

TEST(SweepDraws, AreReproducibleInRangeAndDifferBetweenRuns) {
  std::vector<VaryRange> ranges = {parse_vary("a=0.2:0.6"), parse_vary("b=-0.02:0.02"), parse_vary("c=1:3")};
  ranges[2].integer = true;
  std::set<double> seen_a;
  std::set<double> seen_c;
  for (int i = 0; i < 200; ++i) {
    const std::vector<double> v = draw_values(ranges, 7, i);
    ASSERT_EQ(v.size(), 3U);
    EXPECT_EQ(v, draw_values(ranges, 7, i));  // run i alone gives the same values
    EXPECT_GE(v[0], 0.2);
    EXPECT_LE(v[0], 0.6);
    EXPECT_GE(v[1], -0.02);
    EXPECT_LE(v[1], 0.02);
    EXPECT_EQ(v[2], std::round(v[2]));
    seen_a.insert(v[0]);
    seen_c.insert(v[2]);
  }
  EXPECT_GT(seen_a.size(), 150U);
  EXPECT_EQ(seen_c, (std::set<double>{1.0, 2.0, 3.0}));  // both ends are drawn
  EXPECT_NE(draw_values(ranges, 7, 0), draw_values(ranges, 8, 0));
  // Uniform: the mean of many draws is near the centre (tolerance ~5 sigma of the mean of 2000 draws).
  double sum = 0.0;
  for (int i = 0; i < 2000; ++i) sum += draw_values(ranges, 3, i)[0];
  EXPECT_NEAR(sum / 2000.0, 0.4, 5.0 * 0.4 / std::sqrt(12.0) / std::sqrt(2000.0));
}

TEST(SweepCommand, BadVaryExitsWithTwoBeforeAnyRun) {
  const fs::path out = scratch_dir("bad");
  const std::string base = "sweep scenarios/drag_ruler.yaml --n 2 --quiet --out " + out.string();
  EXPECT_EQ(run_hfpc(base + " --vary world.tabel.friction=0.2:0.6"), 2);         // unknown key
  EXPECT_EQ(run_hfpc(base + " --vary world.table.friction=0.6:0.2"), 2);         // LO > HI
  EXPECT_EQ(run_hfpc(base + " --vary world.table.height_offset_m=0.1:0.2"), 2);  // outside the key's range
  EXPECT_EQ(run_hfpc(base + " --vary world.table.friction"), 2);                 // no range
  EXPECT_EQ(run_hfpc(base + " --vary world.table=0:1"), 2);                      // a section, not a value
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written on bad input";
}

TEST(SweepCommand, SmallSweepWritesOneRowPerRunAndTheSummary) {
  const fs::path out = scratch_dir("small");
  // An earlier, longer sweep's run folder and top-level file, and a file of the user's.
  fs::create_directories(out / "run_0007");
  std::ofstream(out / "run_0007" / "summary.json") << "{}";
  std::ofstream(out / "run_0007" / "log.csv") << "t_s\n";
  std::ofstream(out / "sweep.json") << "{}";
  std::ofstream(out / "mine.txt") << "mine";
  const int code =
      run_hfpc("sweep scenarios/drag_ruler.yaml --n 3 --jobs 2 --seed 5 --quiet --out " + out.string() + kFastSets +
               " --vary world.table.friction=0.2:0.6 --vary world.table.height_offset_m=-0.005:0.005");
  ASSERT_EQ(code, 0);
  EXPECT_FALSE(fs::exists(out / "run_0007"));  // cleared, and removed once empty
  EXPECT_TRUE(fs::exists(out / "mine.txt"));   // foreign: left alone

  std::ifstream csv(out / "sweep.csv");
  std::string header_line;
  ASSERT_TRUE(std::getline(csv, header_line));
  const std::vector<std::string> header = split(header_line, ',');
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << "sweep.csv lacks " << name;
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t friction = column("world.table.friction");
  const std::size_t height = column("world.table.height_offset_m");
  const std::size_t peak = column("peak_N");
  for (const char* name : {"run", "seed", "success", "aborted", "force_error_max_abs_N", "unsafe", "exit_code"})
    column(name);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(csv, line);) rows.push_back(split(line, ','));
  ASSERT_EQ(rows.size(), 3U);
  std::set<std::string> frictions;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    ASSERT_EQ(row.size(), header.size());
    EXPECT_EQ(row[0], std::to_string(i));
    const double f = std::stod(row[friction]);
    EXPECT_GE(f, 0.2);
    EXPECT_LE(f, 0.6);
    frictions.insert(row[friction]);
    const double height_m = std::stod(row[height]);
    EXPECT_GE(height_m, -0.005);
    EXPECT_LE(height_m, 0.005);
    // A run's exit code is its verdict: 0 it met its criteria, 1 it did not (both finished runs).
    EXPECT_EQ(row[column("exit_code")], row[column("success")] == "true" ? "0" : "1");
    // The drawn value reached the run, and the row was made from its summary.json.
    const fs::path run_dir = out / ("run_000" + std::to_string(i));
    ASSERT_TRUE(fs::exists(run_dir / "summary.json")) << run_dir;
    const nlohmann::json s = nlohmann::json::parse(std::ifstream(run_dir / "summary.json"));
    // The default --log decimate:10: one row in ten cycles of the task; no empty run.log (the runs are quiet).
    EXPECT_EQ(s["log"], "decimate:10");
    std::ifstream log(run_dir / "log.csv");
    std::size_t rows = 0;
    for (std::string line; std::getline(log, line);) ++rows;
    const double cycles = s["phases"].back()["t_s"].get<double>() / 0.003;  // the task, start to done
    EXPECT_NEAR(static_cast<double>(rows - 1), cycles / 10.0, 0.02 * cycles / 10.0 + 2.0);
    EXPECT_FALSE(fs::exists(run_dir / "run.log"));
    EXPECT_DOUBLE_EQ(s["table_height_offset_m"].get<double>(), height_m);
    EXPECT_EQ(s["seed"].get<int>(), 5 + static_cast<int>(i));
    EXPECT_NEAR(std::stod(row[peak]), s["force"]["peak_N"].get<double>(),
                1e-5 * (1.0 + s["force"]["peak_N"].get<double>()));
    // drag_ruler grasps after the drag (issue 12): the row carries the grasp's verdict from the summary.
    EXPECT_EQ(row[column("grasp_success")], s["grasp"]["success"].get<bool>() ? "true" : "false");
    EXPECT_NEAR(std::stod(row[column("grasp_lift_m")]), s["grasp"]["lift_m"].get<double>(), 1e-5);
  }
  EXPECT_EQ(frictions.size(), 3U);

  const nlohmann::json j = nlohmann::json::parse(std::ifstream(out / "sweep.json"));
  for (const char* key : {"runs", "success_rate", "aborted", "unsafe", "force_error_max_abs_N", "peak_N"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["runs"], 3);
  EXPECT_EQ(j["hfpc"]["version"], HFPC_PROJECT_VERSION);
  EXPECT_EQ(j["failed_runs"], 0);
  EXPECT_EQ(j["grasp_runs"], 3);
  EXPECT_LE(j["grasp_succeeded"].get<int>(), 3);
  for (const char* stat : {"median", "p95", "max"}) {
    EXPECT_TRUE(j["peak_N"].contains(stat));
    EXPECT_TRUE(j["force_error_max_abs_N"].contains(stat));
  }
  EXPECT_LE(j["peak_N"]["median"].get<double>(), j["peak_N"]["p95"].get<double>());
  EXPECT_LE(j["peak_N"]["p95"].get<double>(), j["peak_N"]["max"].get<double>());
  const int succeeded = j["succeeded"];
  EXPECT_NEAR(j["success_rate"].get<double>(), succeeded / 3.0, 1e-12);
  EXPECT_TRUE(fs::exists(out / "calibration" / "calibration.yaml"));  // calibrated once, shared by the runs
  fs::remove_all(out);
}
