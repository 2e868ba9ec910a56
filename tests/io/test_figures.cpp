// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "io/csv_log.hpp"
#include "io/figures.hpp"
#include "io_test_support.hpp"

namespace hfpc::io {
namespace {

// Restores $PATH when it goes out of scope.
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& value) {
    const char* old = std::getenv("PATH");
    had_ = old != nullptr;
    if (had_) old_ = old;
    ::setenv("PATH", value.c_str(), 1);
  }
  ~ScopedPath() {
    if (had_)
      ::setenv("PATH", old_.c_str(), 1);
    else
      ::unsetenv("PATH");
  }

 private:
  bool had_ = false;
  std::string old_;
};

std::filesystem::path write_force_log(const std::filesystem::path& dir) {
  CsvLogWriter log(
      dir / "log.csv",
      {{"t", "s"}, {"phase", "", true}, {"fz_ref", "N"}, {"fz_meas", "N"}, {"fz_true", "N"}, {"fz_err", "N"}});
  for (int i = 0; i <= 500; ++i) {
    const double t = i * 0.01;
    const double ref = t < 1.0 ? 0.0 : 3.0;
    const double meas = t < 1.0 ? 0.0 : 3.0 * (1.0 - std::exp(-(t - 1.0) / 0.3)) + 0.05 * std::sin(40.0 * t);
    log.set(0, t);
    log.set_text(1, t < 1.0 ? "approach" : "drag");
    log.set(2, ref);
    log.set(3, meas);
    log.set(4, meas + 0.02);
    log.set(5, ref - meas);
    log.end_row();
  }
  log.close();
  return dir / "log.csv";
}

FigureSpec force_figure(const std::filesystem::path& dir) {
  FigureSpec spec;
  spec.output_png = dir / "force.png";
  spec.title = "drag_ruler: contact force";
  spec.panels = {{"force along -z_ws",
                  "t_s",
                  "time [s]",
                  "force [N]",
                  {{"fz_ref_N", "set point"}, {"fz_meas_N", "measured (compensated)"}, {"fz_true_N", "true contact"}}},
                 {"force error", "t_s", "time [s]", "error [N]", {{"fz_err_N", "set point - measured"}}}};
  spec.shaded = {{0.0, 1.0, "approach"}, {1.0, 5.0, "drag"}};
  return spec;
}

TEST(Figures, MissingGnuplotIsSkippedWithAMessage) {
  const auto dir = test::make_scratch_dir("fig_missing");
  const auto csv = write_force_log(dir);
  const ScopedPath path(dir.string());  // a directory without gnuplot
  EXPECT_FALSE(find_gnuplot().has_value());
  const FigureResult result = render_figure(csv, force_figure(dir));
  EXPECT_FALSE(result.rendered);
  EXPECT_EQ(result.message, "figures skipped: gnuplot not found");
  EXPECT_FALSE(std::filesystem::exists(dir / "force.png"));
  std::filesystem::remove_all(dir);
}

