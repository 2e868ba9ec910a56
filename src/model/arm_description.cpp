// SPDX-License-Identifier: Apache-2.0
#include "model/arm_description.hpp"

#include <cmath>
#include <sstream>

namespace hfpc::model {
namespace {

void require_frame(const RobotModel& model, const std::string& field, const std::string& name) {
  if (name.empty() || !model.has_frame(name))
    throw ModelError(field + ": no frame '" + name + "' in " + model.source() + " between the base and the tip");
}

void require_within_limits(const RobotModel& model, const std::string& field, const JointVector& q_rad) {
  const JointLimits& lim = model.limits();
  for (int i = 0; i < kNumJoints; ++i) {
    if (std::isfinite(q_rad[i]) && q_rad[i] >= lim.position_min_rad[i] && q_rad[i] <= lim.position_max_rad[i]) continue;
    std::ostringstream os;
    os << field << "[" << i << "]: " << q_rad[i] << " rad is outside joint " << i + 1 << "'s limits ["
       << lim.position_min_rad[i] << ", " << lim.position_max_rad[i] << "] rad of " << model.source();
    throw ModelError(os.str());
  }
}

}  // namespace

void ArmDescription::check_against(const RobotModel& model) const {
  require_frame(model, "frames.sensor", frames.sensor);
  require_frame(model, "frames.contact", frames.contact);
  require_frame(model, "frames.elbow_height", frames.elbow_height);
  require_frame(model, "frames.elbow_attitude", frames.elbow_attitude);
  require_within_limits(model, "home_q_rad", home_q_rad);
  require_within_limits(model, "start_q_rad", start_q_rad);
  require_within_limits(model, "ik_seed_q_rad", ik_seed_q_rad);
  require_within_limits(model, "calibration.home_q_rad", calibration.home_q_rad);
  require_within_limits(model, "calibration.centre_rad", calibration.centre_rad);
  for (std::size_t k = 0; k < link_capsules.size(); ++k)
    if (link_capsules[k].present())
      require_frame(model, "link_capsules[" + std::to_string(k) + "].link", link_capsules[k].link);
}

}  // namespace hfpc::model
