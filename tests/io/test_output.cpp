// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include <unistd.h>

#include "io/atomic_file.hpp"
#include "io/csv_log.hpp"
#include "io/json_summary.hpp"
#include "io_test_support.hpp"
#include "support/alloc_counter.hpp"
#include "support/text_file.hpp"

namespace hfpc::io {
namespace {

// An independent CSV parser (RFC 4180 quoting) for the round trip.
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows(1);
  std::string cell;
  bool in_quotes = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_quotes) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        in_quotes = false;
      } else {
        cell += c;
      }
    } else if (c == '"') {
      in_quotes = true;
    } else if (c == ',') {
      rows.back().push_back(cell);
      cell.clear();
    } else if (c == '\n') {
      rows.back().push_back(cell);
      cell.clear();
      rows.emplace_back();
    } else {
      cell += c;
    }
  }
  if (rows.back().empty()) rows.pop_back();
  return rows;
}

TEST(AtomicFile, ExceptionBeforeCommitLeavesNoFile) {
  const auto dir = test::make_scratch_dir("atomic_throw");
  const auto path = dir / "summary.json";
  try {
    AtomicFile file(path);
    file.write("{\"half\": ");
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_EQ(test::count_entries(dir), 0u) << "temporary file left behind";
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, FailedRewriteKeepsTheOldFileAndCommitReplacesIt) {
  const auto dir = test::make_scratch_dir("atomic_replace");
  const auto path = dir / "summary.json";
  write_file_atomic(path, "old");
  {
    AtomicFile file(path);
    file.write("new but unfinished");
    EXPECT_TRUE(std::filesystem::exists(file.temp_path()));
    EXPECT_EQ(file.temp_path().parent_path(), dir);
  }
  EXPECT_EQ(hfpc::test::read_text_file(path), "old");
  write_file_atomic(path, "new");
  EXPECT_EQ(hfpc::test::read_text_file(path), "new");
  EXPECT_EQ(test::count_entries(dir), 1u);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, UnwritableDirectoryIsAnErrorNamingTheFile) {
  test::expect_error_containing<OutputError>([] { write_file_atomic("/nonexistent/dir/x.json", "{}"); },
                                             {"/nonexistent/dir/x.json"});
}

TEST(OutputDir, CreatesDirectoriesAndRejectsPaths) {
  const auto dir = test::make_scratch_dir("outdir");
  const OutputDir out(dir / "runs" / "drag_ruler");
  EXPECT_TRUE(std::filesystem::is_directory(out.path()));
  out.write_text("notes.txt", "hello\n");
  EXPECT_EQ(hfpc::test::read_text_file(out.file("notes.txt")), "hello\n");
  test::expect_error_containing<OutputError>([&] { out.file("../escape.txt"); }, {"not a plain file name"});
  {
    AtomicFile pending = out.open("log.csv");
    pending.write("a,b\n");
  }
  EXPECT_FALSE(std::filesystem::exists(out.file("log.csv")));
  std::ofstream(dir / "plain_file") << "x";
  test::expect_error_containing<OutputError>([&] { OutputDir bad(dir / "plain_file"); }, {"plain_file"});
  std::filesystem::remove_all(dir);
}

TEST(OutputDir, ClearOutputsRemovesOwnFilesAndNamesForeignOnes) {
  const auto dir = test::make_scratch_dir("clear_outputs");
  for (const char* name : {"summary.json", "snapshot.png", "notes.txt", "run.log", ".log.csv.tmp.2000000000.3"})
    std::ofstream(dir / name) << "x";
  // A temporary file of a live process (this one) is another job's write in progress: kept, not foreign.
  const std::string live_temp = ".log.csv.tmp." + std::to_string(::getpid()) + ".0";
  std::ofstream(dir / live_temp) << "x";
  std::filesystem::create_directories(dir / "sub");
  const ClearedOutputs cleared = clear_outputs(dir, {"summary.json", "snapshot.png", "log.csv"}, {"run.log"});
  EXPECT_EQ(cleared.removed, (std::vector<std::filesystem::path>{dir / ".log.csv.tmp.2000000000.3",
                                                                 dir / "snapshot.png", dir / "summary.json"}));
  EXPECT_EQ(cleared.foreign, (std::vector<std::filesystem::path>{dir / "notes.txt", dir / "sub"}));
  for (const char* kept : {"notes.txt", "run.log", "sub"}) EXPECT_TRUE(std::filesystem::exists(dir / kept)) << kept;
  EXPECT_TRUE(std::filesystem::exists(dir / live_temp));
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
  EXPECT_TRUE(clear_outputs(dir / "missing", {"summary.json"}).removed.empty());
  std::filesystem::remove_all(dir);
}

TEST(CsvLog, HeaderAndRowsRoundTrip) {
  const auto dir = test::make_scratch_dir("csv_roundtrip");
  const auto path = dir / "log.csv";
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1e3, 1e3);
  std::vector<std::array<double, 3>> written;
  const std::vector<std::string> phases = {"approach", "contact, settle", "say \"drag\""};
  {
    CsvLogWriter log(path, {{"t", "s"}, {"phase", "", true}, {"q1", "rad"}, {"fz_ws", "N"}});
    EXPECT_EQ(log.column("fz_ws_N"), 3u);
    EXPECT_THROW(log.column("fz"), std::out_of_range);
    for (int row = 0; row < 100; ++row) {
      const std::array<double, 3> values = {row * 1e-3, uniform(rng) * 1e-7, uniform(rng)};
      written.push_back(values);
      log.set(0, values[0]);
      log.set_text(1, phases[static_cast<std::size_t>(row) % phases.size()]);
      log.set_range(2, &values[1], 2);
      log.end_row();
    }
    log.end_row();  // nothing set: nan cells, empty text
    EXPECT_FALSE(std::filesystem::exists(path)) << "visible before close";
    log.close();
    EXPECT_EQ(log.rows_written(), 101u);
  }
  const auto rows = parse_csv(hfpc::test::read_text_file(path));
  ASSERT_EQ(rows.size(), 102u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"t_s", "phase", "q1_rad", "fz_ws_N"}));
  for (std::size_t r = 0; r < written.size(); ++r) {
    ASSERT_EQ(rows[r + 1].size(), 4u);
    EXPECT_EQ(std::stod(rows[r + 1][0]), written[r][0]);  // exact: shortest round-trip form
    EXPECT_EQ(rows[r + 1][1], phases[r % phases.size()]);
    EXPECT_EQ(std::stod(rows[r + 1][2]), written[r][1]);
    EXPECT_EQ(std::stod(rows[r + 1][3]), written[r][2]);
  }
  EXPECT_EQ(rows[101], (std::vector<std::string>{"nan", "", "nan", "nan"}));
  EXPECT_EQ(test::count_entries(dir), 1u);
  std::filesystem::remove_all(dir);
}

