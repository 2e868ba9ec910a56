// SPDX-License-Identifier: Apache-2.0
#include "app/calibrate.hpp"
#include "app/arm_file.hpp"

#include <iostream>

#include "app/data_dir.hpp"
#include "app/payload_io.hpp"
#include "app/robot_calibration.hpp"
#include "app/scenario.hpp"
#include "app/sim_robot_adapter.hpp"
#include "io/atomic_file.hpp"
#include "io/calibration_file.hpp"
#include "io/config.hpp"
#include "io/statistics.hpp"
#include "io/wrench_csv.hpp"
#include "sensing/calibration.hpp"

namespace hfpc::app {

namespace {

/// What identified the payload, and how.
struct Identified {
  sensing::IdentificationResult result;
  std::string source;
};

/// The job the command line asks for, checked before anything is removed or moved.
struct CalibrationJob {
  std::optional<Scenario> scenario;
  task::CalibrationTaskConfig config;
};

Identified identify_from_csv(const std::string& csv_file, const model::RobotModel& model) {
  std::vector<io::WrenchCsvRow> rows;
  try {
    rows = io::read_wrench_csv(csv_file);
  } catch (const io::WrenchCsvError& e) {
    throw io::ConfigError(e.what());
  }
  sensing::CalibrationAccumulator accumulator(model);
  for (const io::WrenchCsvRow& row : rows) {
    if (row.has_joint_positions) {
      accumulator.begin_pose(row.q_rad);
    } else {
      accumulator.begin_pose_with_gravity(row.gravity_s);
    }
    accumulator.add_sample(row.ft_raw_s);
    accumulator.end_pose();
  }
  return {accumulator.identify(), "CSV " + csv_file};
}

CalibrationJob plan_job(const CalibrateOptions& o, const LoadedArm& arm) {
  const model::RobotModel& model = arm.model;
  CalibrationJob job;
  apply_arm(arm.arm, job.config);
  if (o.scenario_file) {
    if (o.pose_options_given)
      throw io::ConfigError(
          "--pose-set / --pose-count / --samples: with a scenario its calibration keys set them (e.g. --set "
          "calibration.poses=4 --set calibration.samples_per_pose=20)");
    job.scenario = load_scenario(*o.scenario_file, o.overrides, model);
    if (o.scenario_seed) job.scenario->world.seed = *o.scenario_seed;
    job.config = planned_calibration(*job.scenario, model);
  } else {
    if (!o.overrides.empty()) throw io::ConfigError("--set: needs a scenario file (hfpc calibrate SCENARIO --set ...)");
    try {
      job.config.poses_rad = task::plan_calibration_poses(
          model, job.config, sensing::calibration_pose_set_from_string(o.pose_set), o.pose_count);
    } catch (const std::invalid_argument& e) {
      throw io::ConfigError(e.what());
    }
    job.config.samples_per_pose = o.samples_per_pose;
  }
  if (!o.poses_file.empty()) {
    try {
      job.config.poses_rad = io::read_pose_list(o.poses_file);
    } catch (const io::WrenchCsvError& e) {
      throw io::ConfigError(e.what());
    }
  }
  try {
    job.config.validate(model);
  } catch (const std::invalid_argument& e) {
    throw io::ConfigError((o.poses_file.empty() ? o.pose_set + " poses" : o.poses_file) + ": " + e.what());
  }
  if (o.link && !job.scenario)
    throw io::ConfigError("--robot " + o.link->robot_url +
                          ": needs a scenario file (hfpc calibrate SCENARIO --robot ...): its world.control_period_s, "
                          "calibration.* and supervisor.* keys");
  if (o.link && job.scenario->supervisor.ft_stale_s <= 0.0)
    throw io::ConfigError(job.scenario->file.string() +
                          ": supervisor.ft_stale_s = 0 turns the stale-F/T check off; over Net F/T it is what "
                          "stops the run when the stream stalls: must be > 0 with --robot");
  return job;
}

void print_run(const task::CalibrationTaskConfig& config, const RobotCalibrationResult& r, const char* time_name) {
  std::cout << "calibration run: " << config.poses_rad.size() << " poses, " << r.robot_time_s << " s " << time_name
            << " (tour " << r.tour_time_s << " s), " << r.late_poses
            << " pose(s) sampled before the joints came to rest\n";
}

/// The scenario's calibration on the robot behind FRI: connect, bias with the hand still and free (report 4.2),
/// MON -> CMD, the guarded run, back to MON.
Identified calibrate_over_fri(const CalibrateOptions& o, const CalibrationJob& job, const model::RobotModel& model) {
  const Scenario& scenario = *job.scenario;
  RemoteSession session(fri_robot_config(*o.link, scenario.world.control_period_s, 100000), o.quiet);
  session.connect();
  session.bias_ft();
  session.enter_command_mode();
  task::Supervisor supervisor;
  supervisor.configure(model, scenario.supervisor);
  const RobotCalibrationResult r = calibrate_on_robot(session.robot(), model, job.config, {&supervisor}, o.quiet);
  const bool in_monitor = session.finish();
  if (!o.quiet) {
    print_run(job.config, r, "robot time");
    const io::SampleSummary trips = io::summarize_samples(session.robot().round_trips_us());
    std::cout << "link: " << session.robot().counters().cycles << " cycles, round trip median " << trips.median
              << " us, p99 " << trips.p99 << " us, max " << trips.max
              << " us; KRC back in monitor mode: " << (in_monitor ? "yes" : "NO") << "\n";
  }
  return {r.identification, "robot " + o.link->robot_url + " (FRI), F/T " + o.link->ft_url};
}

Identified calibrate_in_sim(const CalibrateOptions& o, const CalibrationJob& job, const LoadedArm& arm) {
  const model::RobotModel& model = arm.model;
  sim::WorldConfig world;
  JointVector q_start = job.config.pose_grid.home_q_rad;
  if (job.scenario) {
    world = job.scenario->world;
    q_start = job.scenario->initial_q_rad;
  } else {
    apply_arm(arm.arm, world);
    world.seed = o.seed;
  }
  sim::SimulatedRobot simulated(world);
  simulated.reset(q_start);
  simulated.ft_bias();  // report 4.2: the hand still and free
  // With a scenario, its supervisor guards the run as over FRI.
  task::Supervisor supervisor;
  CalibrationGuardConfig guard;
  if (job.scenario) {
    supervisor.configure(model, job.scenario->supervisor);
    guard.supervisor = &supervisor;
  }
  SimRobotAdapter robot(simulated);
  const RobotCalibrationResult r = calibrate_on_robot(robot, model, job.config, guard, o.quiet);
  if (!o.quiet) print_run(job.config, r, "robot time");
  return {r.identification, "simulation seed " + std::to_string(world.seed)};
}

void print_result(const sensing::IdentificationResult& result, const std::filesystem::path& out_dir) {
  std::cout << "identified from " << result.poses << " poses (rank " << result.rank << ", condition number "
            << result.condition_number << ")\n"
            << "  mass " << result.params.mass_kg << " kg (+- " << result.mass_std_kg << ")\n"
            << "  CoM in {s} " << result.params.com_m.transpose() << " m (+- " << result.com_std_m.transpose() << ")\n"
            << "  force offset " << result.params.force_offset_N.transpose() << " N, torque offset "
            << result.params.torque_offset_Nm.transpose() << " Nm\n"
            << "  residual RMS " << result.residual_rms_N << " N, " << result.residual_rms_Nm << " Nm\n"
            << "written " << (out_dir / "calibration.yaml").string() << " and calibration.json\n";
}

}  // namespace

int run_calibrate(const CalibrateOptions& options) {
  const LoadedArm arm = options.scenario_file ? load_scenario_arm(*options.scenario_file, options.overrides)
                                              : load_arm_file(default_arm_path());
  const model::RobotModel& model = arm.model;
  if (!options.csv_file.empty() && (options.scenario_file || options.link))
    throw io::ConfigError("--from-csv: identifies offline; not with a scenario or --robot");
  const CalibrationJob job = options.csv_file.empty() ? plan_job(options, arm) : CalibrationJob{};
  // An earlier run's files go before this one starts: a failed or interrupted run leaves none.
  io::clear_outputs(options.out_dir, {"calibration.yaml", "calibration.json"});
  Identified identified;
  try {
    if (!options.csv_file.empty())
      identified = identify_from_csv(options.csv_file, model);
    else if (options.link)
      identified = calibrate_over_fri(options, job, model);
    else
      identified = calibrate_in_sim(options, job, arm);
  } catch (const sensing::IdentificationError& e) {
    std::cerr << "hfpc calibrate: " << e.what() << "\n";
    return 1;
  }
  io::write_calibration_files(options.out_dir, to_record(identified.result, identified.source));
  if (!options.quiet) print_result(identified.result, options.out_dir);
  return 0;
}

}  // namespace hfpc::app
