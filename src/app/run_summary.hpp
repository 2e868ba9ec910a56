// SPDX-License-Identifier: Apache-2.0
#pragma once
// summary.json of `hfpc run` as a typed struct, with its JSON conversion both ways: the run writes it, the sweep
// and the scenario tests read it back. The field names and the layout are summary.json's own (README, docs).
// Reading is lenient, as summaries of earlier versions lack fields: a missing or null number reads as NaN, and
// RunSummary::missing lists every missing key by its dotted path ("safety.nan_torque").
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hfpc::app {

struct ErrorStats {
  double error_min_N = 0.0, error_max_N = 0.0, error_rms_N = 0.0;  ///< set point - measured (compensated F/T)
  double true_error_min_N = 0.0, true_error_max_N = 0.0, true_error_rms_N = 0.0;  ///< set point - true (MuJoCo)
};

struct SegmentSummary : ErrorStats {
  double setpoint_N = 0.0;
  std::array<double, 2> window_s{};
};

struct ForceSummary : ErrorStats {
  std::array<double, 2> window_s{};  ///< first segment's start to last segment's end; NaN without segments
  double peak_N = 0.0;               ///< largest true contact force magnitude over the task
  double contact_peak_N = 0.0;       ///< the same in the contact phase
  std::vector<SegmentSummary> segments;
};

struct TrackingSummary {
  double position_rms_mm = 0.0, position_max_mm = 0.0, orientation_max_deg = 0.0;
};

struct ObjectSummary {
  double displacement_m = 0.0;
  std::optional<double> overhang_m;  ///< the ruler's; null for other objects
  double button_travel_max_m = 0.0;
};

/// The grasp after the drag (issue 12), from the ground truth: null in summary.json when the scenario has none.
struct GraspSummary {
  bool attempted = false;             ///< the hand started closing
  bool success = false;               ///< lifted >= kGraspLiftMin_m, slipped < kGraspSlipMax_m in the hold, put back
  double lift_m = 0.0;                ///< highest rise of the object above where it lay when the hand closed
  double hold_slip_m = 0.0;           ///< largest motion of the object in the palm frame during the hold
  double closure = 0.0;               ///< the hand's measured closure at the end of the hold
  double motor_effort_max = 0.0;      ///< largest hand motor torque during the grasp (Nm)
  std::optional<std::string> reason;  ///< why it failed; null on success
};
inline constexpr double kGraspLiftMin_m = 0.08;
inline constexpr double kGraspSlipMax_m = 0.01;

struct StepTimeSummary {
  double median = 0.0, p99 = 0.0, max = 0.0;  ///< wall-clock time of a cycle's update, us
};

struct CalibrationSummary {
  double mass_kg = 0.0;
  std::array<double, 3> com_m{};
  double residual_rms_N = 0.0;
};

struct SafetySummary {
  std::optional<std::string> supervisor_fault;
  std::optional<double> supervisor_fault_time_s;
  double safety_limit_N = 0.0;
  double max_true_force_N = 0.0;
  double max_abs_torque_ratio = 0.0;
  bool nan_torque = false;
  bool unsafe = false;
  std::uint64_t rejected_ft_samples = 0;
  std::uint64_t rejected_q_samples = 0;
  double min_link_clearance_m = 0.0;
  std::optional<std::string> closest_link;
  std::uint64_t link_contacts = 0;  ///< cycles with a true link contact
  double link_clearance_range_m = 0.0;
  std::map<std::string, double> min_link_clearance_by_link_m;
  std::optional<double> min_supervisor_link_clearance_m;
};

/// One success criterion of the run (run_success.hpp): value `relation` limit, and whether it held.
struct CriterionSummary {
  std::string name;
  double value = 0.0;
  double limit = 0.0;
  std::string relation;  ///< "<=" or ">="
  bool met = false;
};

/// A run against a robot over a transport (`hfpc run --robot fri://...`): what the link did.
struct RemoteSummary {
  std::string robot;               ///< fri://HOST:PORT as given
  std::string ft;                  ///< netft://HOST:PORT as given
  StepTimeSummary round_trip_us;   ///< measurement datagram received -> command datagram sent, us
  std::uint64_t round_trips = 0;   ///< cycles in round_trip_us
  bool realtime_priority = false;  ///< SCHED_FIFO was granted
  bool memory_locked = false;      ///< mlockall was granted
  nlohmann::json counters;         ///< FRI and Net F/T counters (io::FriRobot, io::FriRemote, io::NetFtClient)
};

struct PhaseEventSummary {
  double t_s = 0.0;
  std::string from, to, reason;
};

struct RunSummary {
  nlohmann::json hfpc;  ///< io::hfpc_version_json()
  std::string scenario;
  std::string scenario_file;           ///< absolute path of the scenario file as given
  std::vector<std::string> overrides;  ///< every --set KEY=VALUE, in order
  std::string controller;
  /// The calibration.yaml the run compensated with (absolute), or null: identified in this run (calibration.yaml
  /// beside summary.json).
  std::optional<std::string> calibration_file;
  std::string plant_profile;  ///< "realistic" | "ideal", also plant.profile
  std::string log;            ///< log.csv as written: "full", "decimate:N" (every Nth cycle) or "none"
  bool success = false;
  std::vector<CriterionSummary> success_criteria;
  bool aborted = false;
  std::optional<std::string> abort_reason;
  double sim_time_s = 0.0;  ///< the robot's clock at the end; over FRI summary.json names it robot_time_s
  double wall_time_s = 0.0;
  double realtime_factor = 0.0;
  double calibration_sim_time_s = 0.0;
  ForceSummary force;
  TrackingSummary tracking;
  ObjectSummary object;
  std::optional<GraspSummary> grasp;
  StepTimeSummary control_step_us;
  CalibrationSummary calibration;
  SafetySummary safety;
  nlohmann::json plant;  ///< the plant as simulated, an echo of the configuration (run_outputs.hpp)
  std::uint64_t seed = 0;
  double table_height_offset_m = 0.0;
  std::vector<PhaseEventSummary> phases;
  /// False when the robot is real (no simulator in the process): summary.json then has "ground_truth": false and
  /// none of the ground-truth figures (true force errors and peaks, object, true link clearances, plant); success
  /// is null when a success criterion needs ground truth, unsafe is null unless a known figure shows it.
  bool ground_truth = true;
  bool success_needs_ground_truth = false;  ///< a success criterion is on the object (overhang, displacement, ...)
  std::optional<RemoteSummary> remote;

  /// Filled by from_json only: the dotted keys the file lacked.
  std::set<std::string> missing;
  bool has(const std::string& dotted_key) const { return missing.count(dotted_key) == 0; }
};

nlohmann::json to_json(const RunSummary& summary);
RunSummary run_summary_from_json(const nlohmann::json& j);
/// Reads summary.json; throws io::OutputError when the file cannot be read or parsed.
RunSummary read_run_summary(const std::filesystem::path& file);

/// The one safety verdict of a run: a NaN torque, a commanded torque over a joint's limit, or a true contact force
/// above the safety limit without an abort. std::nullopt when a figure is unknown (NaN) and the known ones are
/// all fine.
std::optional<bool> unsafe_verdict(std::optional<bool> nan_torque, double max_abs_torque_ratio, double max_true_force_N,
                                   double safety_limit_N, bool aborted);

}  // namespace hfpc::app
