// SPDX-License-Identifier: Apache-2.0
// The world against the model library: inertia and bias forces, gravity compensation, flags, errors, seeds.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include <mujoco/mujoco.h>

#include "sim/mjcf_builder.hpp"
#include "sim_test_support.hpp"
#include "support/alloc_counter.hpp"

namespace hfpc::sim::test {
namespace {

JointVector random_q(std::mt19937_64& rng, const model::JointLimits& lim) {
  JointVector q;
  for (int i = 0; i < kNumJoints; ++i)
    q[i] = std::uniform_real_distribution<double>(0.9 * lim.position_min_rad[i], 0.9 * lim.position_max_rad[i])(rng);
  return q;
}

struct DynamicsError {
  double mass_matrix_rel = 0.0;
  double bias_rel = 0.0;
};

/// Largest relative difference of MuJoCo's qM and qfrc_bias to the model library's B and C qd + G.
DynamicsError max_dynamics_error(const SimulatedRobot& robot, int configurations) {
  const mjModel* m = robot.mj_model();
  mjData* d = robot.mj_data();
  const model::RobotModel& model = robot.believed_model();
  model::RobotData data(model);
  std::mt19937_64 rng(42);
  std::vector<mjtNum> full(static_cast<std::size_t>(m->nv * m->nv));
  DynamicsError worst;
  for (int n = 0; n < configurations; ++n) {
    const JointVector q = random_q(rng, model.limits());
    JointVector qd;
    for (int i = 0; i < kNumJoints; ++i) qd[i] = std::uniform_real_distribution<double>(-1.5, 1.5)(rng);
    mj_resetData(m, d);
    for (int i = 0; i < kNumJoints; ++i) {
      d->qpos[m->jnt_qposadr[m->dof_jntid[robot.arm_dof(i)]]] = q[i];
      d->qvel[robot.arm_dof(i)] = qd[i];
    }
    mj_forward(m, d);
    mj_fullM(m, full.data(), d->qM);
    JointMatrix B_sim;
    JointVector bias_sim;
    for (int i = 0; i < kNumJoints; ++i) {
      bias_sim[i] = d->qfrc_bias[robot.arm_dof(i)];
      for (int j = 0; j < kNumJoints; ++j)
        B_sim(i, j) = full[static_cast<std::size_t>(robot.arm_dof(i) * m->nv + robot.arm_dof(j))];
    }
    model::forward_kinematics(model, data, q, qd);
    const JointMatrix B = model::compute_mass_matrix(model, data);
    const JointVector bias = model::compute_coriolis(model, data) + model::compute_gravity(model, data);
    worst.mass_matrix_rel = std::max(worst.mass_matrix_rel, (B_sim - B).norm() / B.norm());
    worst.bias_rel = std::max(worst.bias_rel, (bias_sim - bias).norm() / bias.norm());
  }
  return worst;
}

TEST(SimWorld, InertiaAndBiasEqualTheModelLibrary) {
  WorldConfig config = test_config();
  config.pad.compliant = false;  // no pad dof: the arm dofs only
  const SimulatedRobot robot(config);
  ASSERT_EQ(robot.mj_model()->nv, kNumJoints);
  const DynamicsError err = max_dynamics_error(robot, 50);
  EXPECT_LT(err.mass_matrix_rel, 1e-9);
  EXPECT_LT(err.bias_rel, 1e-9);
}

// The Panda (models/panda.urdf): MuJoCo's bias torque against G(q) + C(q, qd) qd on another arm's description.
TEST(SimWorld, ThePandaInertiaAndBiasEqualTheModelLibrary) {
  WorldConfig config = test_config();
  config.urdf_path = hfpc::test::panda_urdf_path();
  config.plant.inertials_urdf_path.clear();             // one inertial set
  config.home_q_rad = hfpc::test::panda_ready_q_rad();  // q = 0 is outside its joint 4's range
  config.table.p_ws_b_m = Vector3(-0.6, 0.0, 0.075);
  config.pad.compliant = false;
  const SimulatedRobot robot(config);
  ASSERT_EQ(robot.mj_model()->nv, kNumJoints);
  const DynamicsError err = max_dynamics_error(robot, 50);
  // Its inertia tensors are full (the LWR's are diagonal): MuJoCo stores them in principal axes from its own
  // eigen-decomposition, which leaves 1.3e-8 of B (measured), not 1e-9; G dominates the bias.
  EXPECT_LT(err.mass_matrix_rel, 1e-7);
  EXPECT_LT(err.bias_rel, 1e-9);
}

TEST(SimWorld, InertiaCheckSeesALinkMassMismatch) {
  WorldConfig config = test_config();
  config.pad.compliant = false;
  config.mismatch.link_mass_scale = 1.01;
  const DynamicsError err = max_dynamics_error(SimulatedRobot(config), 5);
  EXPECT_GT(err.mass_matrix_rel, 1e-3);
  EXPECT_GT(err.bias_rel, 1e-3);
}

TEST(SimWorld, ContinuousJointIsUnlimitedInTheModelAndInTheMjcf) {
  // joint_a6 (the 7th) made continuous (its <limit> keeps velocity and effort; urdfdom ignores lower/upper on it).
  std::ifstream in(hfpc::test::lwr_urdf_path());
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  const std::string revolute = R"(<joint name="joint_a6" type="revolute">)";
  const std::size_t at = urdf.find(revolute);
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, revolute.size(), R"(<joint name="joint_a6" type="continuous">)");
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "hfpc_test_continuous_a6.urdf";
  std::ofstream(path) << urdf;

