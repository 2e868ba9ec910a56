// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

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

}  // namespace
}  // namespace hfpc::io
