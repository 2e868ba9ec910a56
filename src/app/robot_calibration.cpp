// SPDX-License-Identifier: Apache-2.0
#include "app/robot_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "app/exit_codes.hpp"
#include "control/approach_controller.hpp"
#include "io/console.hpp"
#include "sensing/calibration.hpp"

namespace hfpc::app {

namespace {

/// The guard over every stage of the run: the supervisor's history and the joint rates it is given, and the safe
/// stop (hold the measured pose for stop_hold_s). The stages are separate control loops on one robot: a stage ends
/// on a measurement it does not answer, and the next stage's first cycle answers it. The supervisor judges every
/// command with the measurement it answers, so it sees each measurement once (a second time only when no new one
/// came: its stale-joint fault).
class CalibrationGuard {
 public:
  CalibrationGuard(const model::RobotModel& model, const task::CalibrationTaskConfig& config,
                   const CalibrationGuardConfig& guard, const RobotInterface& robot)
      : guard_(guard), rates_(config.approach.velocity_smoothing_time_constant_s) {
    hold_.configure(model, config.approach);
    rates_.reset(robot.measure().q_msr_rad);
    rated_cycle_ = robot.measure().cycle;
    last_tau_Nm_ = robot.applied_command_Nm();
  }

  /// What is sent this cycle: the stage's command, or the stop's once it started; std::nullopt ends the stage.
  std::optional<RobotCommand> filter(const CycleContext& cycle, const std::optional<RobotCommand>& planned) {
    if (stop_done_) return std::nullopt;
    const RobotMeasurement& m = cycle.measurement;
    if (m.cycle != rated_cycle_) {
      rates_.update(m.q_msr_rad, cycle.dt_s);
      rated_cycle_ = m.cycle;
    }
    if (!stopping_) {
      if (cycle.interrupt_requested) {
        interrupted_ = true;
        start_stop(m, "interrupted (SIGINT)");
      } else if (guard_.supervisor != nullptr && planned) {
        status_.qd_estimate_rad_s = rates_.velocity();
        const task::SupervisorVerdict verdict = guard_.supervisor->check(m.time_s, cycle.dt_s, m, status_, *planned);
        if (verdict.code == task::FaultCode::robot_not_commanding) {
          fault_ = verdict;
          stop_reason_ = verdict.reason;  // the KRC has the arm: nothing to hold from here
          stop_done_ = true;
          return std::nullopt;
        }
        if (!verdict.ok()) {
          fault_ = verdict;
          start_stop(m, verdict.reason);
        }
      }
    }
    if (!stopping_) return planned;
    if (m.time_s - stop_start_s_ >= guard_.stop_hold_s) {
      stop_done_ = true;
      return std::nullopt;
    }
    return hold_.update(m.time_s, cycle.dt_s, m);
  }
  void sent(const RobotCommand& command) { last_tau_Nm_ = command.tau_add_Nm; }
  bool stopping() const { return stopping_ || stop_done_; }
  bool stopped() const { return stop_reason_ != nullptr; }
  bool interrupted() const { return interrupted_; }
  const char* stop_reason() const { return stop_reason_; }
  /// The supervisor's verdict that started the stop (ok when none did).
  const task::SupervisorVerdict& fault() const { return fault_; }

 private:
  void start_stop(const RobotMeasurement& m, const char* reason) {
    stopping_ = true;
    stop_reason_ = reason;
    stop_start_s_ = m.time_s;
    hold_.activate(m, last_tau_Nm_);
  }

  CalibrationGuardConfig guard_;
  control::ApproachController hold_;
  control::ExponentialRateEstimator<kNumJoints> rates_;
  task::SupervisorVerdict fault_;
  task::TaskStatus status_;  ///< approach phase: no workspace box, no contact force set point
  JointVector last_tau_Nm_ = JointVector::Zero();
  std::uint64_t rated_cycle_ = 0;  ///< the last measurement the rate estimate took
  bool stopping_ = false, stop_done_ = false, interrupted_ = false;
  const char* stop_reason_ = nullptr;
  double stop_start_s_ = 0.0;
};

/// A stage of the run as a cycle of the control loop, its commands through the guard.
class GuardedStage : public CycleHandler {
 public:
  explicit GuardedStage(CalibrationGuard& guard) : guard_(guard) {}
  bool finished() const final { return !guard_.stopping() && stage_finished(); }
  std::optional<RobotCommand> update(const CycleContext& cycle) final {
    return guard_.filter(cycle, guard_.stopping() ? std::nullopt : planned(cycle));
  }
  void record(const CycleContext& cycle, const RobotCommand& sent, double) final {
    guard_.sent(sent);
    recorded(cycle);
  }

 protected:
  virtual bool stage_finished() const { return false; }
  virtual std::optional<RobotCommand> planned(const CycleContext& cycle) = 0;
  virtual void recorded(const CycleContext&) {}

