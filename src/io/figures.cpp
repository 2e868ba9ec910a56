// SPDX-License-Identifier: Apache-2.0
#include "io/figures.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/atomic_file.hpp"
#include "io/video_writer.hpp"

namespace hfpc::io {

namespace {

std::vector<std::string> read_csv_header(const std::filesystem::path& csv_path) {
  std::ifstream in(csv_path);
  std::string line;
  if (!in || !std::getline(in, line)) throw std::invalid_argument(csv_path.string() + ": cannot read the CSV header");
  std::vector<std::string> names;
  std::stringstream fields(line);
  std::string name;
  while (std::getline(fields, name, ',')) names.push_back(name);
  return names;
}

std::size_t column_number(const std::vector<std::string>& header, const std::string& name,
                          const std::filesystem::path& csv_path) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i + 1;  // gnuplot counts columns from 1
  throw std::invalid_argument(csv_path.string() + ": no column '" + name + "' for the figure");
}

// A gnuplot string literal in double quotes.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// Shading colours of successive intervals (text is set in noenhanced mode so "_" stays literal).
constexpr const char* kPhaseColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};

const char* phase_color(std::size_t interval) { return kPhaseColors[interval % std::size(kPhaseColors)]; }

}  // namespace

std::optional<std::filesystem::path> find_gnuplot() { return find_executable("gnuplot"); }

namespace {

/// Pixel layout of a figure: the title, the label strip, then one slot per panel; every plot area has the same
/// left and right edges (one time axis) and the same height.
struct FigureLayout {
  static constexpr double kTitle_px = 34.0, kRow_px = 17.0, kStripPad_px = 6.0;
  static constexpr double kPanelTopGap_px = 10.0, kPanelBottomGap_px = 28.0, kXLabel_px = 22.0;
  static constexpr double kLeft_px = 84.0, kRightFraction = 0.76, kCharWidth_px = 8.0;
  static constexpr int kMaxRows = 3;
  double width_px, height_px, strip_px, panel_px;
  double plot_width_px() const { return kRightFraction * width_px - kLeft_px; }
  double screen_y(double from_top_px) const { return 1.0 - from_top_px / height_px; }
  double panel_top_px(std::size_t p) const {
    return kTitle_px + strip_px + static_cast<double>(p) * panel_px + kPanelTopGap_px;
  }
  double panel_bottom_px(std::size_t p) const {
    return kTitle_px + strip_px + static_cast<double>(p + 1) * panel_px - kPanelBottomGap_px;
  }
};

std::string series_using(std::size_t x, std::size_t y, std::optional<std::size_t> minus, double scale) {
  std::ostringstream u;
  u << x << ":(";
  if (scale != 1.0) u << scale << "*(";
  u << "$" << y;  // an expression, so that a NaN breaks the line instead of joining across it
  if (minus) u << "-$" << *minus;
  if (scale != 1.0) u << ")";
  u << ")";
  return u.str();
}

}  // namespace

