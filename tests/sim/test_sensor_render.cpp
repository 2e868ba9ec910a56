// SPDX-License-Identifier: Apache-2.0
// The F/T sensor model against closed forms, and offscreen rendering.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <mujoco/mujoco.h>

#include "sim/ft_sensor_model.hpp"
#include "sim/mjcf_builder.hpp"
#include "sim/offscreen_renderer.hpp"
#include "sim_test_support.hpp"

namespace hfpc::sim::test {
namespace {

TEST(SimSensor, FilteredNoiseHasThePredictedSpread) {
  FtSensorConfig config;
  FtSensorModel sensor(config, 0.001, 3);
  const Wrench truth = (Wrench() << 1.0, -2.0, 3.0, 0.1, -0.2, 0.3).finished();
  sensor.reset(truth, 3);
  const int n = 200000;
  Wrench sum = Wrench::Zero(), sum_sq = Wrench::Zero();
  for (int k = 0; k < n; ++k) {
    sensor.sample(truth);
    const Wrench e = sensor.output() - truth;
    sum += e;
    sum_sq += e.cwiseProduct(e);
  }
  const Wrench sigma = sensor.filtered_noise_sigma();
  for (int i = 0; i < 6; ++i) {
    const double std_dev = std::sqrt(sum_sq[i] / n - std::pow(sum[i] / n, 2));
    EXPECT_NEAR(std_dev, sigma[i], 0.1 * sigma[i]) << i;
    EXPECT_LT(std::abs(sum[i] / n), 0.2 * sigma[i]) << i;
  }
  // Raw sigma through a 2nd-order Butterworth: noise bandwidth ~ 1.11 fc, so about sqrt(2 * 8.9 / 1000).
  EXPECT_NEAR(sigma[2] / config.force_noise_sigma_N.z(), std::sqrt(2.0 * 1.1107 * 8.0 / 1000.0), 0.01);
}

TEST(SimSensor, QuantisationAndDrift) {
  FtSensorConfig config;
  config.quantise = true;
  config.force_drift_N_per_sqrt_s = 0.01;
  FtSensorModel sensor(config, 0.001, 5);
  const Wrench truth = (Wrench() << 0.3, 0.01, -4.0, 0.01, 0.002, -0.001).finished();
  sensor.reset(truth, 5);
  for (int k = 0; k < 100; ++k) sensor.sample(truth);
  const Wrench out = sensor.output();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(out[i] * 16.0, std::round(out[i] * 16.0), 1e-9);
    EXPECT_NEAR(out[i + 3] / config.torque_resolution_Nm[i], std::round(out[i + 3] / config.torque_resolution_Nm[i]),
                1e-9);
  }
  // Drift: a random walk, spread 0.01 N sqrt(t): over 600 s about 0.24 N (Mini45 lab measurements: 0.17 N in 10 min).
  config.quantise = false;
  config.force_noise_sigma_N.setZero();
  config.torque_noise_sigma_Nm.setZero();
  double sum_sq = 0.0;
  const int runs = 40;
  for (int r = 0; r < runs; ++r) {
    FtSensorModel walker(config, 0.001, 100 + static_cast<std::uint64_t>(r));
    walker.reset(Wrench::Zero(), 100 + static_cast<std::uint64_t>(r));
    for (int k = 0; k < 60000; ++k) walker.sample(Wrench::Zero());
    sum_sq += std::pow(walker.output()[0], 2);
  }
  EXPECT_NEAR(std::sqrt(sum_sq / runs), 0.01 * std::sqrt(60.0), 0.35 * 0.01 * std::sqrt(60.0));
}

double mean_abs_difference(const RgbImage& a, const RgbImage& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  return sum / static_cast<double>(a.rgb.size());
}

double pixel_std_dev(const RgbImage& a) {
  double sum = 0.0, sum_sq = 0.0;
  for (const auto v : a.rgb) {
    sum += v;
    sum_sq += double(v) * v;
  }
  const double n = static_cast<double>(a.rgb.size());
  return std::sqrt(sum_sq / n - std::pow(sum / n, 2));
}

TEST(SimRender, FrameShowsTheRobotAndDiffersFromAnEmptyScene) {
  WorldConfig config = test_config();
  config.object = ObjectKind::banana;
  SimulatedRobot robot(config);
  robot.reset(palm_down_q(robot, Vector3(0.0, 0.0, 0.05)));
  RgbImage frame;
  {
    OffscreenRenderer renderer(robot.mj_model(), 320, 240);
    frame = renderer.render(robot.mj_data(), mjcf_names::camera);
    EXPECT_THROW(renderer.render(robot.mj_data(), "no_such_camera"), std::runtime_error);
  }
  ASSERT_EQ(frame.rgb.size(), 320u * 240u * 3u);
  EXPECT_GT(pixel_std_dev(frame), 10.0);

  mjModel* empty_model = load_mjcf_string(build_empty_scene_mjcf(config));
  mjData* empty_data = mj_makeData(empty_model);
  mj_forward(empty_model, empty_data);
  RgbImage empty;
  {
    OffscreenRenderer renderer(empty_model, 320, 240);
    empty = renderer.render(empty_data, mjcf_names::camera);
  }
  mj_deleteData(empty_data);
  mj_deleteModel(empty_model);
  EXPECT_GT(mean_abs_difference(frame, empty), 3.0);

  const auto png = std::filesystem::temp_directory_path() / "hfpc_sim_render_test.png";
  write_png(png, frame);
  std::ifstream in(png, std::ios::binary);
  char signature[8] = {};
  in.read(signature, 8);
  EXPECT_EQ(std::string(signature + 1, 3), "PNG");
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
  std::filesystem::remove(png);
}

// Issue 12's grasp snapshot: the "grasp" camera stays aimed at the palm pad wherever the arm puts it (MuJoCo's
// targetbody mode), here at two palm heights: its viewing axis -z_cam points from the camera at the pad's centre.
TEST(SimRender, GraspCameraIsAimedAtThePalmWhereverItIs) {
  SimulatedRobot robot(test_config());
  const mjModel* m = robot.mj_model();
  const int cam = mj_name2id(m, mjOBJ_CAMERA, mjcf_names::grasp_camera);
  const int pad = mj_name2id(m, mjOBJ_BODY, mjcf_names::pad_body);
  ASSERT_GE(cam, 0);
  ASSERT_GE(pad, 0);
  for (double height_m : {0.02, 0.12}) {
    robot.reset(palm_down_q(robot, Vector3(0.0, 0.0, height_m)));
    const mjData* d = robot.mj_data();
    const Eigen::Map<const Vector3> cam_pos(d->cam_xpos + 3 * cam), pad_pos(d->xpos + 3 * pad);
    const Vector3 view = -Vector3(d->cam_xmat[9 * cam + 2], d->cam_xmat[9 * cam + 5], d->cam_xmat[9 * cam + 8]);
    EXPECT_NEAR(view.dot((pad_pos - cam_pos).normalized()), 1.0, 1e-9) << "palm " << height_m << " m up";
    EXPECT_LT((pad_pos - cam_pos).norm(), 0.6);  // close enough for the fingers to fill the frame
  }
}

}  // namespace
}  // namespace hfpc::sim::test