 private:
  CalibrationGuard& guard_;
};

/// Joint-space quintic to q_goal under the approach controller. With `until_still`, it then holds q_goal until
/// every joint's estimated speed has stayed below the calibration's settle speed for its hold time (at most
/// settle_max_s); without, it ends when the quintic ends.
class JointMoveStage final : public GuardedStage {
 public:
  JointMoveStage(CalibrationGuard& guard, const RobotInterface& robot, const model::RobotModel& model,
                 const task::CalibrationTaskConfig& config, const JointVector& q_goal, bool until_still)
      : GuardedStage(guard),
        config_(config),
        until_still_(until_still),
        rates_(config.approach.velocity_smoothing_time_constant_s) {
    const RobotMeasurement measurement = robot.measure();
    mover_.configure(model, config.approach);
    mover_.activate(measurement, robot.applied_command_Nm());
    const double duration = task::joint_move_duration(model, config, measurement.q_msr_rad, q_goal);
    const control::Outcome planned = mover_.plan_to_joints(measurement.time_s, q_goal, duration);
    if (!planned.ok) throw std::runtime_error("calibration: joint move refused: " + planned.message);
    t_end_ = measurement.time_s + duration;
    rates_.reset(measurement.q_msr_rad);
  }

 private:
  std::optional<RobotCommand> planned(const CycleContext& cycle) override {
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

  const task::CalibrationTaskConfig& config_;
  bool until_still_;
  control::ApproachController mover_;
  control::ExponentialRateEstimator<kNumJoints> rates_;
  double t_end_ = 0.0;
  double still_since_ = -1.0;
};

/// The calibration task's tour of poses, with its progress bar.
class CalibrationTourStage final : public GuardedStage {
 public:
  CalibrationTourStage(CalibrationGuard& guard, task::CalibrationTask& calibration, io::ProgressBar& progress)
      : GuardedStage(guard), calibration_(calibration), progress_(progress) {}

 private:
  bool stage_finished() const override { return calibration_.finished(); }
  std::optional<RobotCommand> planned(const CycleContext& cycle) override {
    return calibration_.update(cycle.measurement.time_s, cycle.dt_s, cycle.measurement);
  }
  /// The total is the plan, or, once the tour runs late, the time so far plus the plan's share of the poses
  /// left: the bar never passes 100 % before the last pose is done.
  void recorded(const CycleContext& cycle) override {
    const double planned_s = calibration_.planned_duration_s();
    const auto poses = static_cast<double>(calibration_.ordered_poses().size());
    const double poses_left = poses - static_cast<double>(calibration_.poses_done());
    const double left_s = poses > 0.0 ? planned_s * poses_left / poses : 0.0;
    progress_.update(cycle.t_s, std::max(planned_s, cycle.t_s + left_s), "calibration");
  }

  task::CalibrationTask& calibration_;
  io::ProgressBar& progress_;
};

/// After a stage's loop: a stop or a lost link ends the run (nothing identified).
void end_if_stopped(const CalibrationGuard& guard, const LoopResult& result) {
  if (guard.interrupted())
    throw Interrupted("interrupted (SIGINT) during the F/T calibration: the arm was held, nothing written");
  if (guard.stopped()) {
    const task::SupervisorVerdict& f = guard.fault();
    throw std::runtime_error(std::string("calibration stopped safely by the supervisor: ") + guard.stop_reason() +
                             (f.joint >= 0 ? " (joint " + std::to_string(f.joint + 1) + ")" : std::string()) + ": " +
                             std::to_string(f.value) + ", limit " + std::to_string(f.limit) + "; nothing written");
  }
  if (result.end == LoopEnd::robot_lost)
    throw std::runtime_error("calibration: the robot link was lost (no measurement); nothing written");
}

void move_to_joints(RobotInterface& robot, CalibrationGuard& guard, const model::RobotModel& model,
                    const task::CalibrationTaskConfig& config, const JointVector& q_goal, bool until_still) {
  if ((robot.measure().q_msr_rad - q_goal).cwiseAbs().maxCoeff() < 1e-6 && !until_still) return;
  JointMoveStage move(guard, robot, model, config, q_goal, until_still);
  LoopLimits limits;
  limits.interrupt = &g_interrupt_requested;
  end_if_stopped(guard, run_control_loop(robot, move, limits));
}

}  // namespace

RobotCalibrationResult calibrate_on_robot(RobotInterface& robot, const model::RobotModel& model,
                                          const task::CalibrationTaskConfig& config,
                                          const CalibrationGuardConfig& guard_config, bool quiet) {
  CalibrationGuard guard(model, config, guard_config, robot);
  const double t0 = robot.measure().time_s;
  const JointVector q_start = robot.measure().q_msr_rad;
  const JointVector q_home = config.pose_grid.home_q_rad;
  // Up and away from the table first; the tour of poses starts and ends at the home configuration. The task
  // itself waits for the arm to come to rest before sampling, so the move there need not.
  move_to_joints(robot, guard, model, config, q_home, false);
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
  CalibrationTourStage tour(guard, calibration, progress);
  const LoopResult result = run_control_loop(robot, tour, limits);
  end_if_stopped(guard, result);
  if (result.end == LoopEnd::time_out)
    throw std::runtime_error("calibration: the robot did not complete the pose set in time");
  progress.finish();
  const double tour_time_s = robot.measure().time_s - result.t_start_s;
  move_to_joints(robot, guard, model, config, q_home, false);
  move_to_joints(robot, guard, model, config, q_start, true);
  return {calibration.identify(), robot.measure().time_s - t0, tour_time_s, calibration.late_poses()};
}

}  // namespace hfpc::app
