// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "io/console.hpp"
#include "io/statistics.hpp"
#include "support/alloc_counter.hpp"

namespace hfpc::io {
namespace {

TEST(Statistics, SineOverWholePeriodsHasClosedFormRms) {
  // x(t) = c + a sin(2 pi f t) sampled uniformly over whole periods: mean c, RMS sqrt(c^2 + a^2 / 2).
  const double c = 0.3, a = 1.7, f = 2.0;
  std::vector<double> t, x;
  const int n = 4000;  // 4 periods of 1000 samples
  for (int i = 0; i < n; ++i) {
    t.push_back(i * (2.0 / n));
    x.push_back(c + a * std::sin(2.0 * M_PI * f * t.back()));
  }
  const WindowStats all = sample_stats(x);
  EXPECT_EQ(all.count, static_cast<std::size_t>(n));
  EXPECT_NEAR(all.mean, c, 1e-12);
  EXPECT_NEAR(all.rms, std::sqrt(c * c + a * a / 2.0), 1e-12);
  EXPECT_NEAR(all.max, c + a, 1e-12);
  EXPECT_NEAR(all.min, c - a, 1e-12);
  // The window [0.5, 1.0) s holds one whole period: same mean and RMS. Closed interval: one extra sample at 1.0.
  const WindowStats window = window_stats(t, x, 0.5, 1.0 - 1e-9);
  EXPECT_EQ(window.count, 1000u);
  EXPECT_NEAR(window.rms, std::sqrt(c * c + a * a / 2.0), 1e-12);
  EXPECT_EQ(window_stats(t, x, 0.5, 1.0).count, 1001u);
}

TEST(Statistics, EmptySetsAreNaN) {
  const WindowStats s = sample_stats({});
  EXPECT_EQ(s.count, 0u);
  EXPECT_TRUE(std::isnan(s.rms) && std::isnan(s.min) && std::isnan(s.max));
  const std::vector<double> t = {0, 1, 2}, x = {1, 2, 3};
  EXPECT_EQ(window_stats(t, x, 5.0, 6.0).count, 0u);
  EXPECT_THROW(window_stats(t, std::vector<double>{1.0}, 0, 1), std::invalid_argument);
  EXPECT_TRUE(std::isnan(percentile({}, 50)));
  EXPECT_TRUE(std::isnan(summarize_samples({}).median));
}

TEST(Statistics, PercentilesOfAnArithmeticSequence) {
  // For 1..N shuffled, percentile p = 1 + (N - 1) p / 100 (linear interpolation between order statistics).
  const int n = 1001;
  std::vector<double> samples(n);
  for (int i = 0; i < n; ++i) samples[static_cast<std::size_t>(i)] = static_cast<double>((i * 389) % n + 1);
  for (double p : {0.0, 12.5, 50.0, 99.0, 99.95, 100.0})
    EXPECT_NEAR(percentile(samples, p), 1.0 + (n - 1) * p / 100.0, 1e-9) << p;
  const SampleSummary s = summarize_samples(samples);
  EXPECT_DOUBLE_EQ(s.median, 501.0);
  EXPECT_DOUBLE_EQ(s.p99, 991.0);
  EXPECT_DOUBLE_EQ(s.max, 1001.0);
  EXPECT_DOUBLE_EQ(percentile({1.0, 2.0}, 50.0), 1.5);
  EXPECT_THROW(percentile(samples, 101.0), std::invalid_argument);
}

TEST(Statistics, RunningStatsIsAllocationFreeAndMatchesTheBatchRoute) {
  std::vector<double> x(1000);
  std::iota(x.begin(), x.end(), -500.0);
  RunningStats acc;
  std::size_t allocations = 0;
  {
    const hfpc::test::AllocationScope scope;
    for (double v : x) acc.add(v);
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
  const WindowStats s = acc.stats();
  // sum_{k=-500}^{499} k^2 = (500*501*1001 + 499*500*999) / 6
  const double sum_squares = (500.0 * 501.0 * 1001.0 + 499.0 * 500.0 * 999.0) / 6.0;
  EXPECT_NEAR(s.rms, std::sqrt(sum_squares / 1000.0), 1e-9);
  EXPECT_DOUBLE_EQ(s.mean, -0.5);
  EXPECT_DOUBLE_EQ(s.min, -500.0);
  EXPECT_DOUBLE_EQ(s.max, 499.0);
}

TEST(Console, ProgressLineShowsPercentPhaseTimeEtaAndRate) {
  char line[256];
  // 7.5 s of simulated time left at 35.25x real time: 0.2 s of wall time.
  ProgressBar::format_line(line, sizeof line, 2.5, 10.0, 35.25, 20);
  EXPECT_STREQ(line, "[#####...............]  25.0 %  t = 2.50 / 10.00 s  ETA 0 s  35.2x real time");
  ProgressBar::format_line(line, sizeof line, 2.5, 10.0, 0.5, 20, "contact");
  EXPECT_STREQ(line, "[#####...............]  25.0 %  contact  t = 2.50 / 10.00 s  ETA 15 s  0.5x real time");
  // Past its total (a plan overrun) the line stops at 100 % and at t, never t = 12 / 10.
  ProgressBar::format_line(line, sizeof line, 12.0, 10.0, 1.0, 4);
  EXPECT_STREQ(line, "[####] 100.0 %  t = 12.00 / 12.00 s  ETA 0 s  1.0x real time");
  ProgressBar::format_line(line, sizeof line, 1.0, 4.0, 0.0, 4);
  EXPECT_STREQ(line, "[#...]  25.0 %  t = 1.00 / 4.00 s  ETA -  0.0x real time");
}

// A tmpfile is fully buffered, and glibc mallocs a stream's buffer on its first write (the sanitizer build's counter
// sees malloc); hfpc's stream is stderr, which is unbuffered. The tests hand the file a buffer of their own, so the
// count is the progress bar's alone.
std::FILE* buffered_tmpfile(std::array<char, 4096>& buffer) {
  std::FILE* file = std::tmpfile();
  if (file) std::setvbuf(file, buffer.data(), _IOFBF, buffer.size());
  return file;
}

TEST(Console, ProgressOffTerminalPrintsOneLinePerPhase) {
  std::array<char, 4096> stream_buffer{};
  std::FILE* file = buffered_tmpfile(stream_buffer);
  ASSERT_NE(file, nullptr);
  std::size_t allocations = 0;
  {
    ProgressBar bar(10.0, file, {0.0, 0.0, 10, false});
    EXPECT_FALSE(bar.enabled());
    EXPECT_TRUE(bar.prints_lines());
    const hfpc::test::AllocationScope scope;
    for (int k = 0; k <= 100; ++k) {
      const double t = 0.1 * k;
      bar.update(t, t < 4.0 ? 10.0 : 12.0, t < 4.0 ? "approach" : (t < 8.0 ? "contact" : "task"));
    }
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
  std::rewind(file);
  char text[512] = {};
  const std::size_t n = std::fread(text, 1, sizeof text - 1, file);
  EXPECT_EQ(std::string(text, n),
            "hfpc: approach  t = 0.00 s of 10.00 s planned\n"
            "hfpc: contact  t = 4.00 s of 12.00 s planned\n"
            "hfpc: task  t = 8.00 s of 12.00 s planned\n");
  std::fclose(file);
}

TEST(Console, ProgressBarIsSilentOffTerminalAndDrawsWhenForced) {
  std::array<char, 4096> stream_buffer{};
  std::FILE* file = buffered_tmpfile(stream_buffer);
  ASSERT_NE(file, nullptr);
  {
    ProgressBar bar(1.0, file, {0.0, 0.0, 10, false});
    EXPECT_FALSE(bar.enabled());
    bar.update(0.5);
  }
  EXPECT_EQ(std::ftell(file), 0L);
  std::size_t allocations = 0;
  {
    ProgressBar bar(1.0, file, {0.0, 0.0, 10, true});
    const hfpc::test::AllocationScope scope;
    bar.update(0.5);
    allocations = scope.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(std::ftell(file), 0L);
  std::rewind(file);
  char text[512] = {};
  const std::size_t n = std::fread(text, 1, sizeof text - 1, file);
  EXPECT_NE(std::string(text, n).find(" 50.0 %"), std::string::npos);  // the last update, redrawn by finish()
  std::fclose(file);
  // A run shorter than min_wall_s draws nothing even when enabled.
  std::FILE* quiet = std::tmpfile();
  {
    ProgressBar bar(1.0, quiet, {60.0, 0.0, 10, true});
    bar.update(0.9);
  }
  EXPECT_EQ(std::ftell(quiet), 0L);
  std::fclose(quiet);
}

TEST(Console, TextTableAlignsColumns) {
  TextTable table({"metric", "hfpc", "report"});
  table.add_row({"force error RMS [N]", TextTable::number(0.0834, 3), "-"});
  table.add_row({"peak [N]", TextTable::number(2.25, 2), TextTable::number(std::nan(""), 1)});
  EXPECT_EQ(table.render(),
            "metric               hfpc   report\n"
            "-------------------  -----  ------\n"
            "force error RMS [N]  0.083       -\n"
            "peak [N]              2.25       -\n");
  EXPECT_THROW(table.add_row({"only one"}), std::invalid_argument);
}

}  // namespace
}  // namespace hfpc::io
