// SPDX-License-Identifier: Apache-2.0
#include "app/scenario.hpp"

#include <stdexcept>

#include "app/arm_file.hpp"
#include "app/scenario_checks.hpp"
#include "app/scenario_params.hpp"
#include "app/scenario_task.hpp"
#include "io/config.hpp"

namespace hfpc::app {
namespace {

// Every bound, unit and message comes from the declaration of the key (scenario_params.cpp).
using Section = DeclaredReader;

template <int N>
Eigen::Matrix<double, N, 1> vec(const Section& r, std::string_view key) {
  const std::vector<double> values = r.numbers(key);
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = values[static_cast<std::size_t>(i)];
  return v;
}

sim::TablePose read_table_pose(const Section& r) {
  sim::TablePose pose;
  pose.x_ws_m = r.number("x_ws_m");
  pose.y_ws_m = r.number("y_ws_m");
  pose.yaw_rad = r.number("yaw_rad");
  return pose;
}

void read_object(const Section& w, sim::WorldConfig& world) {
  const std::string type = w.section("object").choice("type");
  world.object = sim::object_kind_from_string(type);
  const Section object = w.section("object", "world.object.type: " + type);
  switch (world.object) {
    case sim::ObjectKind::button: {
      sim::ButtonConfig& b = world.button;
      b.pose = read_table_pose(object);
      b.spring_stiffness_N_m = object.number("spring_stiffness_N_m");
      b.spring_preload_N = object.number("spring_preload_N");
      b.travel_m = object.number("travel_m");
      b.friction = object.number("friction");
      break;
    }
    case sim::ObjectKind::banana: {
      sim::BananaConfig& b = world.banana;
      b.pose = read_table_pose(object);
      b.mass_kg = object.number("mass_kg");
      b.length_m = object.number("length_m");
      b.radius_m = object.number("radius_m");
      b.friction = object.number("friction");
      break;
    }
    case sim::ObjectKind::ruler: {
      sim::RulerConfig& r = world.ruler;
      r.pose = read_table_pose(object);
      r.mass_kg = object.number("mass_kg");
      r.length_m = object.number("length_m");
      r.width_m = object.number("width_m");
      r.thickness_m = object.number("thickness_m");
      r.friction = object.number("friction");
      break;
    }
    case sim::ObjectKind::none:
      break;
  }
}

void read_plant(const Section& plant, sim::PlantConfig& p) {
  p.profile = sim::plant_profile_from_string(plant.choice("profile"));
  p.inertials_urdf_path = plant.choice("inertials");  // resolved from the arm file in apply_arm()
  p.joint_coulomb_Nm = vec<kNumJoints>(plant, "joint_coulomb_Nm");
  p.joint_viscous_Nms_per_rad = vec<kNumJoints>(plant, "joint_viscous_Nms_per_rad");
  p.joint_friction_scale = plant.number("joint_friction_scale");
  p.stiction_factor = plant.number("stiction_factor");
  p.stiction_velocity_rad_s = plant.number("stiction_velocity_rad_s");
  p.krc_payload_error_kg = plant.number("krc_payload_error_kg");
  p.command_delay_cycles = plant.integer("command_delay_cycles");
  p.torque_time_constant_s = plant.number("torque_time_constant_s");
  p.timestamp_jitter_s = plant.number("timestamp_jitter_s");
  p.lost_datagram_probability = plant.number("lost_datagram_probability");
  p.joint_position_resolution_rad = plant.number("joint_position_resolution_rad");
  p.joint_torque_noise_sigma_Nm = plant.number("joint_torque_noise_sigma_Nm");
  p.joint_torque_offset_Nm = plant.number("joint_torque_offset_Nm");
}

void read_faults(const Section& faults, sim::FaultConfig& f) {
  f.ft_dropout_start_s = faults.number("ft_dropout_start_s");
  f.ft_dropout_duration_s = faults.number("ft_dropout_duration_s");
  f.ft_dropout_mode = sim::ft_dropout_mode_from_string(faults.choice("ft_dropout_mode"));
  f.ft_spike_rate_Hz = faults.number("ft_spike_rate_Hz");
  f.ft_spike_force_N = faults.number("ft_spike_force_N");
  f.ft_drift_ramp_N = vec<3>(faults, "ft_drift_ramp_N");
  f.ft_drift_ramp_duration_s = faults.number("ft_drift_ramp_duration_s");
  f.encoder_glitch_rate_Hz = faults.number("encoder_glitch_rate_Hz");
  f.encoder_glitch_rad = faults.number("encoder_glitch_rad");
  f.skip_cycle_probability = faults.number("skip_cycle_probability");
  f.timestamp_jitter_s = faults.number("timestamp_jitter_s");
  f.slip_time_s = faults.number("slip_time_s");
  f.slip_friction = faults.number("slip_friction");
}

void read_world(const Section& w, sim::WorldConfig& world) {
  world.physics_timestep_s = w.number("physics_timestep_s");
  world.seed = static_cast<std::uint64_t>(w.integer("seed"));

  const Section contact = w.section("contact");
  world.contact_timeconst_s = contact.number("timeconst_s");
  world.contact_dampratio = contact.number("dampratio");
  world.contact_solimp_dmin = contact.number("solimp_dmin");
  world.contact_solimp_dmax = contact.number("solimp_dmax");

  const Section table = w.section("table");
  world.table.height_offset_m = table.number("height_offset_m");
  world.table.edge_x_ws_m = table.number("edge_x_ws_m");
  world.table.friction = table.number("friction");

  const Section pad = w.section("hand");
  world.pad.stiffness_N_m = pad.number("pad_stiffness_N_m");
  world.pad.damping_N_s_m = pad.number("pad_damping_N_s_m");
  world.pad.mass_kg = pad.number("pad_mass_kg");
  world.pad.friction = pad.number("friction");
  world.softhand_path = pad.choice("model") == "softhand" ? "softhand.xml" : "";

  read_object(w, world);

  const Section sensor = w.section("sensor");
  world.ft.force_noise_sigma_N = vec<3>(sensor, "force_noise_sigma_N");
  world.ft.torque_noise_sigma_Nm = vec<3>(sensor, "torque_noise_sigma_Nm");
  world.ft.filter_cutoff_Hz = sensor.number("filter_cutoff_Hz");
  world.ft.quantise = sensor.boolean("quantise");
  world.ft.force_drift_N_per_sqrt_s = sensor.number("force_drift_N_per_sqrt_s");
  world.ft.sample_rate_Hz = sensor.number("sample_rate_Hz");
  world.ft.latency_s = sensor.number("latency_s");

  read_plant(w.section("plant"), world.plant);
  read_faults(w.section("faults"), world.faults);

  const Section mismatch = w.section("mismatch");
  world.mismatch.link_mass_scale = mismatch.number("link_mass_scale");
  world.mismatch.payload_mass_kg = mismatch.number("payload_mass_kg");
  world.mismatch.payload_com_s_m = vec<3>(mismatch, "payload_com_s_m");

  world.link_geometry = w.boolean("link_geometry");
  world.self_collision = w.boolean("self_collision");
}

control::HybridGains read_gains(const Section& c, const control::HybridGains& defaults) {
  control::HybridGains g = defaults;
  g.stiffness = vec<6>(c, "stiffness");
  g.damping = vec<6>(c, "damping");
  return g;
}

void read_controller(const Section& c, task::ContactTaskConfig& task) {
  control::HybridControllerConfig& h = task.hybrid;
  h.gains = read_gains(c.section("impedance"), h.gains);
  const Section force = c.section("force");
  h.gains.force_gain = Vector6::Constant(force.number("K_f"));
  h.gains.force_damping = Vector6::Constant(force.number("B_f"));
  h.gains.force_integral_gain = Vector6::Constant(force.number("K_i"));
  h.force_integral_limit_m_s2 = force.number("integral_limit_m_s2");
  h.stiffness_scheduling = force.boolean("stiffness_scheduling");
  h.design_stiffness_N_m = force.number("design_stiffness_N_m");
  h.oscillation_force_damping_per_s = force.number("oscillation_B_f");
  h.oscillation_monitor.threshold_N = force.number("oscillation_threshold_N");
  const Section report = c.section("report");
  task.report_force_gain = report.number("K_f");
  task.report_force_damping = report.number("B_f");
  const bool feedback_xy = c.boolean("force_feedback_xy");
  h.position_force_feedback = {feedback_xy, feedback_xy, false, false, false, false};
  const Section null_space = c.section("null_space");
  h.null_space = control::null_space_task_from_string(null_space.choice("kind"));
  const Section im = null_space.section("elbow_height_roll");
  h.gains.internal_motion.k_p_z = im.number("k_p_z");
  h.gains.internal_motion.k_p_att = im.number("k_p_att");
  h.gains.internal_motion.k_d = im.number("k_d");
  const Section posture = null_space.section("joint_posture");
  h.gains.joint_posture.K_q_Nm_per_rad = posture.number("K_q");
  h.gains.joint_posture.D_q_Nms_per_rad = posture.number("D_q");
  h.velocity_smoothing_time_constant_s = c.number("velocity_smoothing_time_constant_s");
  task.velocity_smoothing_time_constant_s = h.velocity_smoothing_time_constant_s;
  task.approach.velocity_smoothing_time_constant_s = h.velocity_smoothing_time_constant_s;
  h.min_abs_sin_theta = c.number("min_abs_sin_theta");
  task.ft_filter_cutoff_Hz = c.number("ft_filter_cutoff_Hz");
  const Section observer = c.section("disturbance_observer");
  h.observer_gain_per_s = observer.number("K_o");
  h.compensation_limit_Nm = observer.number("limit_Nm");
  h.observer_command_delay_cycles = observer.integer("command_delay_cycles");
  h.compensated_joints.fill(false);
  for (const int joint : observer.integers("joints")) h.compensated_joints[static_cast<std::size_t>(joint - 1)] = true;
  const Section approach = c.section("approach");
  task.approach.k_p = approach.number("k_p");
  task.approach.k_d = approach.number("k_d");
  const Section baseline = c.section("position_baseline");
  task.baseline_gains = read_gains(baseline, h.gains);
  task.baseline_hand_stiffness_N_m = baseline.number("hand_stiffness_N_m");
}

void read_supervisor(const Section& r, task::SupervisorConfig& sup) {
  sup.contact_force_factor = r.number("contact_force_factor");
  sup.contact_force_floor_N = r.number("contact_force_floor_N");
  sup.torque_limit_fraction = r.number("torque_limit_fraction");
  sup.joint_position_margin_rad = r.number("joint_position_margin_rad");
  sup.velocity_limit_fraction = r.number("velocity_limit_fraction");
  sup.workspace_min_ws_m = vec<3>(r, "workspace_min_ws_m");
  sup.workspace_max_ws_m = vec<3>(r, "workspace_max_ws_m");
  sup.ft_stale_s = r.number("ft_stale_s");
  sup.watchdog_factor = r.number("watchdog_factor");
  sup.ft_spike_force_N = r.number("ft_spike_force_N");
  sup.q_glitch_rad = r.number("q_glitch_rad");
  sup.link_clearance_min_m = r.number("link_clearance_min_m");
}

void read_calibration(const Section& calibration, Scenario& s) {
  s.calibration_file = calibration.string("file");
  s.calibration_pose_set = sensing::calibration_pose_set_from_string(calibration.choice("pose_set"));
  s.calibration_pose_count = calibration.integer("poses");
  s.calibration.samples_per_pose = calibration.integer("samples_per_pose");
  s.calibration.joint_speed_fraction = calibration.number("joint_speed_fraction");
  s.calibration.settle_speed_rad_s = calibration.number("settle_speed_rad_s");
  s.calibration.settle_hold_s = calibration.number("settle_hold_s");
  s.calibration.settle_max_s = calibration.number("settle_max_s");
}

// The arm's fields (model::ArmDescription) in the configurations of every layer.
void apply_arm_to_scenario(Scenario& s) {
  const model::ArmDescription& arm = s.arm;
  // world.plant.inertials: identified takes the arm's plant_urdf, urdf the controller's own.
  const bool identified = s.world.plant.inertials_urdf_path == "identified";
  app::apply_arm(arm, s.world);
  if (!identified) s.world.plant.inertials_urdf_path.clear();
  s.initial_q_rad = arm.start_q_rad;
  s.ik_seed_q_rad = arm.ik_seed_q_rad;
  control::HybridControllerConfig& h = s.task.hybrid;
  h.sensor_frame = arm.frames.sensor;
  h.palm_frame = arm.frames.contact;
  h.link4_frame = arm.frames.elbow_height;
  h.link5_frame = arm.frames.elbow_attitude;
  h.max_torque_rate_Nm_per_s = arm.torque_rate_limit_Nm_per_s;
  s.task.approach.palm_frame = arm.frames.contact;
  s.task.approach.max_torque_rate_Nm_per_s = arm.torque_rate_limit_Nm_per_s;
  app::apply_arm(arm, s.calibration);
  s.supervisor.link_capsules = arm.link_capsules;
}

// The values that follow from others.
void derive(Scenario& s) {
  s.task.approach.p_ws_b_m = s.world.table.p_ws_b_m;
  s.task.hybrid.p_ws_b_m = s.world.table.p_ws_b_m;
  // The supervisor's believed table: the layout without the true-height mismatch.
  const sim::TableConfig& t = s.world.table;
  s.supervisor.table_b_m.min_m =
      Vector3(t.p_ws_b_m.x() + t.edge_x_ws_m, t.p_ws_b_m.y() - 0.5 * t.width_y_m, t.p_ws_b_m.z() - t.thickness_m);
  s.supervisor.table_b_m.max_m = Vector3(t.robot_side_x_b_m, t.p_ws_b_m.y() + 0.5 * t.width_y_m, t.p_ws_b_m.z());
  s.task.hybrid.stiffness_estimator.sample_rate_Hz = 1.0 / s.world.control_period_s;
  s.task.control_period_s = s.world.control_period_s;
  s.task.hybrid.stiffness_estimator.prior_N_m = s.task.hybrid.design_stiffness_N_m;
}

/// The arm file named by the scenario's `robot` key, which must be the one the caller's model describes.
model::ArmDescription read_scenario_arm(const Section& root, const model::RobotModel& model) {
  const io::ConfigReader robot = root.reader().at("robot");
  const std::filesystem::path path = resolve_arm_path(root.string("robot"));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) robot.fail("no arm file " + path.string());
  LoadedArm loaded = load_arm_file(path);
  if (loaded.model.joint_names() != model.joint_names() || loaded.model.body_names() != model.body_names())
    robot.fail("the robot model given to load_scenario is not this arm's (" + loaded.model.source() +
               "): load it with load_scenario_arm()");
  return std::move(loaded.arm);
}

}  // namespace

