// SPDX-License-Identifier: Apache-2.0
#include "io/console.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include <unistd.h>

namespace hfpc::io {

ProgressBar::ProgressBar(double total_sim_time_s, std::FILE* stream, ProgressOptions options)
    : total_sim_time_s_(total_sim_time_s),
      stream_(stream),
      options_(options),
      enabled_(stream != nullptr && (options.force_enabled || ::isatty(::fileno(stream)) == 1)),
      start_(std::chrono::steady_clock::now()) {
  lines_ = stream != nullptr && !enabled_;
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::format_line(char* buffer, std::size_t size, double sim_time_s, double total_sim_time_s,
                              double realtime_factor, int bar_width_chars, const char* label) noexcept {
  const double total_s = std::max(total_sim_time_s, sim_time_s);  // a plan overrun never shows past 100 %
  const double fraction = total_s > 0.0 ? std::clamp(sim_time_s / total_s, 0.0, 1.0) : 1.0;
  constexpr int kMaxBar = 100;
  char bar[kMaxBar + 1];
  const int width = std::clamp(bar_width_chars, 1, kMaxBar);
  const int filled = static_cast<int>(std::lround(fraction * width));
  for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
  bar[width] = '\0';
  char eta[32] = "ETA -";
  if (realtime_factor > 0.0) std::snprintf(eta, sizeof eta, "ETA %.0f s", (total_s - sim_time_s) / realtime_factor);
  std::snprintf(buffer, size, "[%s] %5.1f %%  %s%st = %.2f / %.2f s  %s  %.1fx real time", bar, 100.0 * fraction,
                label != nullptr ? label : "", label != nullptr ? "  " : "", sim_time_s, total_s, eta, realtime_factor);
}

double ProgressBar::wall_s() const noexcept {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressBar::draw(double sim_time_s, double elapsed_wall_s) noexcept {
  char line[256];
  format_line(line, sizeof line, sim_time_s, total_sim_time_s_,
              elapsed_wall_s > 0.0 ? sim_time_s / elapsed_wall_s : 0.0, options_.bar_width_chars, label_);
  std::fprintf(stream_, "\r%s\033[K", line);
  std::fflush(stream_);
  drawn_ = true;
  last_draw_wall_s_ = elapsed_wall_s;
}

void ProgressBar::update(double sim_time_s) noexcept {
  last_sim_time_s_ = sim_time_s;
  if (!enabled_ || finished_) return;
  const double wall = wall_s();
  if (wall < options_.min_wall_s) return;
  if (drawn_ && wall - last_draw_wall_s_ < options_.redraw_period_s) return;
  draw(sim_time_s, wall);
}

void ProgressBar::update(double sim_time_s, double total_sim_time_s, const char* label) noexcept {
  total_sim_time_s_ = total_sim_time_s;
  const bool relabelled = label != nullptr && (label_ == nullptr || std::strcmp(label, label_) != 0);
  label_ = label;
  if (lines_ && relabelled && !finished_) {
    std::fprintf(stream_, "hfpc: %s  t = %.2f s of %.2f s planned\n", label, sim_time_s,
                 std::max(total_sim_time_s, sim_time_s));
    std::fflush(stream_);
  }
  update(sim_time_s);
}

void ProgressBar::finish() noexcept {
  if (finished_) return;
  finished_ = true;
  if (!enabled_ || !drawn_) return;
  draw(last_sim_time_s_, wall_s());
  std::fputc('\n', stream_);
  std::fflush(stream_);
}

TextTable::TextTable(std::vector<std::string> headers) : headers_(std::move(headers)) {}

void TextTable::add_row(std::vector<std::string> cells) {
  if (cells.size() != headers_.size())
    throw std::invalid_argument("TextTable: row has " + std::to_string(cells.size()) + " cells, expected " +
                                std::to_string(headers_.size()));
  rows_.push_back(std::move(cells));
}

std::string TextTable::number(double value, int decimals) {
  if (std::isnan(value)) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

namespace {
bool looks_numeric(const std::string& cell) {
  if (cell == "-") return true;
  char* end = nullptr;
  std::strtod(cell.c_str(), &end);
  return !cell.empty() && end == cell.c_str() + cell.size();
}
}  // namespace

std::string TextTable::render() const {
  std::vector<std::size_t> widths(headers_.size());
  for (std::size_t c = 0; c < headers_.size(); ++c) {
    widths[c] = headers_[c].size();
    for (const auto& row : rows_) widths[c] = std::max(widths[c], row[c].size());
  }
  const auto render_row = [&](const std::vector<std::string>& cells, bool align_numbers) {
    std::string line;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string padding(widths[c] - cells[c].size(), ' ');
      const bool right = align_numbers && looks_numeric(cells[c]);
      line += (c > 0 ? "  " : "") + (right ? padding + cells[c] : cells[c] + (c + 1 < cells.size() ? padding : ""));
    }
    return line + "\n";
  };
  std::string text = render_row(headers_, false);
  std::string rule;
  for (std::size_t c = 0; c < widths.size(); ++c) rule += (c > 0 ? "  " : "") + std::string(widths[c], '-');
  text += rule + "\n";
  for (const auto& row : rows_) text += render_row(row, true);
  return text;
}

}  // namespace hfpc::io