  const model::RobotModel model = model::RobotModel::from_urdf_file(path);
  WorldConfig config = test_config();
  config.urdf_path = path.string();
  mjModel* m = load_mjcf_string(build_world_mjcf(config));
  std::filesystem::remove(path);
  ASSERT_NE(m, nullptr);
  const model::JointLimits& lim = model.limits();
  for (int i = 0; i < kNumJoints; ++i) {
    const int id = mj_name2id(m, mjOBJ_JOINT, model.joint_names()[static_cast<std::size_t>(i)].c_str());
    ASSERT_GE(id, 0) << i;
    const bool model_limited = std::isfinite(lim.position_min_rad[i]) && std::isfinite(lim.position_max_rad[i]);
    EXPECT_EQ(model_limited, i != 6) << "joint " << i + 1;
    EXPECT_EQ(m->jnt_limited[id] != 0, model_limited) << "joint " << i + 1;
    if (model_limited) {
      EXPECT_NEAR(m->jnt_range[2 * id], lim.position_min_rad[i], 1e-5) << "joint " << i + 1;  // 6 digits in the MJCF
      EXPECT_NEAR(m->jnt_range[2 * id + 1], lim.position_max_rad[i], 1e-5) << "joint " << i + 1;
    }
  }
  mj_deleteModel(m);
}

TEST(SimWorld, JointDampingArmatureAndFrictionAreZero) {
  const SimulatedRobot robot(test_config());
  const mjModel* m = robot.mj_model();
  for (int i = 0; i < kNumJoints; ++i) {
    EXPECT_EQ(m->dof_damping[robot.arm_dof(i)], 0.0);
    EXPECT_EQ(m->dof_armature[robot.arm_dof(i)], 0.0);
    EXPECT_EQ(m->dof_frictionloss[robot.arm_dof(i)], 0.0);
  }
}

double max_drift_over(SimulatedRobot& robot, const JointVector& q0, double duration_s) {
  robot.reset(q0);
  double drift = 0.0;
  const int cycles = static_cast<int>(duration_s / robot.config().control_period_s);
  for (int k = 0; k < cycles; ++k) {
    robot.command(RobotCommand{});
    robot.step_cycle();
    drift = std::max(drift, (robot.ground_truth().q_rad - q0).cwiseAbs().maxCoeff());
  }
  return drift;
}

TEST(SimWorld, GravityCompensatedArmStaysPutWithZeroCommand) {
  SimulatedRobot robot(test_config());
  JointVector q0;
  q0 << 0.3, 0.7, -0.4, -1.1, 0.5, 0.8, -0.2;
  EXPECT_LT(max_drift_over(robot, q0, 2.0), 1e-3);
  const JointVector q_palm_down = palm_down_q(robot, Vector3(0.0, 0.0, 0.1));
  EXPECT_LT(max_drift_over(robot, q_palm_down, 2.0), 1e-3);
}

TEST(SimWorld, PayloadMismatchMakesTheArmDrift) {
  WorldConfig config = test_config();
  config.mismatch.payload_mass_kg = 1.2;
  SimulatedRobot robot(config);
  JointVector q0;
  q0 << 0.3, 0.7, -0.4, -1.1, 0.5, 0.8, -0.2;
  EXPECT_GT(max_drift_over(robot, q0, 0.5), 1e-2);
}

TEST(SimWorld, TorqueSaturationIsClippedAndFlagged) {
  SimulatedRobot robot(test_config());
  JointVector q0;
  q0 << 0.0, 0.5, 0.0, -1.0, 0.0, 0.5, 0.0;
  robot.reset(q0);
  RobotCommand cmd;
  cmd.tau_add_Nm[1] = 500.0;
  robot.command(cmd);
  robot.step_cycle();
  const RobotMeasurement msr = robot.measure();
  EXPECT_TRUE(msr.torque_saturated);
  EXPECT_DOUBLE_EQ(msr.tau_msr_Nm[1], robot.believed_model().limits().torque_max_Nm[1]);
  robot.command(RobotCommand{});
  robot.step_cycle();
  EXPECT_FALSE(robot.measure().torque_saturated);
}

TEST(SimWorld, JointLimitIsAHardStopAndFlagged) {
  SimulatedRobot robot(test_config());
  JointVector q0;
  q0 << 0.0, 0.5, 0.0, -1.0, 0.0, 0.5, 2.8;
  robot.reset(q0);
  EXPECT_FALSE(robot.measure().joint_limit_hit);
  RobotCommand cmd;
  cmd.tau_add_Nm[6] = 0.1;
  bool flagged = false;
  double q_max = 0.0;
  for (int k = 0; k < 300; ++k) {
    robot.command(cmd);
    robot.step_cycle();
    flagged = flagged || robot.measure().joint_limit_hit;
    q_max = std::max(q_max, robot.ground_truth().q_rad[6]);
  }
  const double limit = robot.believed_model().limits().position_max_rad[6];
  EXPECT_TRUE(flagged);
  EXPECT_GT(q_max, limit - 0.01);
  EXPECT_LT(q_max, limit + 0.02);
}

void expect_invalid(const WorldConfig& config, const std::string& parameter) {
  try {
    config.validate();
    ADD_FAILURE() << "no error for " << parameter;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(parameter), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("allowed"), std::string::npos) << e.what();
  }
}

