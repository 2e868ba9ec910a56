// SPDX-License-Identifier: Apache-2.0
#pragma once
// The simulated LWR4+ behind an FRI-like torque interface (KUKA FRI 1.0, report section 6.1): joint impedance
// mode with K = 0, D = 0, so the robot applies tau_FRI plus its own gravity compensation of the arm and of the
// configured load data (what the KRC believes: WorldConfig::plant.inertials_urdf_path, or the controller's URDF),
// clipped at the joint torque limits. One control cycle = a fixed number of physics steps; the F/T sensor model
// runs at the physics rate. With plant.profile realistic (docs/sim.md) the command of cycle k acts from cycle
// k + command_delay_cycles (lost datagrams keep the last one), the applied torque lags it through the joint-torque
// loop, residual joint friction with stiction opposes the motion, the plant's inertials and true hand differ
// from the KRC's, time stamps jitter, and q and tau are measured with quantisation, noise and offset.
#include <array>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "model/collision_geometry.hpp"
#include "model/kinematics.hpp"
#include "model/robot_io.hpp"
#include "model/table_frame.hpp"
#include "sim/fault_injection.hpp"
#include "sim/ft_sensor_model.hpp"
#include "sim/world_config.hpp"

struct mjModel_;
struct mjData_;
struct mjContact_;

namespace hfpc::sim {

/// For evaluation only: never feed this to a controller. Poses, contacts and the sensor reading are those MuJoCo
/// evaluated at the start of the last physics step (like the sensor sample); q and qd are the current state.
struct GroundTruth {
  double time_s = 0.0;
  JointVector q_rad = JointVector::Zero();
  JointVector qd_rad_s = JointVector::Zero();
  /// What the environment exerts on the hand (and pad), all contacts summed, axes {ws}, reference point E.
  Wrench contact_wrench_ws_at_palm = Wrench::Zero();
  /// The same wrench in {s} axes about S (what the sensing layer should recover).
  Wrench contact_wrench_s = Wrench::Zero();
  /// Noise-free sensor reading: what the hand exerts on the sensor, at S in {s} (ft_raw_s without noise/offset).
  Wrench ft_true_s = Wrench::Zero();
  int hand_contact_count = 0;
  /// Object pose in {ws} (identity when there is no object); for the button: the head.
  Pose T_ws_object = Pose::Identity();
  double button_travel_m = 0.0;    ///< how far the button head is pressed in (>= 0)
  double pad_compression_m = 0.0;  ///< how far the palm pad is pressed in (>= 0)
  /// Smallest distance from a link (model::LinkCapsule::measured()) to the table top, the object or
  /// the button housing, from MuJoCo's collision detection; kLinkClearanceRange_m when nothing is that close.
  double min_link_clearance_m = 0.0;
  /// The same per capsule of WorldConfig::link_capsules (the hand, unmeasured, stays at the range).
  std::array<double, model::kNumLinkCapsules> link_clearance_m{};
  /// Index into WorldConfig::link_capsules of the link at min_link_clearance_m, -1 when none in range.
  int closest_link = -1;
  /// Touching contacts (in the constraint solver) between a link and the table, the object or the housing.
  int link_contact_count = 0;
};

class SimulatedRobot {
 public:
  /// Validates the config (std::invalid_argument), builds and loads the world (std::runtime_error on failure).
  explicit SimulatedRobot(const WorldConfig& config);
  ~SimulatedRobot();
  SimulatedRobot(const SimulatedRobot&) = delete;
  SimulatedRobot& operator=(const SimulatedRobot&) = delete;

  /// Back to t = 0 at rest at q0 (objects at their initial poses, sensor reseeded, command zero, no offset).
  /// Throws std::invalid_argument when q0 is outside the joint limits or not finite.
  void reset(const JointVector& q0);
  /// What the robot sends this cycle, with the configured faults (WorldConfig::faults) applied. Allocation-free.
  RobotMeasurement measure() const;
  /// The torque to add during the next cycle (held constant over it, like FRI). With a skipped-cycle fault the
  /// robot ignores it and keeps the previous one. Allocation-free.
  void command(const RobotCommand& cmd);
  /// Advance the physics by one control cycle. Allocation-free.
  void step_cycle();
  /// The sensor's bias (software offset) command: the present reading becomes zero (report section 4.2).
  void ft_bias();
  const Wrench& ft_offset() const { return ft_.offset(); }

  GroundTruth ground_truth() const;
  /// Suspend the injected faults (e.g. during a calibration run on this robot) until start_faults_at().
  void suspend_faults() { faults_.suspend(); }
  /// (Re)activate them with their clock at t_origin_s (robot time): the timed faults (dropout start, drift ramp,
  /// slip time) count from there. reset() restores the default: active from t = 0.
  void start_faults_at(double t_origin_s) { faults_.start_at(t_origin_s); }
  /// What the injected faults did (evaluation and logging only).
  const FaultEvents& fault_events() const { return faults_.events(); }
  /// The added torque tau_FRI the robot acted on during the last cycle (after the command delay; after a skipped
  /// cycle or a lost datagram: the previous command).
  const JointVector& applied_command_Nm() const { return tau_add_Nm_; }
  /// The joint torque the robot applied in the last physics step (tau_FRI + its gravity model, clipped, lagged),
  /// before friction; what the noise-free joint torque sensors would read.
  const JointVector& applied_joint_torque_Nm() const { return tau_applied_Nm_; }
  /// The KRC's own model (its gravity compensation): the plant's inertials and the load data.
  const model::RobotModel& krc_model() const { return krc_model_; }
  /// Only the true joint velocities (cheap part of the ground truth; evaluation and test damping only).
  JointVector true_joint_velocities_rad_s() const;

