// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <limits>

#include "io/figures.hpp"

namespace hfpc::io {

double label_width_s(const std::string& text, const TimeRange& range, double plot_width_px, double char_width_px) {
  constexpr double kPaddingChars = 1.0;  // half a character of space either side
  return (static_cast<double>(text.size()) + kPaddingChars) * char_width_px / plot_width_px * (range.t1_s - range.t0_s);
}

namespace {

struct Candidate {
  double x_s;
  double half_width_s;
};

Candidate centred_inside(double centre_s, double width_s, const TimeRange& range) {
  const double half = 0.5 * width_s;
  const double lo = range.t0_s + half, hi = range.t1_s - half;
  return {lo <= hi ? std::clamp(centre_s, lo, hi) : 0.5 * (range.t0_s + range.t1_s), half};
}

/// The lowest row whose last label ends left of the candidate, or -1.
int free_row(const std::vector<double>& row_end_s, const Candidate& c) {
  for (std::size_t row = 0; row < row_end_s.size(); ++row)
    if (row_end_s[row] <= c.x_s - c.half_width_s) return static_cast<int>(row);
  return -1;
}

}  // namespace

std::vector<PlacedLabel> place_interval_labels(const std::vector<ShadedInterval>& intervals, const TimeRange& range,
                                               double plot_width_px, double char_width_px, int max_rows) {
  std::vector<PlacedLabel> placed;
  std::vector<double> row_end_s(static_cast<std::size_t>(std::max(max_rows, 1)),
                                -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    const ShadedInterval& s = intervals[i];
    const double t0 = std::max(s.t0_s, range.t0_s), t1 = std::min(s.t1_s, range.t1_s);
    if (!(t1 > t0) || s.name.empty()) continue;
    std::string text = s.name;
    Candidate c = centred_inside(0.5 * (t0 + t1), label_width_s(text, range, plot_width_px, char_width_px), range);
    int row = free_row(row_end_s, c);
    if (row < 0 && text.size() > 4) {
      text = text.substr(0, 3) + ".";
      c = centred_inside(0.5 * (t0 + t1), label_width_s(text, range, plot_width_px, char_width_px), range);
      row = free_row(row_end_s, c);
    }
    if (row < 0) {  // right of the row that ends first
      row = static_cast<int>(std::min_element(row_end_s.begin(), row_end_s.end()) - row_end_s.begin());
      c.x_s = row_end_s[static_cast<std::size_t>(row)] + c.half_width_s;
    }
    row_end_s[static_cast<std::size_t>(row)] = c.x_s + c.half_width_s;
    placed.push_back({text, c.x_s, row, i});
  }
  return placed;
}

}  // namespace hfpc::io