TEST(Figures, FailingGnuplotIsReportedWithItsMessage) {
  const auto dir = test::make_scratch_dir("fig_failing");
  const auto csv = write_force_log(dir);
  const auto fake = dir / "gnuplot";
  std::ofstream(fake) << "#!/bin/sh\necho 'boom: bad script' >&2\nexit 3\n";
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  const ScopedPath path(dir.string());
  const FigureResult result = render_figure(csv, force_figure(dir));
  EXPECT_FALSE(result.rendered);
  EXPECT_NE(result.message.find("exited with 3"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("boom: bad script"), std::string::npos) << result.message;
  EXPECT_EQ(test::count_entries(dir), 2u);  // log.csv and the fake gnuplot: no temporaries, no PNG
  std::filesystem::remove_all(dir);
}

TEST(Figures, UnknownColumnIsReportedNotThrown) {
  const auto dir = test::make_scratch_dir("fig_column");
  const auto csv = write_force_log(dir);
  FigureSpec spec = force_figure(dir);
  spec.panels[0].series.push_back({"fz_bogus_N", ""});
  EXPECT_THROW(gnuplot_script(csv, spec, dir / "x.png"), std::invalid_argument);
  if (find_gnuplot()) {
    const FigureResult result = render_figure(csv, spec);
    EXPECT_FALSE(result.rendered);
    EXPECT_NE(result.message.find("fz_bogus_N"), std::string::npos) << result.message;
  }
  EXPECT_EQ(test::count_entries(dir), 1u);  // only log.csv
  std::filesystem::remove_all(dir);
}

// The log writes "nan" where a series has no value (the force set point outside force control, issue 12's grasp):
// gnuplot reads it as an undefined value, which breaks the line there, unless the script declared "nan" a missing
// value, which joins the line straight across the gap.
TEST(Figures, NanCellsBreakTheLinesRatherThanJoinAcross) {
  const auto dir = test::make_scratch_dir("fig_nan");
  const auto csv = write_force_log(dir);
  const std::string script = gnuplot_script(csv, force_figure(dir), dir / "x.png");
  EXPECT_EQ(script.find("datafile missing"), std::string::npos) << script;
  EXPECT_NE(script.find("with lines"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Figures, RendersAPngWhenGnuplotIsInstalled) {
  if (!find_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  const auto dir = test::make_scratch_dir("fig_render");
  const auto csv = write_force_log(dir);
  const FigureResult result = render_figure(csv, force_figure(dir));
  ASSERT_TRUE(result.rendered) << result.message;
  std::ifstream png(dir / "force.png", std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_GT(std::filesystem::file_size(dir / "force.png"), 5000u);
  EXPECT_EQ(test::count_entries(dir), 2u);  // log.csv and force.png, no temporaries
  if (const char* keep = std::getenv("HFPC_KEEP_FIGURE"))
    std::filesystem::copy_file(dir / "force.png", keep, std::filesystem::copy_options::overwrite_existing);
  std::filesystem::remove_all(dir);
}

// The phases of a drag_ruler run with its grasp (times from summary.json of a seed-1 run): short release, retreat
// and done phases next to each other, a short contact after the approach.
std::vector<ShadedInterval> ruler_phases() {
  return {{0.0, 3.44, "approach"}, {3.44, 5.34, "contact"},  {5.34, 12.87, "task"}, {12.87, 13.34, "release"},
          {13.34, 33.71, "grasp"}, {33.71, 35.0, "retreat"}, {35.0, 35.15, "done"}};
}

TEST(FigureLabels, NoTwoLabelsOnARowOverlapAndAllStayInTheRange) {
  const TimeRange range{0.0, 35.15};
  constexpr double kPlotWidth_px = 828.0, kChar_px = 8.0;
  const std::vector<ShadedInterval> phases = ruler_phases();
  const std::vector<PlacedLabel> labels = place_interval_labels(phases, range, kPlotWidth_px, kChar_px, 3);
  ASSERT_EQ(labels.size(), phases.size());
  // Widths by hand: (characters + 1) * 8 px on 828 px for 35.15 s.
  const auto half_width_s = [&](const PlacedLabel& l) {
    return 0.5 * (static_cast<double>(l.text.size()) + 1.0) * kChar_px / kPlotWidth_px * 35.15;
  };
  for (std::size_t a = 0; a < labels.size(); ++a) {
    EXPECT_GE(labels[a].x_s - half_width_s(labels[a]), range.t0_s - 1e-9) << labels[a].text;
    EXPECT_LE(labels[a].x_s + half_width_s(labels[a]), range.t1_s + 1e-9) << labels[a].text;
    EXPECT_LT(labels[a].row, 3);
    for (std::size_t b = a + 1; b < labels.size(); ++b) {
      if (labels[a].row != labels[b].row) continue;
      const double gap_s = std::abs(labels[a].x_s - labels[b].x_s) - half_width_s(labels[a]) - half_width_s(labels[b]);
      EXPECT_GE(gap_s, -1e-9) << labels[a].text << " and " << labels[b].text << " overlap on row " << labels[a].row;
    }
  }
  // Wide phases keep their names and sit over their own interval.
  EXPECT_EQ(labels[2].text, "task");
  EXPECT_NEAR(labels[2].x_s, 0.5 * (5.34 + 12.87), 1e-9);
  EXPECT_EQ(labels[4].text, "grasp");
  // release, retreat and done are closer than their names are wide: they cannot share row 0.
  EXPECT_NE(labels[5].row, labels[6].row);
}

TEST(FigureLabels, CrowdedNamesAreAbbreviatedAndIntervalsOutsideTheRangeDropped) {
  std::vector<ShadedInterval> crowded;
  for (int i = 0; i < 8; ++i) crowded.push_back({0.1 * i, 0.1 * (i + 1), "phase_number_" + std::to_string(i)});
  crowded.push_back({20.0, 30.0, "outside"});
  const std::vector<PlacedLabel> labels = place_interval_labels(crowded, {0.0, 10.0}, 800.0, 8.0, 2);
  ASSERT_EQ(labels.size(), 8u);  // "outside" starts after the range
  EXPECT_EQ(labels[0].text, "phase_number_0");
  bool abbreviated = false;
  for (const PlacedLabel& l : labels) abbreviated = abbreviated || l.text == "pha.";
  EXPECT_TRUE(abbreviated);
}

// The line of the script that starts with prefix, once per occurrence.
std::vector<std::string> script_lines(const std::string& script, const std::string& prefix) {
  std::vector<std::string> out;
  std::istringstream in(script);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) out.push_back(line);
  return out;
}

TEST(Figures, EveryPanelSharesOneTimeAxisAndOnePlotSize) {
  const auto dir = test::make_scratch_dir("fig_axes");
  const auto csv = write_force_log(dir);
  FigureSpec spec = force_figure(dir);
  spec.time_range = TimeRange{0.5, 4.5};
  const std::string script = gnuplot_script(csv, spec, dir / "x.png");
  // One x range, set before the first panel; no panel sets its own or autoscales x.
  const std::vector<std::string> xranges = script_lines(script, "set xrange");
  ASSERT_EQ(xranges.size(), 1u);
  EXPECT_EQ(xranges[0], "set xrange [0.5:4.5]");
  EXPECT_LT(script.find("set xrange"), script.find("\nplot "));
  EXPECT_EQ(script.find("autoscale x"), std::string::npos);
  // The left and right edges once for all panels; every plot area the same height.
  EXPECT_EQ(script_lines(script, "set lmargin").size(), 1u);
  EXPECT_EQ(script_lines(script, "set rmargin").size(), 1u);
  const std::vector<std::string> tops = script_lines(script, "set tmargin at screen ");
  const std::vector<std::string> bottoms = script_lines(script, "set bmargin at screen ");
  ASSERT_EQ(tops.size(), 2u);
  ASSERT_EQ(bottoms.size(), 2u);
  const auto value = [](const std::string& line) { return std::stod(line.substr(line.rfind(' ') + 1)); };
  EXPECT_NEAR(value(tops[0]) - value(bottoms[0]), value(tops[1]) - value(bottoms[1]), 1e-6);
  EXPECT_GT(value(bottoms[0]), value(tops[1]));  // the panels do not overlap
  // Each phase named once, in the strip above the first panel (above its top edge).
  const std::vector<std::string> labels = script_lines(script, "set label ");
  ASSERT_EQ(labels.size(), 2u);
  for (const std::string& l : labels) {
    const std::size_t at = l.find(", screen ");
    ASSERT_NE(at, std::string::npos) << l;
    EXPECT_GT(std::stod(l.substr(at + 9)), value(tops[0])) << l;
  }
  std::filesystem::remove_all(dir);
}

TEST(Figures, ADifferenceSeriesIsScaledAndBreaksAtMissingValues) {
  const auto dir = test::make_scratch_dir("fig_diff");
  const auto csv = write_force_log(dir);
  FigureSpec spec = force_figure(dir);
  spec.panels[1].series = {{"fz_ref_N", "ref - meas [mN]", "fz_meas_N", 1000.0}};
  const std::string script = gnuplot_script(csv, spec, dir / "x.png");
  // Columns: t 1, phase 2, fz_ref 3, fz_meas 4; an expression, so NaN rows break the line.
  EXPECT_NE(script.find("using 1:(1000*($3-$4))"), std::string::npos) << script;
  EXPECT_NE(script.find("using 1:($3)"), std::string::npos) << script;
  EXPECT_EQ(script.find("datafile missing"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hfpc::io
