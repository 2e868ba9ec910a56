// SPDX-License-Identifier: Apache-2.0
#pragma once
// Figures through gnuplot as a subprocess: a CSV log (with a header row) plus a description of the panels
// gives one PNG (pngcairo when available, else the libgd png terminal). A missing gnuplot never fails a run:
// render_figure() then returns rendered = false and "figures skipped: gnuplot not found".
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hfpc::io {

struct PlotSeries {
  PlotSeries(std::string column_name, std::string legend = "", std::string subtracted_column = "",
             double value_scale = 1.0)
      : column(std::move(column_name)),
        title(std::move(legend)),
        minus_column(std::move(subtracted_column)),
        scale(value_scale) {}
  std::string column;        ///< CSV header name, e.g. "fz_meas_N"
  std::string title;         ///< legend text; the column name when empty
  std::string minus_column;  ///< when set, the series is column - minus_column (e.g. reference - actual)
  double scale = 1.0;        ///< applied to the value last (e.g. 1000 for m -> mm)
};

struct PlotPanel {
  std::string title;  ///< the legend's heading
  std::string x_column = "t_s";
  std::string x_label = "time [s]";
  std::string y_label;  ///< with units, e.g. "force [N]"
  std::vector<PlotSeries> series;
  /// A dashed zero line (a reference for errors); off for a quantity far from zero such as a height.
  bool zero_line = true;
};

/// A time interval shaded on every panel and named in the strip above the first (e.g. a task phase).
struct ShadedInterval {
  double t0_s = 0.0;
  double t1_s = 0.0;
  std::string name;
};

/// The one time axis of every panel of a figure.
struct TimeRange {
  double t0_s = 0.0;
  double t1_s = 1.0;
};

struct FigureSpec {
  std::filesystem::path output_png;
  std::string title;
  std::vector<PlotPanel> panels;
  std::vector<ShadedInterval> shaded;
  /// Shared by every panel; unset: the span of the shaded intervals (autoscaled when there are none).
  std::optional<TimeRange> time_range;
  int width_px = 1200;
  int panel_height_px = 330;
};

/// A name of the label strip: centred at x_s on row `row` (0 next to the plot), possibly abbreviated.
struct PlacedLabel {
  std::string text;
  double x_s = 0.0;
  int row = 0;
  std::size_t interval = 0;  ///< index into the intervals
};

/// Places the intervals' names within [range.t0_s, range.t1_s] so that no two on one row overlap: each at its
/// interval's centre (moved inside the range), on the lowest of max_rows rows where it fits; a name that fits on
/// no row is abbreviated (three letters and a dot), and if that fits nowhere either, moved right of the row that
/// ends first. Widths are estimated as char_width_px per character on a plot plot_width_px wide. Intervals
/// outside the range get no label.
std::vector<PlacedLabel> place_interval_labels(const std::vector<ShadedInterval>& intervals, const TimeRange& range,
                                               double plot_width_px, double char_width_px, int max_rows);
/// The width a label takes on the time axis under the same estimate.
double label_width_s(const std::string& text, const TimeRange& range, double plot_width_px, double char_width_px);

struct FigureResult {
  bool rendered = false;
  std::string message;  ///< why it was skipped or failed; empty on success
};

/// The first executable "gnuplot" on $PATH.
std::optional<std::filesystem::path> find_gnuplot();

/// The gnuplot script for spec (column names resolved against the CSV header). Throws std::invalid_argument
/// naming a missing column.
std::string gnuplot_script(const std::filesystem::path& csv_path, const FigureSpec& spec,
                           const std::filesystem::path& png_path);

/// Renders spec from csv_path; the PNG appears atomically. Never throws.
FigureResult render_figure(const std::filesystem::path& csv_path, const FigureSpec& spec);

}  // namespace hfpc::io
