// SPDX-License-Identifier: Apache-2.0
// Unit tests of the control layer: every formula of eq. 18 against an independent route, trajectories and filters
// against finite differences and closed forms, limits, singularity handling, config validation, allocations.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/SVD>
#include <numbers>

#include <Eigen/Eigenvalues>

#include "control/approach_controller.hpp"
#include "control/filters.hpp"
#include "control/hybrid_controller.hpp"
#include "control/operational_space.hpp"
#include "control/output_limits.hpp"
#include "control/trajectory.hpp"
#include "model/kinematics.hpp"
#include "model/zyz.hpp"
#include "plant.hpp"
#include "support/alloc_counter.hpp"

namespace hfpc::control {
namespace {

using test::lwr_model;

struct Fixture {
  const model::RobotModel& model = lwr_model();
  model::RobotData data{model};
  model::CycleFrames frames{model.frame_id("ft_sensor"), model.frame_id("palm"), model.frame_id("link_4"),
                            model.frame_id("link_5")};
  model::CycleTerms terms{};
  model::TableFrame table = model::TableFrame::from_offset(Vector3(-0.7, 0.0, 0.075));
};

JointVector perturbed_q(int k) {
  JointVector q = test::nominal_q();
  for (int i = 0; i < kNumJoints; ++i) q(i) += 0.15 * std::sin(1.3 * (i + 1) + 0.7 * k);
  return q;
}
JointVector some_qd(int k) {
  JointVector qd;
  for (int i = 0; i < kNumJoints; ++i) qd(i) = 0.6 * std::cos(0.9 * (i + 1) + 1.1 * k);
  return qd;
}

Vector6 x_ws_at(Fixture& f, const JointVector& q) {
  model::forward_kinematics(f.model, f.data, q);
  const Pose T = f.table.pose_in_ws(model::frame_pose(f.model, f.data, f.frames.palm));
  Vector6 x;
  x.head<3>() = T.translation();
  x.tail<3>() = model::rotation_to_zyz(T.linear());
  return x;
}

TEST(InnerLoop, ClosedLoopAccelerationEqualsCommandThroughInverseDynamics) {
  Fixture f;
  for (int k = 0; k < 5; ++k) {
    const JointVector q = perturbed_q(k), qd = some_qd(k);
    model::compute_cycle_terms(f.model, f.data, f.frames, q, qd, f.terms);
    OperationalState op;
    ASSERT_TRUE(compute_operational_state(f.terms, f.table, qd, 0.1, op));
    InnerLoopMatrices m;
    ASSERT_TRUE(compute_inner_loop_matrices(f.terms.mass_matrix, f.terms.J_s, op.J_A_ws, 1e-6, m));
    Vector6 a_cmd, w_S;
    JointVector gamma_0;
    for (int i = 0; i < 6; ++i) a_cmd(i) = 0.5 * std::sin(2.0 * i + k), w_S(i) = 3.0 * std::cos(1.5 * i + k);
    for (int i = 0; i < kNumJoints; ++i) gamma_0(i) = 2.0 * std::sin(0.8 * i - k);
    const JointVector tau = inner_loop_torque(f.terms.coriolis, f.terms.J_s, m, a_cmd, op.J_A_dot_qd_ws, w_S, gamma_0);

    // Plant: B qdd + C qd = tau - J_S' w_S with B and C qd from the recursive Newton-Euler route.
    model::forward_kinematics(f.model, f.data, q, qd);
    const JointVector c_qd = model::inverse_dynamics(f.model, f.data, JointVector::Zero(), false);
    JointMatrix B;
    for (int j = 0; j < kNumJoints; ++j) {
      B.col(j) = model::inverse_dynamics(f.model, f.data, JointVector::Unit(j), false) - c_qd;
    }
    const JointVector qdd = B.ldlt().solve(tau - c_qd - f.terms.J_s.transpose() * w_S);

    // Route 1: xdd = J_A qdd + J_A_dot qd.
    const Vector6 xdd = op.J_A_ws * qdd + op.J_A_dot_qd_ws;
    EXPECT_LT((xdd - a_cmd).norm(), 1e-6) << "k = " << k;
    // Route 2: second central difference of x_ws along q(t) = q + qd t + qdd t^2 / 2 (no Jacobians at all).
    const double h = 1e-4;
    const Vector6 x_p = x_ws_at(f, q + qd * h + 0.5 * qdd * h * h);
    const Vector6 x_0 = x_ws_at(f, q);
    const Vector6 x_m = x_ws_at(f, q - qd * h + 0.5 * qdd * h * h);
    Vector6 second_difference;
    for (int i = 0; i < 6; ++i) {
      const double up = i < 3 ? x_p(i) - x_0(i) : model::wrap_angle(x_p(i) - x_0(i));
      const double down = i < 3 ? x_0(i) - x_m(i) : model::wrap_angle(x_0(i) - x_m(i));
      second_difference(i) = (up - down) / (h * h);
    }
    EXPECT_LT((second_difference - a_cmd).norm(), 1e-3) << "k = " << k;
  }
}

TEST(InnerLoop, NullSpaceTorqueProducesNoOperationalAcceleration) {
  Fixture f;
  for (int k = 0; k < 5; ++k) {
    const JointVector q = perturbed_q(k);
    model::compute_cycle_terms(f.model, f.data, f.frames, q, JointVector::Zero(), f.terms);
    OperationalState op;
    ASSERT_TRUE(compute_operational_state(f.terms, f.table, JointVector::Zero(), 0.1, op));
    InnerLoopMatrices m;
    ASSERT_TRUE(compute_inner_loop_matrices(f.terms.mass_matrix, f.terms.J_s, op.J_A_ws, 1e-6, m));
    JointVector gamma_0;
    for (int i = 0; i < kNumJoints; ++i) gamma_0(i) = 5.0 * std::sin(0.8 * i - k);
    const JointVector tau_null = m.null_projector * gamma_0;
    ASSERT_GT(tau_null.norm(), 0.01 * gamma_0.norm());  // the projection does not simply vanish
    const JointVector qdd = f.terms.mass_matrix.ldlt().solve(tau_null);
    EXPECT_LT((op.J_A_ws * qdd).norm(), 1e-9 * tau_null.norm() + 1e-12);
    EXPECT_LT((f.terms.J_s * qdd).norm(), 1e-9 * tau_null.norm() + 1e-12);
    // gamma = Jbar' tau (eq. 16) is zero for the null-space torque.
    EXPECT_LT((m.Jbar_S.transpose() * tau_null).norm(), 1e-9 * tau_null.norm());
  }
}

TEST(InnerLoop, DynamicallyConsistentInverseIsAGeneralizedInverse) {
  Fixture f;
  model::compute_cycle_terms(f.model, f.data, f.frames, perturbed_q(2), JointVector::Zero(), f.terms);
  OperationalState op;
  ASSERT_TRUE(compute_operational_state(f.terms, f.table, JointVector::Zero(), 0.1, op));
  InnerLoopMatrices m;
  ASSERT_TRUE(compute_inner_loop_matrices(f.terms.mass_matrix, f.terms.J_s, op.J_A_ws, 1e-6, m));
  EXPECT_LT((f.terms.J_s * m.Jbar_S - Matrix6::Identity()).norm(), 1e-9);
  // Jbar_S minimizes kinetic energy: B Jbar_S = J_S' Lambda_S (definition, B-weighted pseudo-inverse).
  EXPECT_LT((f.terms.mass_matrix * m.Jbar_S - f.terms.J_s.transpose() * m.lambda_S).norm(), 1e-8);
  // Lambda_A (J_A B^-1 J_S') = I, and J_A = M J_S with M from the rigid-body twist shift and T^-1 (section 3.1).
  EXPECT_LT((m.lambda_A * (op.J_A_ws * m.B_inv * f.terms.J_s.transpose()) - Matrix6::Identity()).norm(), 1e-8);
  Matrix6 shift = Matrix6::Identity();
  shift.topRightCorner<3, 3>() = -skew(f.terms.T_b_ee.translation() - f.terms.T_b_s.translation());
  Matrix3 T_inv;
  ASSERT_TRUE(model::zyz_rate_matrix_inverse(op.x_ws.tail<3>(), 0.1, T_inv));
  Matrix6 M = Matrix6::Zero();
  M.topLeftCorner<3, 3>() = f.table.R_ws_b();
  M.bottomRightCorner<3, 3>() = T_inv * f.table.R_ws_b();
  EXPECT_LT((op.J_A_ws - M * shift * f.terms.J_s).norm(), 1e-9);
}

// The singularity check against the exact eigenvalues (Eigen's eigensolver on J_S B^-1 J_S'): the same verdict on
// every threshold from far below to far above the spectrum, a reported value that never exceeds the true smallest
// eigenvalue, and the exact one whenever the check fails. Poses run from the working posture to a stretched wrist.
TEST(InnerLoop, SingularityCheckAgreesWithTheExactSmallestEigenvalue) {
  Fixture f;
  int refused = 0, accepted = 0;
  for (int k = 0; k < 40; ++k) {
    JointVector q = perturbed_q(k);
    q(5) = std::numbers::pi / 2 * (1.0 - std::pow(0.7, k % 12));  // towards the wrist singularity at a6 = 90 deg
    model::compute_cycle_terms(f.model, f.data, f.frames, q, JointVector::Zero(), f.terms);
    const Matrix6 lambda_S_inv = f.terms.J_s * f.terms.mass_matrix.inverse() * f.terms.J_s.transpose();
    const double exact_min = Eigen::SelfAdjointEigenSolver<Matrix6>(lambda_S_inv).eigenvalues()(0);
    const Jacobian J_A_ws = f.table.jacobian_in_ws(f.terms.J_s);  // any invertible J_A: the check is on J_S only
    for (const double threshold : {1e-8, 1e-5, 1e-3, 1e-2, 0.1, 1.0, 10.0}) {
      InnerLoopMatrices m;
      const bool ok = compute_inner_loop_matrices(f.terms.mass_matrix, f.terms.J_s, J_A_ws, threshold, m);
      EXPECT_EQ(ok, exact_min >= threshold) << "pose " << k << ", threshold " << threshold;
      EXPECT_LE(m.min_eig_lambda_S_inv, exact_min * (1.0 + 1e-9));
      if (!ok) {
        EXPECT_NEAR(m.min_eig_lambda_S_inv, exact_min, 1e-9 * std::max(1.0, std::abs(exact_min)));
      }
      (ok ? accepted : refused) += 1;
    }
  }
  EXPECT_GT(refused, 20);
  EXPECT_GT(accepted, 20);
}

TEST(InnerLoop, AnalyticJacobianMatchesFiniteDifferences) {
  Fixture f;
  const JointVector q = perturbed_q(3), qd = some_qd(3);
  model::compute_cycle_terms(f.model, f.data, f.frames, q, qd, f.terms);
  OperationalState op;
  ASSERT_TRUE(compute_operational_state(f.terms, f.table, qd, 0.1, op));
  const double h = 1e-6;
  Vector6 dx = x_ws_at(f, q + h * qd) - x_ws_at(f, q - h * qd);
  for (int i = 3; i < 6; ++i) dx(i) = model::wrap_angle(dx(i));
  EXPECT_LT((dx / (2 * h) - op.xdot_ws).norm(), 1e-6);
}

TEST(InternalMotion, GammaZeroIsTheTransposedJacobianOfAFiniteDifferenceState) {
  Fixture f;
  const JointVector q = perturbed_q(1), qd = some_qd(1);
  model::compute_cycle_terms(f.model, f.data, f.frames, q, qd, f.terms);
  InternalMotionGains gains{2.0, 3.0, 0.0};
  InternalMotionState state;
  const double z_des = f.terms.T_b_l4.translation().z() + 0.02, phi_des = 0.1;
  const JointVector gamma_0 = internal_motion_torque(f.terms, qd, z_des, phi_des, gains, 0.1, state);
  // Independent route: gamma_0 = -grad_q of the potential V = k_z/2 (z_des - z_l4)^2 + k_att/2 (phi_des - phi_l5)^2.
  auto potential = [&](const JointVector& qq) {
    model::forward_kinematics(f.model, f.data, qq);
    const double z = model::frame_pose(f.model, f.data, f.frames.link4).translation().z();
    const double phi = model::rotation_to_zyz(model::frame_pose(f.model, f.data, f.frames.link5).linear())(2);
    return 0.5 * gains.k_p_z * std::pow(z_des - z, 2) + 0.5 * gains.k_p_att * std::pow(phi_des - phi, 2);
  };
  JointVector gradient;
  for (int j = 0; j < kNumJoints; ++j) {
    const double h = 1e-6;
    gradient(j) = (potential(q + h * JointVector::Unit(j)) - potential(q - h * JointVector::Unit(j))) / (2 * h);
  }
  EXPECT_LT((gamma_0 + gradient).norm(), 1e-6 * std::max(1.0, gradient.norm()));
}

TEST(Trajectory, QuinticBoundaryConditionsAndDerivatives) {
  QuinticTrajectory<2> traj;
  const Eigen::Vector2d p0(0.1, -0.2), v0(0.3, 0.0), a0(-1.0, 0.5), pf(0.4, 0.7);
  const double t0 = 1.0, T = 2.0;
  traj.plan(t0, p0, v0, a0, pf, T);
  ReferenceSample<2> s, sp, sm;
  traj.sample(t0, s);
  EXPECT_LT((s.position - p0).norm(), 1e-12);
  EXPECT_LT((s.velocity - v0).norm(), 1e-12);
  EXPECT_LT((s.acceleration - a0).norm(), 1e-12);
  traj.sample(t0 + T - 1e-9, s);
  EXPECT_LT((s.position - pf).norm(), 1e-8);
  EXPECT_LT(s.velocity.norm(), 1e-7);
  EXPECT_LT(s.acceleration.norm(), 1e-6);
  for (double t : {1.3, 1.9, 2.6}) {
    const double h = 1e-5;
    traj.sample(t, s);
    traj.sample(t + h, sp);
    traj.sample(t - h, sm);
    EXPECT_LT(((sp.position - sm.position) / (2 * h) - s.velocity).norm(), 1e-7);
    EXPECT_LT(((sp.velocity - sm.velocity) / (2 * h) - s.acceleration).norm(), 1e-6);
  }
  // The report's case (rest to rest): peak speed 15/8 h/T at mid-time.
  traj.plan(0.0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), pf, T);
  traj.sample(0.5 * T, s);
  EXPECT_NEAR(s.velocity(0), 15.0 / 8.0 * pf(0) / T, 1e-12);
  EXPECT_NEAR(s.velocity(0), kQuinticPeakRateFactor * pf(0) / T, 1e-12);
  EXPECT_NEAR(s.position(1), 0.5 * pf(1), 1e-12);
}

TEST(Trajectory, ReplanFromAMovingReferenceIsContinuous) {
  QuinticTrajectory<1> traj;
  traj.plan(0.0, Eigen::Matrix<double, 1, 1>(0.0), Eigen::Matrix<double, 1, 1>(0.0), Eigen::Matrix<double, 1, 1>(0.0),
            Eigen::Matrix<double, 1, 1>(1.0), 2.0);
  ReferenceSample<1> before, after;
  traj.sample(0.7, before);
  traj.plan(0.7, before.position, before.velocity, before.acceleration, Eigen::Matrix<double, 1, 1>(-0.5), 1.5);
  traj.sample(0.7, after);
  EXPECT_NEAR(after.position(0), before.position(0), 1e-12);
  EXPECT_NEAR(after.velocity(0), before.velocity(0), 1e-12);
  EXPECT_NEAR(after.acceleration(0), before.acceleration(0), 1e-12);
}

TEST(Trajectory, CubicBoundaryConditions) {
  CubicTrajectory<1> traj;
  using V = Eigen::Matrix<double, 1, 1>;
  traj.plan(0.5, V(1.0), V(0.4), V(3.0), 2.0);
  V f, fd, fp, fdp, fm, fdm;
  traj.sample(0.5, f, fd);
  EXPECT_NEAR(f(0), 1.0, 1e-12);
  EXPECT_NEAR(fd(0), 0.4, 1e-12);
  traj.sample(2.5 - 1e-9, f, fd);
  EXPECT_NEAR(f(0), 3.0, 1e-8);
  EXPECT_NEAR(fd(0), 0.0, 1e-7);
  traj.sample(1.2, f, fd);
  traj.sample(1.2 + 1e-6, fp, fdp);
  traj.sample(1.2 - 1e-6, fm, fdm);
  EXPECT_NEAR((fp(0) - fm(0)) / 2e-6, fd(0), 1e-7);
}

TEST(Filters, ExponentialSmoothingFollowsTheReportRecursion) {
  ExponentialRateEstimator<1> est;  // the default time constant: the report's alpha = 0.2 at 3 ms
  using V = Eigen::Matrix<double, 1, 1>;
  est.reset(V(0.0));
  const double ts = 0.003, slope = 0.5;
  double qd_expected = 0.0, qdd_expected = 0.0;
  for (int k = 1; k <= 200; ++k) {
    est.update(V(slope * k * ts), ts);
    const double qd_prev = qd_expected;
    qd_expected = 0.8 * qd_expected + 0.2 * slope;
    qdd_expected = 0.8 * qdd_expected + 0.2 * (qd_expected - qd_prev) / ts;
  }
  EXPECT_EQ(est.alpha(), 0.2);  // the double 0.2 exactly: the LWR at 3 ms runs as with a fixed alpha
  EXPECT_NEAR(est.velocity()(0), qd_expected, 1e-12);
  EXPECT_NEAR(est.velocity()(0), slope, 1e-9);  // converges to the slope of a ramp
  EXPECT_NEAR(est.acceleration()(0), qdd_expected, 1e-9);
  EXPECT_THROW(ExponentialRateEstimator<1>(-0.01), std::invalid_argument);
  EXPECT_THROW(ExponentialRateEstimator<1>(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

TEST(Filters, ExponentialSmoothingIsAFirstOrderLagInTimeAtAnyRate) {
  // A ramp in q from rest: the estimate follows a first-order lag of time constant tau in continuous time,
  // qd(t) = slope (1 - exp(-t / tau)), sampled at t = k t_s, whatever t_s (1 - alpha)^k = exp(-k t_s / tau).
  using V = Eigen::Matrix<double, 1, 1>;
  const double tau = kVelocitySmoothingTimeConstant_s, slope = 0.5, t_end = 0.030;
  for (const double ts : {0.001, 0.002, 0.003, 0.005}) {
    ExponentialRateEstimator<1> est(tau);
    est.reset(V(0.0));
    const int cycles = static_cast<int>(std::lround(t_end / ts));
    for (int k = 1; k <= cycles; ++k) est.update(V(slope * k * ts), ts);
    EXPECT_NEAR(est.velocity()(0), slope * (1.0 - std::exp(-t_end / tau)), 1e-12) << "t_s = " << ts;
  }
  EXPECT_NEAR(smoothing_alpha(0.001, tau), 0.0717, 1e-4);  // the alpha at 1 kHz
  EXPECT_EQ(smoothing_alpha(0.003, 0.0), 1.0);             // tau = 0: no smoothing
}

TEST(OutputLimits, SaturatesAndRateLimits) {
  TorqueLimiter limiter;
  limiter.configure(lwr_model().limits().torque_max_Nm, 1000.0);
  limiter.reset(JointVector::Zero());
  OutputLimitFlags flags;
  JointVector tau = limiter.apply(JointVector::Constant(10.0), 0.003, flags);
  EXPECT_TRUE(flags.rate_limited);
  EXPECT_NEAR(tau(0), 3.0, 1e-12);  // 1 Nm per ms over 3 ms
  for (int k = 0; k < 200; ++k) tau = limiter.apply(JointVector::Constant(500.0), 0.003, flags);
  EXPECT_TRUE(flags.torque_saturated);
  EXPECT_NEAR(tau(0), 176.0, 1e-9);
  EXPECT_NEAR(tau(6), 38.0, 1e-9);
  JointVector nan_tau = JointVector::Constant(std::numeric_limits<double>::quiet_NaN());
  tau = limiter.apply(nan_tau, 0.003, flags);
  EXPECT_TRUE(tau.allFinite());
}

RobotMeasurement measurement_at(const JointVector& q, double t = 0.0) {
  RobotMeasurement m;
  m.q_msr_rad = q;
  m.time_s = t;
  return m;
}

/// The arm straight up, a6 bent so that z_ee is vertical (ZYZ theta = 0); checked against the model.
JointVector zyz_singular_q() {
  JointVector q = JointVector::Zero();
  q(5) = 0.25;
  model::RobotData data(lwr_model());
  model::forward_kinematics(lwr_model(), data, q);
  const Matrix3 R_b_ee = model::frame_pose(lwr_model(), data, lwr_model().frame_id("palm")).linear();
  if (std::abs(R_b_ee(2, 2)) < 1.0 - 1e-9) q(5) = -0.25;
  return q;
}

TEST(Singularity, ActivationIsRefusedWithAReason) {
  HybridController controller;
  controller.configure(lwr_model(), HybridControllerConfig{});
  // Arm straight up with the wrist bent by the wedge palm's 0.25 rad (models/lwr4plus.urdf): z_ee is vertical,
  // theta of R_ws_ee = 0.
  Outcome outcome = controller.activate(measurement_at(zyz_singular_q()));
  EXPECT_FALSE(outcome.ok);
  EXPECT_EQ(outcome.reason, ControlReason::zyz_singularity);
  EXPECT_NE(outcome.message.find("sin theta"), std::string::npos) << outcome.message;
  // Arm stretched with the wrist bent: ZYZ fine, but a1, e1 and a4 are aligned (rank-deficient J_S).
  JointVector q_stretched = JointVector::Zero();
  q_stretched(5) = std::numbers::pi / 2;
  outcome = controller.activate(measurement_at(q_stretched));
  EXPECT_FALSE(outcome.ok);
  EXPECT_EQ(outcome.reason, ControlReason::lambda_singular) << outcome.message;
  EXPECT_FALSE(controller.active());
}

TEST(Singularity, UpdateHoldsWithoutNaN) {
  HybridController controller;
  controller.configure(lwr_model(), HybridControllerConfig{});
  ASSERT_TRUE(controller.activate(measurement_at(test::nominal_q())).ok);
  double t = 0.0;
  auto next = [&t] { return t += 0.003; };
  for (int k = 0; k < 10; ++k) {
    const double tk = next();
    controller.update(tk, 0.003, measurement_at(test::nominal_q(), tk), Wrench::Zero());
  }
  const JointVector q_singular = zyz_singular_q();
  const RobotCommand& cmd = controller.update(next(), 0.003, measurement_at(q_singular), Wrench::Zero());
  EXPECT_TRUE(cmd.tau_add_Nm.allFinite());
  EXPECT_EQ(controller.status().reason, ControlReason::zyz_singularity);
  JointVector q_nan = test::nominal_q();
  q_nan(2) = std::numeric_limits<double>::quiet_NaN();
  const RobotCommand& cmd2 = controller.update(next(), 0.003, measurement_at(q_nan), Wrench::Zero());
  EXPECT_TRUE(cmd2.tau_add_Nm.allFinite());
  EXPECT_EQ(controller.status().reason, ControlReason::non_finite);
  Wrench w_nan = Wrench::Zero();
  w_nan(0) = std::numeric_limits<double>::infinity();
  const RobotCommand& cmd3 = controller.update(next(), 0.003, measurement_at(test::nominal_q()), w_nan);
  EXPECT_TRUE(cmd3.tau_add_Nm.allFinite());
  EXPECT_EQ(controller.status().reason, ControlReason::non_finite);
  // Back at a good configuration the controller resumes.
  controller.update(next(), 0.003, measurement_at(test::nominal_q()), Wrench::Zero());
  EXPECT_EQ(controller.status().reason, ControlReason::ok);
}

TEST(Singularity, UpdateHoldsAtAKinematicSingularity) {
  HybridController controller;
  controller.configure(lwr_model(), HybridControllerConfig{});
  ASSERT_TRUE(controller.activate(measurement_at(test::nominal_q())).ok);
  JointVector q_stretched = JointVector::Zero();
  q_stretched(5) = std::numbers::pi / 2;
  const RobotCommand& cmd = controller.update(0.003, 0.003, measurement_at(q_stretched), Wrench::Zero());
  EXPECT_TRUE(cmd.tau_add_Nm.allFinite());
  EXPECT_EQ(controller.status().reason, ControlReason::lambda_singular);
  EXPECT_LT(controller.status().min_lambda_eigenvalue, HybridControllerConfig{}.min_lambda_eigenvalue);
}

TEST(Approach, TooFastPlanIsRefusedWithTheJointNamed) {
  ApproachController controller;
  controller.configure(lwr_model(), ApproachControllerConfig{});
  ASSERT_TRUE(controller.activate(measurement_at(test::nominal_q())).ok);
  JointVector goal = test::nominal_q();
  goal(0) += 1.5;
  const Outcome fast = controller.plan_to_joints(0.0, goal, 0.5);
  EXPECT_FALSE(fast.ok);
  EXPECT_EQ(fast.reason, ControlReason::trajectory_too_fast);
  EXPECT_NE(fast.message.find("joint_a1"), std::string::npos) << fast.message;
  EXPECT_LT((controller.goal_rad() - test::nominal_q()).norm(), 1e-12);
  EXPECT_TRUE(controller.plan_to_joints(0.0, goal, 3.0).ok);
  JointVector outside = test::nominal_q();
  outside(3) = 2.1;
  const Outcome limit = controller.plan_to_joints(0.0, outside, 3.0);
  EXPECT_FALSE(limit.ok);
  EXPECT_EQ(limit.reason, ControlReason::ik_outside_limits);
}

TEST(Config, ValidateNamesTheField) {
  HybridControllerConfig config;
  config.min_abs_sin_theta = 2.0;
  try {
    config.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_abs_sin_theta"), std::string::npos) << e.what();
  }
  config = {};
  config.gains.force_damping(2) = -1.0;
  EXPECT_THROW(config.validate(), std::invalid_argument);
  ApproachControllerConfig approach;
  approach.k_p = -1.0;
  try {
    approach.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("k_p"), std::string::npos) << e.what();
  }
  HybridController controller;
  HybridControllerConfig bad_frame;
  bad_frame.palm_frame = "no_such_link";
  EXPECT_ANY_THROW(controller.configure(lwr_model(), bad_frame));
}

TEST(RealTime, NoHeapAllocationInUpdate) {
  const RobotMeasurement m0 = measurement_at(test::nominal_q());
  HybridController hybrid;
  HybridControllerConfig with_observer;  // the disturbance observer and the stiffness scheduling on too
  with_observer.observer_gain_per_s = 100.0;
  with_observer.stiffness_scheduling = true;
  hybrid.configure(lwr_model(), with_observer);
  ASSERT_TRUE(hybrid.activate(m0).ok);
  hybrid.set_pressing_force(0.0, 2.0, 1.0);
  hybrid.set_force_integral(true);  // the integral's path runs every cycle until the selection change at k = 500
  HybridControllerConfig position_config;
  position_config.force_controlled = {};
  HybridController position;
  position.configure(lwr_model(), position_config);
  ASSERT_TRUE(position.activate(m0).ok);
  HybridControllerConfig posture_config;
  posture_config.null_space = NullSpaceTask::joint_posture;
  HybridController posture;
  posture.configure(lwr_model(), posture_config);
  ASSERT_TRUE(posture.activate(m0).ok);
  ApproachController approach;
  approach.configure(lwr_model(), ApproachControllerConfig{});
  ASSERT_TRUE(approach.activate(m0).ok);
  JointVector q_goal = test::nominal_q();
  q_goal(0) += 0.2;
  ASSERT_TRUE(approach.plan_to_joints(0.0, q_goal, 2.0).ok);
  Wrench contact = Wrench::Zero();
  contact(0) = 1.5;
  double t = 0.0;
  JointVector sum = JointVector::Zero();
  test::AllocationScope scope;
  for (int k = 0; k < 1000; ++k) {
    t += 0.003;
    RobotMeasurement m = m0;
    m.time_s = t;
    m.q_msr_rad(1) += 1e-4 * std::sin(0.01 * k);
    sum += hybrid.update(t, 0.003, m, contact).tau_add_Nm;
    sum += position.update(t, 0.003, m, contact).tau_add_Nm;
    sum += posture.update(t, 0.003, m, contact).tau_add_Nm;
    sum += approach.update(t, 0.003, m).tau_add_Nm;
    if (k == 250) hybrid.set_force_integral(false);
    if (k == 300) hybrid.set_force_integral(true);
    if (k == 500) {
      hybrid.set_force_selection({false, false, false, false, false, false});
      hybrid.set_gains(HybridGains{});
    }
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_TRUE(sum.allFinite());
}

TEST(HybridController, BothNullSpaceTasksLeaveTheEndEffectorAccelerationAtZero) {
  // Two controllers with the same inputs, one with the null-space gains and one with them zero: the difference of
  // their torques is the projected gamma_0 alone. The model's own B (model::compute_mass_matrix) and the palm's and
  // the sensor's geometric Jacobians (not the controller's matrices) give it no acceleration of the hand.
  // The arm moved 0.02 rad along its self-motion (the kernel of the palm's Jacobian): the hand barely moves, so the
  // task's own torque stays far from the torque limits and both controllers' outputs are their laws'.
  const RobotMeasurement m0 = measurement_at(test::nominal_q());
  model::RobotData data(lwr_model());
  Jacobian J_E0;
  model::forward_kinematics(lwr_model(), data, m0.q_msr_rad);
  model::frame_jacobian(lwr_model(), data, lwr_model().frame_id("palm"), J_E0);
  const JointVector dq = 0.02 * Eigen::JacobiSVD<Jacobian>(J_E0, Eigen::ComputeFullV).matrixV().col(6);
  RobotMeasurement m1 = measurement_at(test::nominal_q(), 0.003);
  m1.q_msr_rad += dq;
  model::forward_kinematics(lwr_model(), data, m1.q_msr_rad);
  const JointMatrix B = model::compute_mass_matrix(lwr_model(), data);
  Jacobian J_E, J_S;
  model::frame_jacobian(lwr_model(), data, lwr_model().frame_id("palm"), J_E);
  model::frame_jacobian(lwr_model(), data, lwr_model().frame_id("ft_sensor"), J_S);
  for (const NullSpaceTask kind : {NullSpaceTask::elbow_height_roll, NullSpaceTask::joint_posture}) {
    HybridControllerConfig with;
    with.force_controlled = {};
    with.null_space = kind;
    with.max_torque_rate_Nm_per_s = 1e9;  // no rate limit: the first cycle's torque is the law's
    HybridControllerConfig without = with;
    without.gains.internal_motion = InternalMotionGains{0.0, 0.0, 0.0};
    without.gains.joint_posture = JointPostureGains{0.0, 0.0};
    HybridController a, b;
    a.configure(lwr_model(), with);
    b.configure(lwr_model(), without);
    ASSERT_TRUE(a.activate(m0).ok);
    ASSERT_TRUE(b.activate(m0).ok);
    const JointVector tau_null =
        a.update(0.003, 0.003, m1, Wrench::Zero()).tau_add_Nm - b.update(0.003, 0.003, m1, Wrench::Zero()).tau_add_Nm;
    ASSERT_FALSE(a.status().torque_saturated || b.status().torque_saturated) << to_string(kind);
    ASSERT_GT(tau_null.norm(), 0.05) << to_string(kind);  // the task does act
    const JointVector qdd = B.ldlt().solve(tau_null);
    EXPECT_LT((J_E * qdd).norm(), 1e-9 * tau_null.norm()) << to_string(kind);
    EXPECT_LT((J_S * qdd).norm(), 1e-9 * tau_null.norm()) << to_string(kind);
    if (kind == NullSpaceTask::joint_posture) {
      // gamma_0 = K_q (q_ref - q) - D_q qd with q_ref = q at activation and qd = alpha dq / dt (the first estimate),
      // through the controller's projector.
      const JointPostureGains g;
      const JointVector gamma_0 = g.K_q_Nm_per_rad * (-dq) - g.D_q_Nms_per_rad * (0.2 * dq / 0.003);
      EXPECT_LT((tau_null - a.inner_loop().null_projector * gamma_0).norm(), 1e-9 * gamma_0.norm());
    }
  }
  EXPECT_STREQ(to_string(null_space_task_from_string("joint_posture")), "joint_posture");
  EXPECT_THROW(null_space_task_from_string("elbow"), std::invalid_argument);
}

TEST(HybridController, ForceIntegralIsClampedAndOnlyRunsUnderForceControl) {
  // Free air (no contact) with a 2 N set point: F_des - F = -2 N every cycle, so a_I would grow by K_i * 2 N per
  // second without the clamp. It must stop at -force_integral_limit_m_s2, and stay zero on position DoFs.
  const RobotMeasurement m0 = measurement_at(test::nominal_q());
  HybridControllerConfig config;
  config.force_integral_limit_m_s2 = 0.5;
  config.max_torque_rate_Nm_per_s = 1e6;  // keep the anti-windup freeze (rate limit) out of this test
  HybridController hybrid;
  hybrid.configure(lwr_model(), config);
  ASSERT_TRUE(hybrid.activate(m0).ok);
  hybrid.set_pressing_force(0.0, 2.0, 0.0);
  hybrid.set_force_integral(true);
  double t = 0.0;
  for (int k = 0; k < 100; ++k) hybrid.update(t += 0.003, 0.003, m0, Wrench::Zero());
  // 0.3 s of -2 N error at K_i = 3: -1.8 m/s^2 unclamped, clamped at -0.5.
  EXPECT_DOUBLE_EQ(hybrid.status().force_integral_m_s2(2), -0.5);
  EXPECT_DOUBLE_EQ(hybrid.status().force_integral_m_s2(0), 0.0);
  EXPECT_TRUE(hybrid.status().force_integral_enabled);
  hybrid.set_force_integral(false);
  hybrid.update(t += 0.003, 0.003, m0, Wrench::Zero());
  EXPECT_DOUBLE_EQ(hybrid.status().force_integral_m_s2(2), 0.0);
  // One cycle after switching on: exactly K_i * error * dt (the integral starts at zero: bumpless).
  hybrid.set_force_integral(true);
  hybrid.update(t += 0.003, 0.003, m0, Wrench::Zero());
  EXPECT_NEAR(hybrid.status().force_integral_m_s2(2), 3.0 * hybrid.status().force_error_ws(2) * 0.003, 1e-12);
}

// The disturbance observer's contact torque comes from the unfiltered wrench when one is given (docs/control.md,
// "Two F/T paths"), the force law from the filtered one. Arm held still, nothing compensated: the residual settles at
// r = -(tau_acting + J_S' w) for whichever wrench w the observer is told about, so two controllers fed the same
// filtered wrench (same commands) differ by exactly -J_S' (w_fast - w_filtered), J_S from the model on its own.
TEST(HybridController, ObserverUsesTheUnfilteredWrenchAndTheForceLawTheFilteredOne) {
  HybridControllerConfig config;
  config.observer_gain_per_s = 100.0;
  config.compensated_joints.fill(false);
  HybridController with_fast, without_fast;
  with_fast.configure(lwr_model(), config);
  without_fast.configure(lwr_model(), config);
  const JointVector q = test::nominal_q();
  Wrench filtered_s, fast_s;
  filtered_s << 0.1, -0.2, 2.0, 0.01, 0.02, -0.005;
  fast_s << 0.4, 0.1, 3.0, -0.02, 0.03, 0.01;
  ASSERT_TRUE(with_fast.activate(measurement_at(q), filtered_s).ok);
  ASSERT_TRUE(without_fast.activate(measurement_at(q), filtered_s).ok);
  for (int k = 1; k <= 2000; ++k) {
    const double t = 0.003 * k;
    const RobotCommand a = with_fast.update(t, 0.003, measurement_at(q, t), filtered_s, &fast_s);
    const RobotCommand& b = without_fast.update(t, 0.003, measurement_at(q, t), filtered_s);
    ASSERT_LT((a.tau_add_Nm - b.tau_add_Nm).norm(), 1e-12) << "the force law must see the same wrench, cycle " << k;
  }
  EXPECT_LT((with_fast.status().force_ws - without_fast.status().force_ws).norm(), 1e-12);
  model::RobotData data(lwr_model());
  model::forward_kinematics(lwr_model(), data, q);
  Jacobian J_s;
  model::frame_jacobian(lwr_model(), data, lwr_model().frame_id("ft_sensor"), J_s);
  const Matrix3 R_b_s = model::frame_pose(lwr_model(), data, lwr_model().frame_id("ft_sensor")).linear();
  Wrench difference_b;
  difference_b.head<3>() = R_b_s * (fast_s - filtered_s).head<3>();
  difference_b.tail<3>() = R_b_s * (fast_s - filtered_s).tail<3>();
  const JointVector expected_Nm = -(J_s.transpose() * difference_b);
  const JointVector measured_Nm = with_fast.status().disturbance_Nm - without_fast.status().disturbance_Nm;
  EXPECT_GT(expected_Nm.norm(), 0.1);
  EXPECT_LT((measured_Nm - expected_Nm).norm(), 1e-6) << measured_Nm.transpose() << "\n" << expected_Nm.transpose();
}

}  // namespace
}  // namespace hfpc::control