task::CalibrationTaskConfig planned_calibration(const Scenario& scenario, const model::RobotModel& model) {
  task::CalibrationTaskConfig config = scenario.calibration;
  config.poses_rad =
      task::plan_calibration_poses(model, config, scenario.calibration_pose_set, scenario.calibration_pose_count);
  return config;
}

Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                       const model::RobotModel& model) {
  io::ConfigDocument doc = io::load_config_file(file);
  io::apply_overrides(doc, overrides);
  const io::ConfigReader root_reader(doc);
  const Section root(root_reader);
  Scenario s;
  s.file = file;
  s.name = root.string("name");
  s.arm = read_scenario_arm(root, model);
  s.max_duration_s = root.number("max_duration_s");
  read_calibration(root.section("calibration"), s);
  read_world(root.section("world"), s.world);
  read_task(root.section("task"), s.task, s.task_step_keys);
  read_controller(root.section("controller"), s.task);
  read_supervisor(root.section("supervisor"), s.supervisor);
  const Section success = root.section("success");
  s.success.force_error_max_N = success.number("force_error_max_N");
  s.success.force_error_rms_max_N = success.number("force_error_rms_max_N");
  s.success.overhang_min_m = success.optional_number("overhang_min_m");
  s.success.displacement_min_m = success.optional_number("displacement_min_m");
  s.success.button_travel_min_m = success.optional_number("button_travel_min_m");
  root_reader.finish();

  apply_arm_to_scenario(s);
  check_scenario_across_keys(root_reader, s);
  derive(s);
  // The library structs' own invariants. Every one that a file can break is checked above at its key, so these
  // only fire on a defect of the declaration; the message then names the section and the C++ field.
  const auto backstop = [&](const char* section, const auto& validate) {
    try {
      validate();
    } catch (const std::invalid_argument& e) {
      root_reader.at(section).fail(std::string("internal check (not covered by the declaration): ") + e.what());
    }
  };
  backstop("world", [&] { s.world.validate(); });
  backstop("task", [&] { s.task.validate(); });
  backstop("supervisor", [&] { s.supervisor.validate(); });
  return s;
}

}  // namespace hfpc::app