TEST(CsvLog, FixedSignificantDigitsAndTruncatedText) {
  const auto dir = test::make_scratch_dir("csv_digits");
  {
    CsvLogWriter log(dir / "log.csv", {{"x", "m"}, {"phase", "", true, 4}}, 4);
    log.set(0, M_PI);
    log.set_text(1, "approach");
    log.end_row();
    log.close();
  }
  EXPECT_EQ(hfpc::test::read_text_file(dir / "log.csv"), "x_m,phase\n3.142,appr\n");
  {
    CsvLogWriter log(dir / "wide.csv", {{"x", "m"}}, 99);  // clamped to 17 digits: still round-trips
    log.set(0, -M_PI * 1e-300);
    log.end_row();
    log.close();
  }
  EXPECT_EQ(std::stod(hfpc::test::read_text_file(dir / "wide.csv").substr(4)), -M_PI * 1e-300);
  std::filesystem::remove_all(dir);
}

TEST(CsvLog, BadColumnsAreRejected) {
  const auto dir = test::make_scratch_dir("csv_bad");
  EXPECT_THROW(CsvLogWriter(dir / "a.csv", {{"q1", "rad"}, {"q1", "rad"}}), std::invalid_argument);
  EXPECT_THROW(CsvLogWriter(dir / "b.csv", {{"a,b", ""}}), std::invalid_argument);
  EXPECT_THROW(CsvLogWriter(dir / "c.csv", {}), std::invalid_argument);
  EXPECT_EQ(test::count_entries(dir), 0u);
  std::filesystem::remove_all(dir);
}

TEST(CsvLog, WritingRowsDoesNotAllocate) {
  const auto dir = test::make_scratch_dir("csv_alloc");
  std::vector<CsvColumn> columns = {{"t", "s"}, {"phase", "", true}};
  // Appended, not "q" + std::to_string(j): GCC 12's false -Wrestrict on that operator+ (GCC bug 105329).
  for (int j = 1; j <= 7; ++j) columns.push_back({std::string("q").append(std::to_string(j)), "rad"});
  CsvLogWriter log(dir / "log.csv", columns);
  const double q[7] = {0.1, -0.2, 0.3, -1.4, 0.5, 1.6e-9, -7.7e5};
  std::size_t allocations = 0;
  {
    const hfpc::test::AllocationScope scope;
    for (int row = 0; row < 20000; ++row) {  // several times the 1 MiB buffer
      log.set(0, row * 1e-3);
      log.set_text(1, row % 2 ? "drag" : "a phase name longer than the buffer of thirty-two");
      log.set_range(2, q, 7);
      log.end_row();
    }
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
  log.close();
  EXPECT_EQ(log.rows_written(), 20000u);
  std::filesystem::remove_all(dir);
}

TEST(JsonSummary, NullForAbsentValuesAndAtomicWrite) {
  const auto dir = test::make_scratch_dir("json");
  const auto path = dir / "summary.json";
  nlohmann::json summary;
  summary["abort_reason"] = value_or_null(std::optional<std::string>{});
  summary["overhang_m"] = value_or_null(std::optional<double>{0.061});
  summary["error_rms_N"] = number_or_null(std::nan(""));
  summary["peak_N"] = number_or_null(2.25);
  write_json_atomic(path, summary);
  const nlohmann::json back = read_json_file(path);
  EXPECT_TRUE(back["abort_reason"].is_null());
  EXPECT_TRUE(back["error_rms_N"].is_null());
  EXPECT_DOUBLE_EQ(back["overhang_m"].get<double>(), 0.061);
  EXPECT_DOUBLE_EQ(back["peak_N"].get<double>(), 2.25);
  EXPECT_EQ(test::count_entries(dir), 1u);
  std::ofstream(dir / "bad.json") << "{\"a\": ";
  test::expect_error_containing<OutputError>([&] { read_json_file(dir / "bad.json"); }, {"bad.json", "malformed"});
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hfpc::io
