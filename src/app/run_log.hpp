// SPDX-License-Identifier: Apache-2.0
#pragma once
// log.csv of `hfpc run`: its columns declared once, by name, unit and shape, as an X-macro list (in the spirit
// of MuJoCo's MJDATA_POINTERS field lists). The header, the column indices and the typed setters all come from
// the list, so a row is filled by column id with its width checked at compile time, never by offset arithmetic.
#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "io/csv_log.hpp"
#include "model/types.hpp"

namespace hfpc::app {

/// How one entry of the list expands into CSV columns.
enum class ColumnShape {
  one,     ///< name_unit
  text,    ///< name (a short text cell)
  joints,  ///< name1_unit .. name7_unit
  pose,    ///< prefix + x_ws_m y_ws_m z_ws_m psi_rad theta_rad phi_rad (palm position and ZYZ angles in {ws})
  wrench,  ///< prefix + fx_ws_N fy_ws_N fz_ws_N tx_ws_Nm ty_ws_Nm tz_ws_Nm
};

constexpr std::size_t column_width(ColumnShape shape) {
  switch (shape) {
    case ColumnShape::joints:
      return kNumJoints;
    case ColumnShape::pose:
    case ColumnShape::wrench:
      return 6;
    default:
      return 1;
  }
}

// X(id, name or prefix, unit, shape), in the order of log.csv's columns.
#define HFPC_RUN_LOG_COLUMNS(X)                                                                                        \
  X(t, "t", "s", one)                                                                                                  \
  X(phase, "phase", "", text)                                                                                          \
  X(q, "q", "rad", joints)                                                                                             \
  X(qd_est, "qd_est", "rad_s", joints)                                                                                 \
  X(tau_cmd, "tau_cmd", "Nm", joints)                                                                                  \
  X(pose_ws, "", "", pose)                                                                                             \
  X(ref_pose_ws, "ref_", "", pose)                                                                                     \
  X(ft_ws, "ft_", "", wrench)     /* compensated F/T contact wrench at the palm, {ws} */                               \
  X(true_ws, "true_", "", wrench) /* MuJoCo's contact wrench at the palm, {ws} */                                      \
  X(force_ref, "force_ref", "N", one)                                                                                  \
  X(force_meas, "force_meas", "N", one)                                                                                \
  X(force_true, "force_true", "N", one)                                                                                \
  X(force_err, "force_err", "N", one)                                                                                  \
  X(force_true_err, "force_true_err", "N", one)                                                                        \
  X(ex, "ex", "mm", one)                                                                                               \
  X(ey, "ey", "mm", one)                                                                                               \
  X(obj_x_ws, "obj_x_ws", "m", one)                                                                                    \
  X(obj_y_ws, "obj_y_ws", "m", one)                                                                                    \
  X(obj_z_ws, "obj_z_ws", "m", one)                                                                                    \
  X(obj_yaw, "obj_yaw", "rad", one)                                                                                    \
  X(button_travel, "button_travel", "m", one)                                                                          \
  X(pad_compression, "pad_compression", "m", one)                                                                      \
  X(in_window, "in_window", "", one)                                                                                   \
  X(torque_saturated, "torque_saturated", "", one)                                                                     \
  X(control_step, "control_step", "us", one)                                                                           \
  X(link_clearance, "link_clearance", "m", one)                 /* true, any measured link to table/object (MuJoCo) */ \
  X(link_contacts, "link_contacts", "", one)                    /* true link contacts this cycle */                    \
  X(sup_link_clearance, "sup_link_clearance", "m", one)         /* the supervisor's, to the believed table */          \
  X(contact_stiffness_est, "contact_stiffness_est", "N/m", one) /* the stiffness scheduling's estimate */              \
  X(force_gain_scale, "force_gain_scale", "", one)              /* applied to K_f, K_i along z */                      \
  X(force_oscillation_rms, "force_oscillation_rms", "N", one)   /* the oscillation monitor's RMS */                    \
  X(force_damping_z, "force_damping_z", "1/s", one)             /* B_f along z as applied */                           \
  X(tau_dob, "tau_dob", "Nm", joints)                           /* the disturbance observer's compensation */

enum class RunLogColumn : std::size_t {
#define HFPC_X(id, name, unit, shape) id,
  HFPC_RUN_LOG_COLUMNS(HFPC_X)
#undef HFPC_X
};

struct RunLogColumnSpec {
  const char* name;  ///< the name, or for pose and wrench the prefix of their six names
  const char* unit;
  ColumnShape shape;
};

inline constexpr std::array kRunLogColumnSpecs = {
#define HFPC_X(id, name, unit, shape) RunLogColumnSpec{name, unit, ColumnShape::shape},
    HFPC_RUN_LOG_COLUMNS(HFPC_X)
#undef HFPC_X
};

/// Index of the first CSV column of an entry.
constexpr std::size_t first_csv_column(RunLogColumn id) {
  std::size_t index = 0;
  for (std::size_t k = 0; k < static_cast<std::size_t>(id); ++k) index += column_width(kRunLogColumnSpecs[k].shape);
  return index;
}

constexpr std::size_t csv_width(RunLogColumn id) {
  return column_width(kRunLogColumnSpecs[static_cast<std::size_t>(id)].shape);
}

/// How much of the run log.csv keeps: every cycle (full), every Nth (decimate:N, the sweep's default decimate:10),
/// or no file at all (none). The metrics of summary.json come from every cycle either way.
struct RunLogMode {
  int every_n_cycles = 1;  ///< 0: none
  bool enabled() const { return every_n_cycles > 0; }
  /// "full", "decimate:N" or "none".
  std::string text() const;
};

/// "none", "full" or "decimate:N" (N in [1, 1000000]); throws io::ConfigError naming `option` otherwise.
RunLogMode parse_run_log_mode(std::string_view text, std::string_view option = "--log");

/// The entries only a simulator knows (MuJoCo's ground truth): absent from log.csv when the robot is real.
constexpr bool is_ground_truth(RunLogColumn id) {
  using C = RunLogColumn;
  switch (id) {
    case C::true_ws:
    case C::force_true:
    case C::force_true_err:
    case C::obj_x_ws:
    case C::obj_y_ws:
    case C::obj_z_ws:
    case C::obj_yaw:
    case C::button_travel:
    case C::pad_compression:
    case C::link_clearance:
    case C::link_contacts:
      return true;
    default:
      return false;
  }
}

/// Per entry, its first CSV column in a log without the ground-truth entries.
constexpr std::array<std::size_t, kRunLogColumnSpecs.size()> first_csv_columns_without_ground_truth() {
  std::array<std::size_t, kRunLogColumnSpecs.size()> first{};
  std::size_t index = 0;
  for (std::size_t k = 0; k < first.size(); ++k) {
    first[k] = index;
    if (!is_ground_truth(static_cast<RunLogColumn>(k))) index += column_width(kRunLogColumnSpecs[k].shape);
  }
  return first;
}

/// The CSV columns of the list, expanded in order; without the ground-truth entries when ground_truth is false.
std::vector<io::CsvColumn> run_log_columns(bool ground_truth = true);

/// log.csv: a CsvLogWriter addressed by column id. The setters never allocate; with ground_truth false the
/// ground-truth entries are not in the file and setting them does nothing.
class RunLog {
 public:
  explicit RunLog(std::filesystem::path path, bool ground_truth = true);

