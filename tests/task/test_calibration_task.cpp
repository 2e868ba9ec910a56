// SPDX-License-Identifier: Apache-2.0
// The calibration task (report section 4.3, issue 10): the closed tour of poses and the settling rule. The tour
// is checked against exhaustive search; the settling rule against the simulator's true joint speeds and its
// noise-free sensor reading at the moment sampling starts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <string>

#include "app/control_loop.hpp"
#include "app/sim_robot_adapter.hpp"
#include "sensing/calibration.hpp"
#include "sim/simulated_robot.hpp"
#include "support/robot_files.hpp"
#include "task/calibration_task.hpp"

namespace hfpc::task {
namespace {

const model::RobotModel& lwr_model() { return hfpc::test::lwr_model(); }
/// The task's defaults with the LWR4+'s calibration grid (an arm file's calibration.*, app::apply_arm).
CalibrationTaskConfig lwr_config() {
  CalibrationTaskConfig config;
  config.pose_grid = hfpc::test::lwr_calibration_pose_grid();
  return config;
}
const JointVector& lwr_home() { return hfpc::test::lwr_calibration_pose_grid().home_q_rad; }

TEST(CalibrationTour, ClosedTourIsAPermutationCloseToTheShortest) {
  const model::RobotModel& model = lwr_model();
  const CalibrationTaskConfig config = lwr_config();
  const JointVector home = lwr_home();
  const std::vector<JointVector> poses =
      sensing::calibration_poses(model, config.pose_grid, sensing::CalibrationPoseSet::optimal, 7);
  const std::vector<JointVector> tour = order_calibration_tour(model, config, home, poses);
  ASSERT_EQ(tour.size(), poses.size());
  for (const JointVector& q : poses) EXPECT_EQ(std::count(tour.begin(), tour.end(), q), 1);
  // The summed duration, by hand.
  double by_hand = 0.0;
  JointVector at = home;
  for (const JointVector& q : tour) {
    by_hand += (q - at).cwiseAbs().maxCoeff() < 0.01 ? 0.0 : joint_move_duration(model, config, at, q);
    at = q;
  }
  by_hand += joint_move_duration(model, config, at, home);
  const double ordered_s = tour_move_duration_s(model, config, home, tour, true);
  EXPECT_NEAR(ordered_s, by_hand, 1e-12);
  // Every order of the 7 poses: the 2-opt tour is within 10 % of the shortest and shorter than the given order.
  std::vector<std::size_t> index(poses.size());
  std::iota(index.begin(), index.end(), 0);
  double shortest_s = 1e300;
  do {
    std::vector<JointVector> order;
    for (std::size_t i : index) order.push_back(poses[i]);
    shortest_s = std::min(shortest_s, tour_move_duration_s(model, config, home, order, true));
  } while (std::next_permutation(index.begin(), index.end()));
  EXPECT_LE(ordered_s, 1.1 * shortest_s);
  EXPECT_LT(ordered_s, tour_move_duration_s(model, config, home, poses, true));
}

TEST(CalibrationPoses, TimeAwareExchangeShortensTheTourAtAlmostTheSameInformation) {
  const model::RobotModel& model = lwr_model();
  const CalibrationTaskConfig config = lwr_config();
  const JointVector home = lwr_home();
  const std::vector<JointVector> d_optimal =
      order_calibration_tour(model, config, home,
                             sensing::d_optimal_calibration_poses(
                                 model, home, 8, sensing::calibration_pose_candidates(model, config.pose_grid)));
  const std::vector<JointVector> planned =
      plan_calibration_poses(model, config, sensing::CalibrationPoseSet::optimal, 8);
  ASSERT_EQ(planned.size(), 8u);
  EXPECT_EQ(std::count(planned.begin(), planned.end(), home), 1);
  const double d_optimal_s = tour_move_duration_s(model, config, home, d_optimal, true);
  const double planned_s = tour_move_duration_s(model, config, home, planned, true);
  const double d_optimal_log_det = sensing::calibration_information_log_det(model, d_optimal);
  const double planned_log_det = sensing::calibration_information_log_det(model, planned);
  EXPECT_GE(planned_log_det - kInformationPerTourSecond * planned_s,
            d_optimal_log_det - kInformationPerTourSecond * d_optimal_s);
  EXPECT_LT(planned_s, 0.7 * d_optimal_s);
  EXPECT_GT(planned_log_det, d_optimal_log_det - 0.2);  // det^(1/10) within 2 %
  // Weight 0: nothing to trade, the D-optimal poses stay.
  const std::vector<JointVector> untouched =
      plan_calibration_poses(model, config, sensing::CalibrationPoseSet::optimal, 8, 0.0);
  EXPECT_NEAR(sensing::calibration_information_log_det(model, untouched), d_optimal_log_det, 1e-9);
  EXPECT_EQ(plan_calibration_poses(model, config, sensing::CalibrationPoseSet::report60, 60),
            sensing::default_calibration_poses());
}

TEST(CalibrationPoses, AnOptimalPlanNeedsTheArmsGrid) {
  // The task's defaults hold no robot's grid: the optimal set is refused, naming the field; the report's set needs
  // none.
  const CalibrationTaskConfig config;
  try {
    plan_calibration_poses(lwr_model(), config, sensing::CalibrationPoseSet::optimal, 8);
    ADD_FAILURE() << "an optimal plan without a grid was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("calibration.pose_grid"), std::string::npos) << e.what();
  }
  EXPECT_EQ(plan_calibration_poses(lwr_model(), config, sensing::CalibrationPoseSet::report60, 8).size(), 8u);
}

TEST(CalibrationTour, SlowerMovesTakeLonger) {
  const model::RobotModel& model = lwr_model();
  CalibrationTaskConfig fast, slow;
  fast.joint_speed_fraction = 0.6;
  slow.joint_speed_fraction = 0.3;
  JointVector from = lwr_home(), to = from;
  to(6) += 2.0;  // a6: 2 rad at 0.6 x 3.21 rad/s peak -> 1.875 x 2 / 1.93 = 1.95 s
  EXPECT_NEAR(joint_move_duration(model, fast, from, to), 1.875 * 2.0 / (0.6 * 3.2114058237), 1e-9);
  EXPECT_NEAR(joint_move_duration(model, slow, from, to), 2.0 * joint_move_duration(model, fast, from, to), 1e-9);
  to(6) = from(6) + 0.1;  // short: the minimum duration
  EXPECT_EQ(joint_move_duration(model, fast, from, to), fast.min_move_duration_s);
}

// The checks name the struct, the field, the value and the range (model/require.hpp), the ranges those of the
// scenario's calibration.* keys.
TEST(CalibrationTaskConfig, RefusesAValueOutsideItsRangeNamingFieldValueAndRange) {
  const model::RobotModel& model = lwr_model();
  const auto error = [&](const CalibrationTaskConfig& config) -> std::string {
    try {
      config.validate(model);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_EQ(error(CalibrationTaskConfig{}), "no error");
  CalibrationTaskConfig fast;
  fast.joint_speed_fraction = 0.9;
  EXPECT_EQ(error(fast), "task::CalibrationTaskConfig: joint_speed_fraction = 0.9 is invalid; allowed: [0.05, 0.8]");
  CalibrationTaskConfig early;
  early.settle_max_s = 0.1;  // below settle_hold_s = 0.15
  EXPECT_EQ(error(early), "task::CalibrationTaskConfig: settle_max_s = 0.1 is invalid; allowed: >= settle_hold_s");
  CalibrationTaskConfig few;
  few.poses_rad.resize(2);
  EXPECT_NE(error(few).find("poses_rad.size() = 2 is invalid"), std::string::npos) << error(few);
  CalibrationTaskConfig outside;
  outside.poses_rad[1][0] = model.limits().position_max_rad[0];
  EXPECT_EQ(error(outside),
            "task::CalibrationTaskConfig: poses_rad[1] is invalid; allowed: within the joint limits (with the approach "
            "margin)");
  CalibrationTaskConfig many;
  many.samples_per_pose = 100001;
  EXPECT_NE(error(many).find("samples_per_pose = 100001 is invalid; allowed: [1, 100000]"), std::string::npos)
      << error(many);
}

/// Runs the task on the simulated robot from the home configuration; checks each pose where sampling starts.
void expect_sampling_only_when_settled(sim::PlantProfile profile, int max_late_poses) {
  sim::WorldConfig world;
  world.urdf_path = hfpc::test::lwr_urdf_path();
  world.plant.inertials_urdf_path = hfpc::test::lwr_plant_urdf_path();
  world.plant.profile = profile;
  sim::SimulatedRobot robot(world);
  const model::RobotModel& model = robot.believed_model();
  robot.reset(lwr_home());
  CalibrationTaskConfig config = lwr_config();
  config.poses_rad = plan_calibration_poses(model, config, sensing::CalibrationPoseSet::optimal, 8);
  CalibrationTask task;
  task.configure(model, config);
  const RobotMeasurement m = robot.measure();
  ASSERT_TRUE(task.start(m.time_s, m, robot.applied_command_Nm()).ok);
  // The tour through app::run_control_loop, as `hfpc calibrate` drives it, for at most 120 s of robot time.
  class Tour final : public app::CycleHandler {
   public:
    Tour(CalibrationTask& task, const sim::SimulatedRobot& robot, const CalibrationTaskConfig& config)
        : task_(task), robot_(robot), config_(config) {}
    bool finished() const override { return task_.finished() || ::testing::Test::HasFatalFailure(); }
    std::optional<RobotCommand> update(const app::CycleContext& cycle) override {
      const RobotMeasurement& m = cycle.measurement;
      const int late_before = task_.late_poses();
      const RobotCommand& command = task_.update(m.time_s, cycle.dt_s, m);
      if (task_.accumulator().samples_in_current_pose() == 1) {
        // Sampling began with this measurement: unless it waited settle_max_s, the arm must really be still.
        ++poses_started;
        const double true_speed = robot_.true_joint_velocities_rad_s().cwiseAbs().maxCoeff();
        if (task_.late_poses() == late_before) {
          EXPECT_LT(true_speed, 1.5 * config_.settle_speed_rad_s) << "pose " << poses_started;
        }
      }
      if (first_pose_done_s < 0.0 && task_.poses_done() == 1) first_pose_done_s = m.time_s;
      return command;
    }
    int poses_started = 0;
    double first_pose_done_s = -1.0;

   private:
    CalibrationTask& task_;
    const sim::SimulatedRobot& robot_;
    const CalibrationTaskConfig& config_;
  };
  Tour tour(task, robot, config);
  app::SimRobotAdapter adapter(robot);
  app::run_control_loop(adapter, tour, {.max_duration_s = 120.0});
  const int poses_started = tour.poses_started;
  const double first_pose_done_s = tour.first_pose_done_s;
  const double dt = robot.config().control_period_s;
  ASSERT_TRUE(task.finished());
  EXPECT_EQ(poses_started, 8);
  EXPECT_LE(task.late_poses(), max_late_poses);
  std::printf("%d of 8 poses sampled after settle_max_s\n", task.late_poses());
  // The home pose comes first without a move: hold time and samples only.
  EXPECT_LT(first_pose_done_s, config.settle_hold_s + config.samples_per_pose * dt + 0.1);
  EXPECT_EQ(task.ordered_poses().front(), lwr_home());
  const sensing::IdentificationResult result = task.identify();
  EXPECT_EQ(result.rank, 10);
}

TEST(CalibrationTaskOnSim, IdealPlantSamplesOnlyWhenStill) {
  expect_sampling_only_when_settled(sim::PlantProfile::ideal, 0);
}

TEST(CalibrationTaskOnSim, RealisticPlantFinishesWithFewLatePoses) {
  // Residual friction on the flange joint a6 leaves it creeping after large turns; those poses are sampled after
  // settle_max_s (here 5 of 8) with gravity averaged over the samples; the 20-seed test in tests/app checks
  // that this costs no accuracy.
  expect_sampling_only_when_settled(sim::PlantProfile::realistic, 7);
}

}  // namespace
}  // namespace hfpc::task
