// SPDX-License-Identifier: Apache-2.0
#include "support/kdl_cycle_terms.hpp"

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "model/robot_model.hpp"

namespace hfpc::test {

using model::CycleFrames;
using model::CycleTerms;
using model::CycleTermsSource;
using model::FrameId;
using model::ModelError;
using model::RobotModel;

struct KdlCycleTerms::Solvers {
  Solvers(const RobotModel& model, const KDL::Chain& chain)
      : fk(chain),
        jacobian(chain),
        jdot(chain),
        dynamics(chain, KDL::Vector(model.gravity_b().x(), model.gravity_b().y(), model.gravity_b().z())),
        q(kNumJoints),
        jacobian_out(kNumJoints),
        mass_matrix(kNumJoints),
        coriolis(kNumJoints) {
    jdot.setRepresentation(KDL::ChainJntToJacDotSolver::HYBRID);  // base axes, referred to the frame's origin
  }
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jacobian;
  KDL::ChainJntToJacDotSolver jdot;
  KDL::ChainDynParam dynamics;
  KDL::JntArrayVel q;
  KDL::Jacobian jacobian_out;
  KDL::JntSpaceInertiaMatrix mass_matrix;
  KDL::JntArray coriolis;
};

namespace {

int segments_to(const RobotModel& model, const KDL::Chain& chain, FrameId frame) {
  const std::string& name = model.frame(frame).name;
  for (unsigned s = 0; s < chain.getNrOfSegments(); ++s)
    if (chain.getSegment(s).getName() == name) return static_cast<int>(s) + 1;
  throw ModelError("KdlCycleTerms: frame '" + name + "' is not a segment of the KDL chain of " + model.source());
}

Pose to_pose(const KDL::Frame& F) {
  Pose T = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = F.M(r, c);
    T.translation()(r) = F.p(r);
  }
  return T;
}

Vector6 to_vector(const KDL::Twist& t) {
  return (Vector6() << t.vel.x(), t.vel.y(), t.vel.z(), t.rot.x(), t.rot.y(), t.rot.z()).finished();
}

void compute_thunk(void* context, const JointVector& q, const JointVector& qd, CycleTerms& out) {
  static_cast<KdlCycleTerms*>(context)->compute(q, qd, out);
}

}  // namespace

KdlCycleTerms::KdlCycleTerms(const RobotModel& model, const KDL::Chain& chain, const CycleFrames& frames)
    : solvers_(std::make_unique<Solvers>(model, chain)),
      segments_{segments_to(model, chain, frames.sensor), segments_to(model, chain, frames.palm),
                segments_to(model, chain, frames.link4), segments_to(model, chain, frames.link5)} {}

KdlCycleTerms::~KdlCycleTerms() = default;

void KdlCycleTerms::compute(const JointVector& q, const JointVector& qd, CycleTerms& out) {
  Solvers& s = *solvers_;
  s.q.q.data = q;
  s.q.qdot.data = qd;
  Pose* poses[4] = {&out.T_b_s, &out.T_b_ee, &out.T_b_l4, &out.T_b_l5};
  Jacobian* jacobians[4] = {&out.J_s, &out.J_ee, &out.J_l4, &out.J_l5};
  for (std::size_t f = 0; f < 4; ++f) {
    KDL::Frame F;
    s.fk.JntToCart(s.q.q, F, segments_[f]);
    *poses[f] = to_pose(F);
    s.jacobian.JntToJac(s.q.q, s.jacobian_out, segments_[f]);
    *jacobians[f] = s.jacobian_out.data;
  }
  KDL::Twist jdot_qd;
  s.jdot.JntToJacDot(s.q, jdot_qd, segments_[1]);
  out.jdot_qd_ee = to_vector(jdot_qd);
  s.jdot.JntToJacDot(s.q, jdot_qd, segments_[0]);
  out.jdot_qd_s = to_vector(jdot_qd);
  s.dynamics.JntToMass(s.q.q, s.mass_matrix);
  out.mass_matrix = s.mass_matrix.data;
  s.dynamics.JntToCoriolis(s.q.q, s.q.qdot, s.coriolis);
  out.coriolis = s.coriolis.data;
}

CycleTermsSource KdlCycleTerms::source() { return {&compute_thunk, this}; }

}  // namespace hfpc::test
