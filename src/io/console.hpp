// SPDX-License-Identifier: Apache-2.0
#pragma once
// Console output for the end user: a progress bar on stderr (drawn only on a terminal and only once the run
// has lasted more than a second; off a terminal, one line per phase instead) and a plain text table for the
// end-of-run summary.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace hfpc::io {

struct ProgressOptions {
  double min_wall_s = 1.0;       ///< draw nothing for shorter runs
  double redraw_period_s = 0.1;  ///< at most ten redraws a second
  int bar_width_chars = 30;
  bool force_enabled = false;  ///< draw the bar even when the stream is not a terminal (tests)
};

class ProgressBar {
 public:
  /// stream defaults to stderr (nullptr: silent). The bar is drawn when isatty(stream) (or force_enabled);
  /// otherwise every change of label prints one line ("hfpc: contact  t = 3.50 s of 21.30 s planned").
  explicit ProgressBar(double total_sim_time_s, std::FILE* stream = stderr, ProgressOptions options = {});
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  ~ProgressBar();

  /// Cheap when not redrawing (a clock read); never allocates.
  void update(double sim_time_s) noexcept;
  /// The same with the total re-planned (e.g. at a phase change: the time so far plus what the plan has left)
  /// and a label (a static string, e.g. the phase) shown on the bar. Never allocates.
  void update(double sim_time_s, double total_sim_time_s, const char* label) noexcept;
  /// Draws the final state (when anything was drawn) and ends the line.
  void finish() noexcept;
  /// The bar is drawn (a terminal, or forced).
  bool enabled() const { return enabled_; }
  /// One line per label change is printed instead (a stream that is not a terminal).
  bool prints_lines() const { return lines_; }

  /// "[#####.....]  42.0 %  contact  t = 2.10 / 5.00 s  ETA 1 s  35.2x real time" into buffer (always
  /// NUL-terminated; no label: that field is left out). Never shows more than 100 % nor t past the total; the ETA
  /// is the simulated time left at the real-time factor so far.
  static void format_line(char* buffer, std::size_t size, double sim_time_s, double total_sim_time_s,
                          double realtime_factor, int bar_width_chars, const char* label = nullptr) noexcept;

 private:
  void draw(double sim_time_s, double elapsed_wall_s) noexcept;
  double wall_s() const noexcept;

  double total_sim_time_s_;
  const char* label_ = nullptr;
  bool lines_ = false;
  std::FILE* stream_;
  ProgressOptions options_;
  bool enabled_;
  bool drawn_ = false;
  bool finished_ = false;
  double last_sim_time_s_ = 0.0;
  double last_draw_wall_s_ = -1.0;
  std::chrono::steady_clock::time_point start_;
};

/// A text table: columns padded to their widest cell, numbers right-aligned, text left-aligned.
class TextTable {
 public:
  explicit TextTable(std::vector<std::string> headers);
  /// Row with as many cells as headers (throws std::invalid_argument otherwise).
  void add_row(std::vector<std::string> cells);
  std::string render() const;

  /// Fixed-point text of a number with the given decimals; "-" for NaN.
  static std::string number(double value, int decimals);

 private:
  std::vector<std::string> headers_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace hfpc::io