std::string gnuplot_script(const std::filesystem::path& csv_path, const FigureSpec& spec,
                           const std::filesystem::path& png_path) {
  const std::vector<std::string> header = read_csv_header(csv_path);
  const std::size_t n_panels = std::max<std::size_t>(1, spec.panels.size());
  std::optional<TimeRange> range = spec.time_range;
  if (!range && !spec.shaded.empty()) range = TimeRange{spec.shaded.front().t0_s, spec.shaded.back().t1_s};
  FigureLayout layout{static_cast<double>(spec.width_px), 0.0, 0.0, static_cast<double>(spec.panel_height_px)};
  std::vector<PlacedLabel> labels;
  if (range)
    labels = place_interval_labels(spec.shaded, *range, layout.plot_width_px(), FigureLayout::kCharWidth_px,
                                   FigureLayout::kMaxRows);
  int rows = 0;
  for (const PlacedLabel& l : labels) rows = std::max(rows, l.row + 1);
  layout.strip_px = rows > 0 ? rows * FigureLayout::kRow_px + FigureLayout::kStripPad_px : 0.0;
  layout.height_px = FigureLayout::kTitle_px + layout.strip_px + static_cast<double>(n_panels) * layout.panel_px +
                     FigureLayout::kXLabel_px;
  std::ostringstream gp;
  gp << "size_spec = '" << spec.width_px << "," << static_cast<int>(layout.height_px) << "'\n"
     << "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
     << "  eval('set terminal pngcairo noenhanced size '.size_spec.' font \"DejaVu Sans,11\"')\n"
     << "} else {\n"
     << "  eval('set terminal png noenhanced size '.size_spec)\n"
     << "}\n"
     << "set output " << quoted(png_path.string()) << "\n"
     << "set datafile separator comma\n"
     << "set datafile columnheaders\n"  // "nan" cells stay NaN, which breaks a line: no set point, no line
     << "set grid\n"
     << "set lmargin at screen " << FigureLayout::kLeft_px / layout.width_px << "\n"
     << "set rmargin at screen " << FigureLayout::kRightFraction << "\n"
     << "set multiplot title " << quoted(spec.title) << "\n";
  // One time axis for every panel, so that the phase bands line up.
  if (range) gp << "set xrange [" << range->t0_s << ":" << range->t1_s << "]\n";
  for (std::size_t p = 0; p < spec.panels.size(); ++p) {
    const PlotPanel& panel = spec.panels[p];
    const std::size_t x = column_number(header, panel.x_column, csv_path);
    gp << "unset object\nunset label\n"
       << "set tmargin at screen " << layout.screen_y(layout.panel_top_px(p)) << "\n"
       << "set bmargin at screen " << layout.screen_y(layout.panel_bottom_px(p)) << "\n";
    for (std::size_t i = 0; i < spec.shaded.size(); ++i) {
      const ShadedInterval& s = spec.shaded[i];
      gp << "set object " << i + 1 << " rect from " << s.t0_s << ", graph 0 to " << s.t1_s
         << ", graph 1 behind fillcolor rgb '" << phase_color(i) << "' fillstyle transparent solid 0.12 noborder\n";
    }
    if (p == 0)
      for (std::size_t k = 0; k < labels.size(); ++k) {
        const PlacedLabel& l = labels[k];
        const double y_px = FigureLayout::kTitle_px + layout.strip_px - FigureLayout::kStripPad_px -
                            (l.row + 0.5) * FigureLayout::kRow_px;
        gp << "set label " << k + 1 << " " << quoted(l.text) << " at first " << l.x_s << ", screen "
           << layout.screen_y(y_px) << " center front textcolor rgb '" << phase_color(l.interval) << "'\n";
      }
    gp << "set key outside right top box opaque title " << quoted(panel.title) << "\n"
       << "set xlabel " << quoted(p + 1 == spec.panels.size() ? panel.x_label : std::string()) << "\n"
       << "set ylabel " << quoted(panel.y_label) << "\n"
       << "plot ";
    if (panel.series.empty()) throw std::invalid_argument(spec.output_png.string() + ": a panel without series");
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const PlotSeries& series = panel.series[s];
      const std::size_t y = column_number(header, series.column, csv_path);
      std::optional<std::size_t> minus;
      if (!series.minus_column.empty()) minus = column_number(header, series.minus_column, csv_path);
      gp << (s > 0 ? ", \\\n     " : "") << quoted(csv_path.string()) << " using "
         << series_using(x, y, minus, series.scale) << " with lines linewidth 1.5 title "
         << quoted(series.title.empty() ? series.column : series.title);
    }
    // A zero line: a reference, and valid points for a panel whose data has none (e.g. no force error before an
    // early safe stop), which gnuplot would otherwise refuse to scale.
    if (panel.zero_line) gp << ", \\\n     0 with lines dashtype 2 linecolor rgb 'gray' notitle";
    gp << "\n";
  }
  gp << "unset multiplot\nset output\n";
  return gp.str();
}

FigureResult render_figure(const std::filesystem::path& csv_path, const FigureSpec& spec) {
  const std::optional<std::filesystem::path> gnuplot = find_gnuplot();
  if (!gnuplot) return {false, "figures skipped: gnuplot not found"};
  const std::filesystem::path png = spec.output_png;
  const std::string hidden_stem = std::string(".").append(png.filename().string());
  const std::filesystem::path temp_png = png.parent_path() / (hidden_stem + ".tmp.png");
  const std::filesystem::path script_path = png.parent_path() / (hidden_stem + ".gp");
  const std::filesystem::path log_path = png.parent_path() / (hidden_stem + ".gnuplot.log");
  const auto cleanup = [&] {
    std::error_code ec;
    std::filesystem::remove(temp_png, ec);
    std::filesystem::remove(script_path, ec);
    std::filesystem::remove(log_path, ec);
  };
  try {
    write_file_atomic(script_path, gnuplot_script(csv_path, spec, temp_png));
  } catch (const std::exception& e) {
    cleanup();
    return {false, std::string("figure ") + png.filename().string() + " skipped: " + e.what()};
  }
  // posix_spawn rather than fork: safe in a multi-threaded process (no allocation in the child).
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const std::string gnuplot_path = gnuplot->string();
  const std::string script_arg = script_path.string();
  char* const argv[] = {const_cast<char*>("gnuplot"), const_cast<char*>(script_arg.c_str()), nullptr};
  pid_t pid = -1;
  const int spawn_error = ::posix_spawn(&pid, gnuplot_path.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  const bool ran = spawn_error == 0 && ::waitpid(pid, &status, 0) == pid;
  std::string gnuplot_log;
  {
    std::ifstream log(log_path);
    std::ostringstream text;
    text << log.rdbuf();
    gnuplot_log = text.str();
  }
  if (!ran || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || !std::filesystem::exists(temp_png)) {
    cleanup();
    return {false, "figure " + png.filename().string() + " failed: gnuplot " +
                       (ran && WIFEXITED(status) ? "exited with " + std::to_string(WEXITSTATUS(status))
                                                 : std::string("did not run")) +
                       (gnuplot_log.empty() ? "" : ": " + gnuplot_log)};
  }
  std::error_code ec;
  std::filesystem::rename(temp_png, png, ec);
  cleanup();
  if (ec) return {false, "figure " + png.filename().string() + " failed: " + ec.message()};
  return {true, ""};
}

}  // namespace hfpc::io
