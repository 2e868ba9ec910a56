// SPDX-License-Identifier: Apache-2.0
#include "app/tare.hpp"

#include "app/control_loop.hpp"
#include "sensing/calibration.hpp"

namespace hfpc::app {

namespace {

/// Holds the start configuration (whatever the robot's gravity model) and averages the raw F/T readings measured
/// after each of kTareSamples cycles.
class TareCycle final : public CycleHandler {
 public:
  TareCycle(const model::RobotModel& model, const control::ApproachControllerConfig& approach,
            const RobotInterface& robot) {
    hold_.configure(model, approach);
    hold_.activate(robot.measure(), robot.applied_command_Nm());
  }
  std::optional<RobotCommand> update(const CycleContext& cycle) override {
    if (cycle.index > 0) mean_reading_ += cycle.measurement.ft_raw_s / kTareSamples;
    if (cycle.index == static_cast<std::uint64_t>(kTareSamples)) return std::nullopt;
    return hold_.update(cycle.measurement.time_s, cycle.dt_s, cycle.measurement);
  }
  const Wrench& mean_reading() const { return mean_reading_; }

 private:
  control::ApproachController hold_;
  Wrench mean_reading_ = Wrench::Zero();
};

}  // namespace

sensing::PayloadParameters tare_payload_offsets(RobotInterface& robot, const model::RobotModel& model,
                                                const control::ApproachControllerConfig& approach,
                                                const std::string& sensor_frame, sensing::PayloadParameters payload) {
  payload.force_offset_N.setZero();
  payload.torque_offset_Nm.setZero();
  TareCycle tare(model, approach, robot);
  run_control_loop(robot, tare);
  model::RobotData data(model);
  const Vector3 g_s = sensing::gravity_in_frame(model, data, model.frame_id(sensor_frame), robot.measure().q_msr_rad);
  const Wrench offsets = tare.mean_reading() - sensing::predict_static_reading(payload, g_s);
  payload.force_offset_N = offsets.head<3>();
  payload.torque_offset_Nm = offsets.tail<3>();
  return payload;
}

}  // namespace hfpc::app
