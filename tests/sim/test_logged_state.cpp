// SPDX-License-Identifier: Apache-2.0
// The pieces of `hfpc replay` and `hfpc run --video` in the simulator: a world put into a logged state reads that
// state back through MuJoCo's own ground truth; the free camera that follows the palm and the overlay change the
// frame where they should.
#include <gtest/gtest.h>

#include <cmath>

#include "model/kinematics.hpp"
#include "sim/logged_state.hpp"
#include "sim/mjcf_builder.hpp"
#include "sim/offscreen_renderer.hpp"
#include "sim_test_support.hpp"

namespace hfpc::sim {
namespace {

using test::palm_down_q;
using test::test_config;

TEST(LoggedState, TheWorldReadsBackTheStateItWasPutIn) {
  WorldConfig config = test_config();
  config.object = ObjectKind::ruler;
  SimulatedRobot robot(config);
  LoggedState state;
  state.q_rad = palm_down_q(robot, Vector3(0.02, -0.01, 0.06));
  state.object = LoggedObjectPose{Vector3(-0.03, 0.02, 0.004), 0.3};
  state.pad_compression_m = 0.0015;
  show_logged_state(robot, state);
  const GroundTruth truth = robot.ground_truth();
  EXPECT_LT((truth.q_rad - state.q_rad).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((truth.T_ws_object.translation() - state.object->p_ws_m).norm(), 1e-9);
  EXPECT_NEAR(std::atan2(truth.T_ws_object.linear()(1, 0), truth.T_ws_object.linear()(0, 0)), 0.3, 1e-9);
  EXPECT_NEAR(truth.T_ws_object.linear()(2, 2), 1.0, 1e-12);  // lying flat
  EXPECT_NEAR(truth.pad_compression_m, 0.0015, 1e-12);
  // The palm the camera follows is E of the model library at the same q (an independent route: the URDF's FK).
  const model::RobotModel& urdf = robot.believed_model();
  model::RobotData data(urdf);
  model::forward_kinematics(urdf, data, state.q_rad);
  const Vector3 palm_b = model::frame_pose(urdf, data, urdf.frame_id("palm")).translation();
  EXPECT_LT((palm_position_world_m(robot) - palm_b).norm(), 1e-6);
}

double mean_abs_difference(const RgbImage& a, const RgbImage& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(double(a.rgb[i]) - double(b.rgb[i]));
  return sum / static_cast<double>(a.rgb.size());
}

/// The mean absolute difference of two frames inside a rectangle of pixels (x0, y0 top left; x1, y1 exclusive).
double region_difference(const RgbImage& a, const RgbImage& b, int x0, int y0, int x1, int y1) {
  double sum = 0.0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c) {
        const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(a.width) + x) * 3 + c;
        sum += std::abs(double(a.rgb[i]) - double(b.rgb[i]));
      }
  return sum / (3.0 * (x1 - x0) * (y1 - y0));
}

TEST(SimRender, FollowCameraAndOverlayChangeTheFrameWhereTheyShould) {
  SimulatedRobot robot(test_config());
  robot.reset(palm_down_q(robot, Vector3(0.0, 0.0, 0.05)));
  OffscreenRenderer renderer(robot.mj_model(), 320, 240);
  const Vector3 palm = palm_position_world_m(robot);
  const LookAtCamera at_palm{{palm.x(), palm.y(), palm.z()}, 0.75, 35.0, -28.0};
  const LookAtCamera elsewhere{{palm.x() + 0.6, palm.y() - 0.6, palm.z()}, 0.75, 35.0, -28.0};
  RgbImage plain, with_text, other_view;
  renderer.render(robot.mj_data(), at_palm, {}, plain);
  RenderOptions text;
  text.overlays = {{OverlayText::Corner::top_left, "force set point\nmeasured", "+3.00 N\n+2.98 N"}};
  renderer.render(robot.mj_data(), at_palm, text, with_text);
  renderer.render(robot.mj_data(), elsewhere, {}, other_view);
  ASSERT_EQ(with_text.rgb.size(), 320u * 240u * 3u);
  // The text is in the top left corner and nowhere else.
  EXPECT_GT(region_difference(plain, with_text, 0, 0, 120, 50), 5.0);
  EXPECT_LT(region_difference(plain, with_text, 160, 120, 320, 240), 1e-9);
  // Looking at the palm is not looking elsewhere.
  EXPECT_GT(mean_abs_difference(plain, other_view), 3.0);
}

}  // namespace
}  // namespace hfpc::sim