  template <RunLogColumn C>
  void set(double value) noexcept {
    static_assert(csv_width(C) == 1, "a one-column entry");
    if (present<C>()) writer_.set(column<C>(), value);
  }
  template <RunLogColumn C, int N>
  void set(const Eigen::Matrix<double, N, 1>& values) noexcept {
    static_assert(csv_width(C) == static_cast<std::size_t>(N), "the vector's size is the entry's width");
    if (present<C>()) writer_.set_range(column<C>(), values.data(), static_cast<std::size_t>(N));
  }
  template <RunLogColumn C>
  void set_text(std::string_view text) noexcept {
    static_assert(kRunLogColumnSpecs[static_cast<std::size_t>(C)].shape == ColumnShape::text, "a text entry");
    static_assert(!is_ground_truth(C), "text entries are not ground truth");
    writer_.set_text(column<C>(), text);
  }
  void end_row() noexcept { writer_.end_row(); }
  void close() { writer_.close(); }
  bool has_ground_truth() const noexcept { return ground_truth_; }

 private:
  template <RunLogColumn C>
  bool present() const noexcept {
    return ground_truth_ || !is_ground_truth(C);
  }
  /// The entry's first CSV column in this file: the ground-truth entries before it left out when absent.
  template <RunLogColumn C>
  std::size_t column() const noexcept {
    return ground_truth_ ? first_csv_column(C) : kFirstColumnWithoutGroundTruth[static_cast<std::size_t>(C)];
  }
  static constexpr std::array<std::size_t, kRunLogColumnSpecs.size()> kFirstColumnWithoutGroundTruth =
      first_csv_columns_without_ground_truth();

  bool ground_truth_;
  io::CsvLogWriter writer_;
};

}  // namespace hfpc::app
