// SPDX-License-Identifier: Apache-2.0
#pragma once
// The cycle of `hfpc run`, as a CycleHandler of the control loop: the supervisor's input filters, the contact task,
// the supervisor's verdict; then the record of the cycle (what the metrics need, the ground-truth safety figures
// when a simulator gives them, the log.csv row). Nothing here allocates per cycle.
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "app/control_loop.hpp"
#include "app/run_log.hpp"
#include "io/console.hpp"
#include "model/collision_geometry.hpp"
#include "sim/mjcf_builder.hpp"
#include "sim/simulated_robot.hpp"
#include "task/contact_task.hpp"
#include "task/phase_plan.hpp"
#include "task/supervisor.hpp"

namespace hfpc::app {

/// What the metrics need of every control cycle.
struct CycleRecord {
  double t_s;
  double force_ref_N;
  double force_meas_N;
  double force_true_N;       ///< NaN without ground truth
  double force_true_norm_N;  ///< magnitude of the true contact force; NaN without ground truth
  double xy_error_mm;
  double orientation_error_deg;
  double step_us;
  bool in_window;
  task::Phase phase;
};

/// Extremes over the task, per cycle: commands and ground truth.
struct RunExtremes {
  double max_button_travel_m = 0.0;
  bool nan_torque = false;
  double max_torque_ratio = 0.0;
  double max_true_force_N = 0.0;
  double min_link_clearance_m = sim::kLinkClearanceRange_m;
  int closest_link = -1;
  std::array<double, model::kNumLinkCapsules> min_clearance_by_link_m = filled(sim::kLinkClearanceRange_m);
  std::uint64_t link_contact_cycles = 0;
  double min_supervisor_clearance_m = std::numeric_limits<double>::infinity();

 private:
  static std::array<double, model::kNumLinkCapsules> filled(double value) {
    std::array<double, model::kNumLinkCapsules> a;
    a.fill(value);
    return a;
  }
};

/// The grasp after the drag (issue 12) cycle by cycle, from the ground truth (the object's pose) and the
/// measurement (the palm from q, the hand's motor).
struct GraspTrack {
  bool attempted = false;  ///< the hand started closing
  double rest_z_m = 0.0;   ///< the object's height then
  double lift_m = 0.0;     ///< its highest rise above rest_z_m while lifted
  bool lift_started = false;
  double lift_start_drop_m = 0.0;  ///< the palm's height minus the object's when the lift began
  bool dropped = false;            ///< the object fell 2 cm or more below the palm while lifted or held
  bool hold_started = false;
  Vector3 hold_start_p_ee_m = Vector3::Zero();  ///< the object in the palm frame when the hold began
  double hold_slip_m = 0.0;
  double closure = 0.0;  ///< the hand's measured closure in the last cycle of the hold
  double motor_effort_max_Nm = 0.0;
  double last_z_m = 0.0;  ///< the object's height in the last cycle
};

class ScenarioCycle final : public CycleHandler {
 public:
  /// max_cycles: the records are reserved for that many cycles (more would allocate). truth: the simulated robot
  /// whose ground truth is recorded, or nullptr for a real robot (the extremes' ground-truth figures stay unset).
  /// log: nullptr writes no log.csv; otherwise every log_every_n_cycles-th cycle gets its row (the records keep
  /// every cycle). The progress bar totals the time so far plus what the task's phase plan has left, and shows the
  /// phase.
  ScenarioCycle(const model::RobotModel& model, task::ContactTask& task, task::Supervisor& supervisor,
                const sim::SimulatedRobot* truth, RunLog* log, io::ProgressBar& progress, std::size_t max_cycles,
                const task::PhasePlan& plan, int log_every_n_cycles = 1);

  bool finished() const override { return task_.finished(); }
  std::optional<RobotCommand> update(const CycleContext& cycle) override;
  void record(const CycleContext& cycle, const RobotCommand& sent, double step_us) override;

  const std::vector<CycleRecord>& records() const { return records_; }
  const RunExtremes& extremes() const { return extremes_; }
  const GraspTrack& grasp() const { return grasp_; }
  /// Called once, 1 s into the grasp's hold (the snapshot of the hand holding the object; not a per-cycle path).
  void on_hold(std::function<void()> callback) { on_hold_ = std::move(callback); }
  /// Adds a callback called at the end of every record() with the cycle's record, the world still in the state it
  /// was measured in (a video's frames, the live viewer; their cost is their own, the loop's results do not depend
  /// on them).
  void on_record(std::function<void(const CycleRecord&)> callback) { on_record_.push_back(std::move(callback)); }

 private:
  void record_truth(const sim::GroundTruth& truth);
  void track_grasp(const sim::GroundTruth& truth);
  void write_row(double t_s, const RobotCommand& sent, double step_us, const sim::GroundTruth* truth,
                 const Vector3& e_xyz);

  const model::RobotModel& model_;
  task::ContactTask& task_;
  task::Supervisor& supervisor_;
  const sim::SimulatedRobot* truth_;
  RunLog* log_;
  std::uint64_t log_every_n_cycles_;
  io::ProgressBar& progress_;
  task::PhasePlan plan_;
  RobotMeasurement measurement_;  ///< this cycle's, filtered
  std::vector<CycleRecord> records_;
  RunExtremes extremes_;
  GraspTrack grasp_;
  std::function<void()> on_hold_;
  std::vector<std::function<void(const CycleRecord&)>> on_record_;
  double hold_start_t_s_ = 0.0;
};

}  // namespace hfpc::app
