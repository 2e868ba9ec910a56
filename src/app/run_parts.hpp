// SPDX-License-Identifier: Apache-2.0
#pragma once
// The pieces of `hfpc run` (run_scenario.cpp) shared by its files: preparing a run before anything is written
// (run_prepare.cpp), the summary and its verdicts (run_verdicts.cpp), and the run on a robot behind FRI
// (run_remote.cpp). Internal to app.
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/run_scenario.hpp"
#include "app/run_summary.hpp"
#include "app/scenario.hpp"
#include "app/scenario_cycle.hpp"
#include "io/atomic_file.hpp"
#include "io/calibration_file.hpp"
#include "model/robot_model.hpp"
#include "sensing/payload.hpp"
#include "sim/simulated_robot.hpp"
#include "task/contact_task.hpp"
#include "task/supervisor.hpp"

namespace hfpc::app {

using Clock = std::chrono::steady_clock;

/// How far past the time limit the loop waits for the safe stop's retreat before it cuts the run off.
constexpr double kSafeStopGrace_s = 10.0;

/// The scenario with the command line applied, its calibration file read, its pre-contact pose checked: all
/// before anything is written (bad input: io::ConfigError).
struct PreparedRun {
  Scenario scenario;
  std::optional<io::CalibrationRecord> calibration_record;
  std::string calibration_path;  ///< of calibration_record
  std::string resolved_yaml;     ///< scenario.resolved.yaml
};

PreparedRun prepare_run(const RunOptions& options, const model::RobotModel& model);

/// Removes the outputs of an earlier run from out_dir, and says which foreign files it leaves there. An input of
/// this run that sits there under an output's name (--calibration DIR/calibration.yaml) is kept.
void clear_earlier_outputs(const std::filesystem::path& out_dir, const std::vector<std::filesystem::path>& inputs,
                           bool quiet);

/// The payload the task compensates: the calibration file's, tared again here (its offsets belong to the bias of
/// that calibration run), or identified now in simulation (calibration.yaml/json written to out_dir).
struct PayloadSource {
  sensing::PayloadParameters payload;
  io::CalibrationRecord record;
  double calibration_time_s = 0.0;
  std::string calibration_file;  ///< absolute; empty: identified in this run
};

/// Everything a run leaves in memory when its loop has ended.
struct FinishedRun {
  const Scenario& scenario;
  const RunOptions& options;
  const sim::SimulatedRobot* robot;  ///< nullptr: a real robot, no ground truth
  double robot_time_s;               ///< the robot's clock at the end
  const task::ContactTask& task;
  const task::Supervisor& supervisor;
  const ScenarioCycle& cycle;
  const PayloadSource& payload;
  double t_task_start;
  Pose T_ws_object_start;
  double wall_s;
};

/// summary.json's figures and verdicts; phase_events receives the task's phase changes in task time.
RunSummary build_summary(const FinishedRun& run, std::vector<task::PhaseEvent>& phase_events);

/// snapshot.png from the overview camera (skipped with a message when no renderer is available).
void render_snapshot(const sim::SimulatedRobot& robot, const io::OutputDir& out, bool quiet, const char* camera);

/// `hfpc run --robot fri://... --ft netft://...`: the same task, supervisor and outputs as in the simulator, on
/// the robot behind FRI (io::FriRobot); no ground truth.
int run_remote_scenario(const RunOptions& options, const model::RobotModel& model, PreparedRun& prepared);

}  // namespace hfpc::app
