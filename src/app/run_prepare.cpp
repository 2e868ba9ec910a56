// SPDX-License-Identifier: Apache-2.0
#include <filesystem>
#include <iostream>

#include "app/arm_file.hpp"
#include "app/config_command.hpp"
#include "app/data_dir.hpp"
#include "app/run_parts.hpp"
#include "io/config.hpp"
#include "io/version.hpp"
#include "model/kinematics.hpp"
#include "sim/softhand.hpp"

namespace hfpc::app {

namespace {

/// scenario.resolved.yaml: the scenario file with every override of the command line applied (--set, --seed as
/// world.seed, --calibration as calibration.file), so that `hfpc run scenario.resolved.yaml --controller C`
/// repeats the run.
std::string resolved_run_yaml(const RunOptions& options, const PreparedRun& run) {
  std::vector<std::string> overrides = options.overrides;
  if (options.seed) overrides.push_back("world.seed=" + std::to_string(*options.seed));
  if (!run.calibration_path.empty())
    overrides.push_back("calibration.file=\"" +
                        std::filesystem::absolute(run.calibration_path).lexically_normal().string() + "\"");
  return "# " + io::hfpc_version_line() + ": " + std::filesystem::absolute(options.scenario_file).string() +
         " resolved (--controller " + task::to_string(options.controller) + ")\n" +
         scenario_yaml_with_overrides(options.scenario_file, overrides);
}

/// The hand's points the approach's path check watches (task/approach_path.hpp), in E: the ends of every open
/// finger segment of the SoftHand and of the arm file's hand capsule, each with its radius.
std::vector<task::HandPoint> approach_hand_points_ee(const Scenario& scenario, const model::RobotModel& model) {
  std::vector<task::HandPoint> points;
  if (!scenario.world.softhand_path.empty()) {
    const sim::SoftHandModel hand = sim::SoftHandModel::from_file(scenario.world.resolved_softhand_path());
    const std::vector<Pose> segments =
        hand.segment_poses_ee(std::vector<double>(static_cast<std::size_t>(hand.num_joints()), 0.0));
    for (int i = 0; i < hand.num_joints(); ++i) {
      const Pose& T_ee_segment = segments[static_cast<std::size_t>(i)];
      points.push_back({T_ee_segment.translation(), hand.radius_m});
      points.push_back({T_ee_segment * Vector3(hand.joint(i).length_m, 0.0, 0.0), hand.radius_m});
    }
  }
  model::RobotData data(model);
  model::forward_kinematics(model, data, JointVector::Zero());
  const Pose T_ee_b = model::frame_pose(model, data, model.frame_id(scenario.task.approach.palm_frame)).inverse();
  for (const model::LinkCapsule& capsule : scenario.world.link_capsules) {
    if (capsule.role != model::CapsuleRole::hand || !capsule.present()) continue;
    const Pose T_ee_link = T_ee_b * model::frame_pose(model, data, model.frame_id(capsule.link));
    points.push_back({T_ee_link * capsule.a_link_m, capsule.radius_m});
    points.push_back({T_ee_link * capsule.b_link_m, capsule.radius_m});
  }
  return points;
}

}  // namespace

void clear_earlier_outputs(const std::filesystem::path& out_dir, const std::vector<std::filesystem::path>& inputs,
                           bool quiet) {
  std::vector<std::string> own, known = {"run.log"};
  for (const std::string& name : run_output_names()) {
    bool is_input = false;
    for (const std::filesystem::path& input : inputs) {
      std::error_code ec;
      is_input = is_input || std::filesystem::equivalent(out_dir / name, input, ec);
    }
    (is_input ? known : own).push_back(name);
  }
  const io::ClearedOutputs cleared = io::clear_outputs(out_dir, own, known);
  if (quiet) return;
  for (const std::filesystem::path& p : cleared.foreign)
    std::cerr << "hfpc: warning: " << p.string() << " is not an hfpc output; left alone\n";
}

PreparedRun prepare_run(const RunOptions& options, const model::RobotModel& model) {
  PreparedRun run{load_scenario(options.scenario_file, options.overrides, model), std::nullopt, {}, {}};
  Scenario& scenario = run.scenario;
  if (options.seed) scenario.world.seed = *options.seed;
  scenario.task.mode = options.controller;
  const std::string calibration_path =
      options.calibration_file ? options.calibration_file->string() : scenario.calibration_file;
  if (!calibration_path.empty()) {
    run.calibration_path = calibration_path;
    try {
      run.calibration_record = io::read_calibration_yaml(calibration_path);
    } catch (const io::CalibrationFileError& e) {
      throw io::ConfigError(e.what());
    }
  }
  scenario.task.approach_hand_points_ee = approach_hand_points_ee(scenario, model);
  // The pre-contact pose must be reachable from the start.
  const control::IkSolution ik =
      control::solve_ik(model, task::pre_contact_pose_b(scenario.task), scenario.ik_seed_q_rad, scenario.task.approach);
  if (!ik.outcome.ok)
    throw io::ConfigError(scenario.file.string() + ": " + scenario.task_step_keys.front() +
                          ": the pre-contact pose is outside the workspace: " + ik.outcome.message);
  run.resolved_yaml = resolved_run_yaml(options, run);
  return run;
}

}  // namespace hfpc::app