TEST(SimWorld, BadParametersGiveClearErrors) {
  EXPECT_NO_THROW(test_config().validate());
  WorldConfig c = test_config();
  c.ruler.mass_kg = -0.03;
  expect_invalid(c, "ruler.mass_kg");
  c = test_config();
  c.physics_timestep_s = std::nan("");
  expect_invalid(c, "physics_timestep_s");
  c = test_config();
  c.control_period_s = 0.0025;
  expect_invalid(c, "control_period_s");
  c = test_config();
  c.control_period_s = 0.0;
  expect_invalid(c, "control_period_s");
  c = test_config();
  c.pad.stiffness_N_m = 0.0;
  expect_invalid(c, "pad.stiffness_N_m");
  c = test_config();
  c.ft.force_noise_sigma_N.z() = -1.0;
  expect_invalid(c, "ft.force_noise_sigma_N[2]");
  c = test_config();
  c.banana.mass_kg = std::nan("");
  expect_invalid(c, "banana.mass_kg");
  EXPECT_THROW(object_kind_from_string("pineapple"), std::invalid_argument);
  EXPECT_EQ(object_kind_from_string("ruler"), ObjectKind::ruler);
  c = test_config();
  c.ruler.mass_kg = -1.0;
  EXPECT_THROW(SimulatedRobot robot(c), std::invalid_argument);
  c = test_config();
  c.urdf_path = "/nonexistent/robot.urdf";
  EXPECT_THROW(SimulatedRobot robot(c), std::exception);

  SimulatedRobot robot(test_config());
  JointVector q_out = JointVector::Zero();
  q_out[3] = 2.5;
  EXPECT_THROW(robot.reset(q_out), std::invalid_argument);
}

std::vector<RobotMeasurement> run_pressing(std::uint64_t seed) {
  WorldConfig config = test_config();
  config.seed = seed;
  config.object = ObjectKind::ruler;
  config.ft.force_drift_N_per_sqrt_s = 0.01;
  SimulatedRobot robot(config);
  const JointVector q0 = palm_down_q(robot, Vector3(0.0, 0.1, 0.002));
  robot.reset(q0);
  model::RobotData data(robot.believed_model());
  std::vector<RobotMeasurement> out;
  for (int k = 0; k < 200; ++k) {
    const RobotMeasurement msr = robot.measure();
    out.push_back(msr);
    RobotCommand cmd;
    cmd.tau_add_Nm = pushing_torque(robot.believed_model(), data, msr.q_msr_rad, Vector3(0.0, 0.0, -2.0));
    robot.command(cmd);
    robot.step_cycle();
  }
  return out;
}

TEST(SimWorld, SameSeedSameResultBitForBit) {
  const auto a = run_pressing(7);
  const auto b = run_pressing(7);
  const auto c = run_pressing(8);
  ASSERT_EQ(a.size(), b.size());
  bool differs_with_other_seed = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(std::memcmp(a[k].q_msr_rad.data(), b[k].q_msr_rad.data(), sizeof(double) * kNumJoints), 0);
    EXPECT_EQ(std::memcmp(a[k].ft_raw_s.data(), b[k].ft_raw_s.data(), sizeof(double) * 6), 0);
    EXPECT_EQ(std::memcmp(a[k].tau_msr_Nm.data(), b[k].tau_msr_Nm.data(), sizeof(double) * kNumJoints), 0);
    differs_with_other_seed = differs_with_other_seed || a[k].ft_raw_s != c[k].ft_raw_s;
  }
  EXPECT_TRUE(differs_with_other_seed);
}

TEST(SimWorld, CycleDoesNotAllocate) {
  WorldConfig config = test_config();
  config.object = ObjectKind::banana;
  SimulatedRobot robot(config);
  robot.reset(palm_down_q(robot, Vector3(0.0, 0.0, 0.001)));
  RobotCommand cmd;
  cmd.tau_add_Nm[1] = 1.0;
  robot.command(cmd);
  robot.step_cycle();
  const hfpc::test::AllocationScope scope;
  for (int k = 0; k < 50; ++k) {
    const RobotMeasurement msr = robot.measure();
    cmd.tau_add_Nm[0] = 1e-3 * msr.q_msr_rad[0];
    robot.command(cmd);
    robot.step_cycle();
  }
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace hfpc::sim::test