  const WorldConfig& config() const { return config_; }
  /// What the controller and the KRC believe (the URDF).
  const model::RobotModel& believed_model() const { return model_; }
  const model::TableFrame& table_frame() const { return table_; }
  const mjModel_* mj_model() const { return m_; }
  mjData_* mj_data() const { return d_; }
  /// Standard deviation of the filtered F/T noise per channel.
  Wrench ft_filtered_noise_sigma() const { return ft_.filtered_noise_sigma(); }
  /// The F/T samples the sensor delivered during the last step_cycle() (its stream at world.sensor.sample_rate_Hz,
  /// what a Net F/T box sends), oldest first, each as the sensor delivered it (injected faults aside); the last one is
  /// the reading of the present measurement. Empty before the first step and after reset().
  std::span<const Wrench> ft_samples_last_cycle() const { return ft_samples_; }
  /// The sensor's sample counter: samples delivered since reset().
  std::uint64_t ft_deliveries() const { return ft_.deliveries(); }
  /// MuJoCo dof index of arm joint i.
  int arm_dof(int joint) const { return arm_dof_[static_cast<std::size_t>(joint)]; }
  /// Whether the world has the SoftHand's fingers (WorldConfig::softhand_path), and its motor's reference after
  /// the rate limit (closure 0..1).
  bool has_softhand() const { return hand_motor_ >= 0; }
  double hand_closure_reference() const { return hand_closure_ref_; }
  /// The hand's tendon length at full closure of the free hand (the closure's unit), rad.
  double hand_closed_tendon_length() const { return hand_closed_length_; }

 private:
  void physics_step();
  void set_slip_friction(bool slipped);
  Wrench true_ft_reading_s() const;
  bool on_joint_limit() const;
  void init_link_clearance_geoms();
  void link_clearance(GroundTruth& gt) const;

  void update_friction();

  WorldConfig config_;
  model::RobotModel model_;
  model::RobotModel krc_model_;
  model::RobotData krc_data_;
  model::TableFrame table_;
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  FtSensorModel ft_;
  FaultInjector faults_;
  /// Geoms whose sliding friction the slip fault changes (object and table top) and their configured values.
  std::vector<int> slip_geoms_;
  std::vector<double> slip_geom_friction_;
  int substeps_ = 1;
  std::vector<Wrench> ft_samples_;          ///< reserved for one sample per physics step of a cycle
  std::size_t ft_samples_before_bias_ = 0;  ///< of ft_samples_: taken before a bias command in this cycle
  std::uint64_t ft_deliveries_seen_ = 0;
  std::array<int, kNumJoints> arm_qpos_{};
  std::array<int, kNumJoints> arm_dof_{};
  int force_adr_ = -1, torque_adr_ = -1;
  int hand_body_ = -1, pad_body_ = -1, object_body_ = -1;
  int palm_site_ = -1, ft_site_ = -1;
  /// Per MuJoCo geom: index of the link capsule counted in the clearance, or -1; and whether it is an obstacle
  /// (table top, object, button housing). The pairs the clearance measures, and the narrow phase's output buffer.
  std::vector<int> geom_link_capsule_;
  std::vector<char> geom_is_obstacle_;
  /// A capsule-obstacle pair in MuJoCo's narrow-phase order (geom1's type <= geom2's) and the capsule's index.
  struct ClearancePair {
    int geom1, geom2, link;
  };
  std::vector<ClearancePair> clearance_pairs_;
  mutable std::vector<mjContact_> clearance_contacts_;  ///< mjMAXCONPAIR, sized at construction
  int pad_qpos_ = -1, button_qpos_ = -1;
  /// Per MuJoCo body: part of the hand past the sensor (hand body, pad, fingers).
  std::vector<char> body_is_hand_;
  int hand_motor_ = -1, hand_tendon_ = -1;
  double hand_closed_length_ = 1.0;
  double hand_closure_step_ = 0.0;  ///< rate limit per physics step
  double hand_actuator_reduction_ = 1.0;
  double hand_closure_cmd_ = 0.0, hand_closure_pending_ = 0.0, hand_closure_ref_ = 0.0;
  std::uint64_t cycle_ = 0;
  JointVector tau_add_Nm_ = JointVector::Zero();
  JointVector tau_add_pending_Nm_ = JointVector::Zero();
  JointVector tau_applied_Nm_ = JointVector::Zero();
  /// Commands as they arrived, newest at command_head_ (FRI transport delay).
  std::array<JointVector, PlantConfig::kMaxCommandDelayCycles + 1> arrived_commands_{};
  int command_head_ = 0;
  JointVector last_arrived_Nm_ = JointVector::Zero();
  std::mt19937_64 plant_rng_;
  std::normal_distribution<double> plant_normal_{0.0, 1.0};
  double time_stamp_jitter_s_ = 0.0;
  JointVector tau_msr_noise_Nm_ = JointVector::Zero();
  JointVector tau_msr_offset_Nm_ = JointVector::Zero();
  bool has_friction_ = false;
  double torque_lag_factor_ = 1.0;  ///< 1 - exp(-h / T): share of the gap the torque loop closes per step
  bool saturated_ = false;
  bool limit_hit_ = false;
};

}  // namespace hfpc::sim
