// SPDX-License-Identifier: Apache-2.0
#include "app/calibrate.hpp"

#include <iostream>

#include "app/data_dir.hpp"
#include "app/payload_io.hpp"
#include "app/sim_calibration.hpp"
#include "io/calibration_file.hpp"
#include "io/config.hpp"
#include "io/wrench_csv.hpp"
#include "sensing/calibration.hpp"

namespace hfpc::app {

int run_calibrate(const CalibrateOptions& options) {
  const model::RobotModel model = model::RobotModel::from_urdf_file(robot_urdf_path());
  sensing::IdentificationResult result;
  std::string source;
  try {
    if (!options.csv_file.empty()) {
      std::vector<io::WrenchCsvRow> rows;
      try {
        rows = io::read_wrench_csv(options.csv_file);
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
      result = accumulator.identify();
      source = "CSV " + options.csv_file;
    } else {
      task::CalibrationTaskConfig config;
      try {
        config.poses_rad = task::plan_calibration_poses(
            model, config, sensing::calibration_pose_set_from_string(options.pose_set), options.pose_count);
      } catch (const std::invalid_argument& e) {
        throw io::ConfigError(e.what());
      }
      if (!options.poses_file.empty()) {
        try {
          config.poses_rad = io::read_pose_list(options.poses_file);
        } catch (const io::WrenchCsvError& e) {
          throw io::ConfigError(e.what());
        }
      }
      config.samples_per_pose = options.samples_per_pose;
      try {
        config.validate(model);
      } catch (const std::invalid_argument& e) {
        throw io::ConfigError((options.poses_file.empty() ? options.pose_set + " poses" : options.poses_file) + ": " +
                              e.what());
      }
      sim::WorldConfig world;
      world.urdf_path = robot_urdf_path().string();
      world.seed = options.seed;
      sim::SimulatedRobot robot(world);
      robot.reset(sensing::calibration_home_configuration());
      robot.ft_bias();
      const SimCalibrationResult cal = calibrate_in_simulation(robot, model, config, options.quiet);
      result = cal.identification;
      source = "simulation seed " + std::to_string(options.seed);
      if (!options.quiet)
        std::cout << "calibration run: " << config.poses_rad.size() << " poses, " << cal.sim_time_s
                  << " s robot time (tour " << cal.tour_time_s << " s), " << cal.late_poses
                  << " pose(s) sampled before the joints came to rest\n";
    }
  } catch (const sensing::IdentificationError& e) {
    std::cerr << "hfpc calibrate: " << e.what() << "\n";
    return 1;
  }
  io::write_calibration_files(options.out_dir, to_record(result, source));
  if (!options.quiet) {
    std::cout << "identified from " << result.poses << " poses (rank " << result.rank << ", condition number "
              << result.condition_number << ")\n"
              << "  mass " << result.params.mass_kg << " kg (+- " << result.mass_std_kg << ")\n"
              << "  CoM in {s} " << result.params.com_m.transpose() << " m\n"
              << "  force offset " << result.params.force_offset_N.transpose() << " N, torque offset "
              << result.params.torque_offset_Nm.transpose() << " Nm\n"
              << "  residual RMS " << result.residual_rms_N << " N, " << result.residual_rms_Nm << " Nm\n"
              << "written " << (options.out_dir / "calibration.yaml").string() << " and calibration.json\n";
  }
  return 0;
}

}  // namespace hfpc::app
