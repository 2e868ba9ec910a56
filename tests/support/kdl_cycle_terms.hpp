// SPDX-License-Identifier: Apache-2.0
#pragma once
// The cycle terms of report eq. 18 (model/kinematics.hpp, CycleTerms) through a second library: KDL 1.5's solvers
// on the robot's KDL chain (support/kdl_chain.hpp, read from the URDF apart from model::RobotModel). It is the
// independent route of the whole control cycle (tests/control compare a controller fed by it with one fed by this
// library's recursions) and the side-by-side route of bench/control. Not for the real-time loop: KDL's solvers are
// slower and not checked to be allocation-free.
#include <array>
#include <memory>

#include <kdl/chain.hpp>

#include "model/kinematics.hpp"

namespace hfpc::test {

class KdlCycleTerms {
 public:
  /// Solvers on `chain` (model's robot), the frames looked up by name among its segments; throws
  /// model::ModelError when a frame is not the tip of a segment of the chain.
  KdlCycleTerms(const model::RobotModel& model, const KDL::Chain& chain, const model::CycleFrames& frames);
  ~KdlCycleTerms();
  KdlCycleTerms(const KdlCycleTerms&) = delete;
  KdlCycleTerms& operator=(const KdlCycleTerms&) = delete;

  /// What compute_cycle_terms gives, from KDL: FK and Jacobians of S, E, link 4 and link 5, Jdot qd of E and S,
  /// B(q) and C(q, qd) qd (all base axes, Jacobians referred to each frame's origin).
  void compute(const JointVector& q, const JointVector& qd, model::CycleTerms& out);
  /// This route as a controller's source of cycle terms (valid while this object lives).
  model::CycleTermsSource source();

 private:
  struct Solvers;
  std::unique_ptr<Solvers> solvers_;
  std::array<int, 4> segments_{};  ///< KDL segment counts up to S, E, link 4, link 5
};

}  // namespace hfpc::test
