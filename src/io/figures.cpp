// SPDX-License-Identifier: Apache-2.0
#include "io/figures.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/atomic_file.hpp"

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

}  // namespace

std::optional<std::filesystem::path> find_gnuplot() {
  const char* path_env = std::getenv("PATH");
  if (path_env == nullptr) return std::nullopt;
  std::stringstream dirs(path_env);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::filesystem::path candidate = std::filesystem::path(dir) / "gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate)) return candidate;
  }
  return std::nullopt;
}

std::string gnuplot_script(const std::filesystem::path& csv_path, const FigureSpec& spec,
                           const std::filesystem::path& png_path) {
  const std::vector<std::string> header = read_csv_header(csv_path);
  const int height_px = spec.panel_height_px * static_cast<int>(std::max<std::size_t>(1, spec.panels.size()));
  std::ostringstream gp;
  gp << "size_spec = '" << spec.width_px << "," << height_px << "'\n"
     << "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
     << "  eval('set terminal pngcairo noenhanced size '.size_spec.' font \"DejaVu Sans,11\"')\n"
     << "} else {\n"
     << "  eval('set terminal png noenhanced size '.size_spec)\n"
     << "}\n"
     << "set output " << quoted(png_path.string()) << "\n"
     << "set datafile separator comma\n"
     << "set datafile columnheaders\n"  // "nan" cells stay NaN, which breaks a line: no set point, no line
     << "set grid\n"
     << "set key outside right top box opaque\n"
     << "set lmargin 10\n"
     << "set rmargin at screen 0.76\n"  // same plot width on every panel whatever the legend widths
     << "set multiplot layout " << std::max<std::size_t>(1, spec.panels.size()) << ",1 title " << quoted(spec.title)
     << "\n";
  // One time axis for every panel, so that the phase bands line up.
  if (!spec.shaded.empty()) gp << "set xrange [" << spec.shaded.front().t0_s << ":" << spec.shaded.back().t1_s << "]\n";
  for (std::size_t p = 0; p < spec.panels.size(); ++p) {
    const PlotPanel& panel = spec.panels[p];
    const std::size_t x = column_number(header, panel.x_column, csv_path);
    gp << "unset object\nunset label\n";
    for (std::size_t i = 0; i < spec.shaded.size(); ++i) {
      const ShadedInterval& s = spec.shaded[i];
      const char* color = kPhaseColors[i % (sizeof kPhaseColors / sizeof kPhaseColors[0])];
      gp << "set object " << i + 1 << " rect from " << s.t0_s << ", graph 0 to " << s.t1_s
         << ", graph 1 behind fillcolor rgb '" << color << "' fillstyle transparent solid 0.12 noborder\n";
      if (p == 0)
        gp << "set label " << i + 1 << " " << quoted(s.name) << " at " << 0.5 * (s.t0_s + s.t1_s)
           << ", graph 0.94 center front\n";
    }
    gp << "set title " << quoted(panel.title) << "\n"
       << "set xlabel " << quoted(panel.x_label) << "\n"
       << "set ylabel " << quoted(panel.y_label) << "\n"
       << "plot ";
    if (panel.series.empty()) throw std::invalid_argument(spec.output_png.string() + ": a panel without series");
    for (std::size_t s = 0; s < panel.series.size(); ++s) {
      const PlotSeries& series = panel.series[s];
      const std::size_t y = column_number(header, series.column, csv_path);
      gp << (s > 0 ? ", \\\n     " : "") << quoted(csv_path.string()) << " using " << x << ":" << y
         << " with lines linewidth 1.5 title " << quoted(series.title.empty() ? series.column : series.title);
    }
    // A zero line: a reference, and valid points for a panel whose data has none (e.g. no force error before an
    // early safe stop), which gnuplot would otherwise refuse to scale.
    gp << ", \\\n     0 with lines dashtype 2 linecolor rgb 'gray' notitle\n";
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
