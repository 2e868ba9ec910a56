// SPDX-License-Identifier: Apache-2.0
#include "app/sim_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "app/control_loop.hpp"
#include "app/exit_codes.hpp"
#include "app/sim_robot_adapter.hpp"
#include "io/console.hpp"
#include "sensing/calibration.hpp"

namespace hfpc::app {

namespace {

/// Joint-space quintic to q_goal under the approach controller, as a cycle of the control loop. With
/// `until_still`, it then holds q_goal until every joint's estimated speed has stayed below the calibration's
/// settle speed for its hold time (at most settle_max_s); without, it ends when the quintic ends.
class JointMoveCycle final : public CycleHandler {
 public:
  JointMoveCycle(const RobotInterface& robot, const model::RobotModel& model, const task::CalibrationTaskConfig& config,
                 const JointVector& q_goal, bool until_still)
      : config_(config), until_still_(until_still), rates_(config.approach.velocity_smoothing_alpha) {
    const RobotMeasurement measurement = robot.measure();
    mover_.configure(model, config.approach);
    mover_.activate(measurement, robot.applied_command_Nm());
    const double duration = task::joint_move_duration(model, config, measurement.q_msr_rad, q_goal);
    const control::Outcome planned = mover_.plan_to_joints(measurement.time_s, q_goal, duration);
    if (!planned.ok) throw std::runtime_error("calibration: joint move refused: " + planned.message);
    t_end_ = measurement.time_s + duration;
    rates_.reset(measurement.q_msr_rad);
  }

  std::optional<RobotCommand> update(const CycleContext& cycle) override {
    const RobotMeasurement& measurement = cycle.measurement;
    if (cycle.index > 0) rates_.update(measurement.q_msr_rad, cycle.dt_s);
    const double t = measurement.time_s;
    if (t >= t_end_) {
      if (!until_still_ || t >= t_end_ + config_.settle_max_s) return std::nullopt;
      if (rates_.velocity().cwiseAbs().maxCoeff() < config_.settle_speed_rad_s) {
        if (still_since_ < 0.0) still_since_ = t;
        if (t - still_since_ >= config_.settle_hold_s) return std::nullopt;
      } else {
        still_since_ = -1.0;
      }
    }
    return mover_.update(t, cycle.dt_s, measurement);
  }

 private:
  const task::CalibrationTaskConfig& config_;
  bool until_still_;
  control::ApproachController mover_;
  control::ExponentialRateEstimator<kNumJoints> rates_;
  double t_end_ = 0.0;
  double still_since_ = -1.0;
};

void move_to_joints(RobotInterface& robot, const model::RobotModel& model, const task::CalibrationTaskConfig& config,
                    const JointVector& q_goal, bool until_still) {
  if ((robot.measure().q_msr_rad - q_goal).cwiseAbs().maxCoeff() < 1e-6 && !until_still) return;
  JointMoveCycle move(robot, model, config, q_goal, until_still);
  run_control_loop(robot, move);
}

/// The calibration task's tour of poses, with its progress bar.
class CalibrationTourCycle final : public CycleHandler {
 public:
  CalibrationTourCycle(task::CalibrationTask& calibration, io::ProgressBar& progress)
      : calibration_(calibration), progress_(progress) {}
  bool finished() const override { return calibration_.finished(); }
  std::optional<RobotCommand> update(const CycleContext& cycle) override {
    if (cycle.interrupt_requested) return std::nullopt;  // the hand hangs free: nothing to stop safely
    return calibration_.update(cycle.measurement.time_s, cycle.dt_s, cycle.measurement);
  }
  /// The total is the plan, or, once the tour runs late, the time so far plus the plan's share of the poses
  /// left: the bar never passes 100 % before the last pose is done.
  void record(const CycleContext& cycle, const RobotCommand&, double) override {
    const double planned_s = calibration_.planned_duration_s();
    const auto poses = static_cast<double>(calibration_.ordered_poses().size());
    const double poses_left = poses - static_cast<double>(calibration_.poses_done());
    const double left_s = poses > 0.0 ? planned_s * poses_left / poses : 0.0;
    progress_.update(cycle.t_s, std::max(planned_s, cycle.t_s + left_s), "calibration");
  }

 private:
  task::CalibrationTask& calibration_;
  io::ProgressBar& progress_;
};

}  // namespace

SimCalibrationResult calibrate_in_simulation(sim::SimulatedRobot& simulated, const model::RobotModel& model,
                                             const task::CalibrationTaskConfig& config, bool quiet) {
  SimRobotAdapter robot(simulated);
  const double t0 = robot.measure().time_s;
  const JointVector q_start = robot.measure().q_msr_rad;
  const JointVector q_home = sensing::calibration_home_configuration();
  // Up and away from the table first; the tour of poses starts and ends at the home configuration. The task
  // itself waits for the arm to come to rest before sampling, so the move there need not.
  move_to_joints(robot, model, config, q_home, false);
  task::CalibrationTask calibration;
  calibration.configure(model, config);
  const RobotMeasurement measurement = robot.measure();
  const control::Outcome started = calibration.start(measurement.time_s, measurement, robot.applied_command_Nm());
  if (!started.ok) throw std::runtime_error("calibration: " + started.message);
  LoopLimits limits;
  limits.interrupt = &g_interrupt_requested;
  limits.max_duration_s =
      calibration.planned_duration_s() + static_cast<double>(config.poses_rad.size()) * config.settle_max_s + 10.0;
  io::ProgressBar progress(calibration.planned_duration_s(), quiet ? nullptr : stderr);
  CalibrationTourCycle tour(calibration, progress);
  const LoopResult result = run_control_loop(robot, tour, limits);
  if (result.interrupted) throw Interrupted("interrupted (SIGINT) during the F/T calibration; nothing written");
  if (result.end == LoopEnd::time_out)
    throw std::runtime_error("calibration: the robot did not complete the pose set in time");
  progress.finish();
  const double tour_time_s = robot.measure().time_s - result.t_start_s;
  move_to_joints(robot, model, config, q_home, false);
  move_to_joints(robot, model, config, q_start, true);
  return {calibration.identify(), robot.measure().time_s - t0, tour_time_s, calibration.late_poses()};
}

}  // namespace hfpc::app
