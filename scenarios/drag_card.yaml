# SPDX-License-Identifier: Apache-2.0
# The report's motivating case (introduction): a credit card, too thin for the hand to grasp from the table. Press
# it at 2 N, drag it 7.8 cm towards the edge until 3.6 cm stick out (past 4.3 cm, half its length, it falls), then
# grasp it there, lift it 10 cm, hold it 3 s and put it back (issue 12). The table's edge is 15 cm nearer the
# robot than drag_ruler's: at the ruler's edge the wrist nears its singularity in this drag. The palm goes 1 cm past
# the edge for the grasp, so that every finger's sweep clears the table's side face, and the hand closes to 0.8,
# just past where the fingers meet the card's underside (docs/task.md "The card's grasp pose").
# `--set task.drag.displacement_ws_m=[0,0]` is the run without the drag: the grasp fails (README).
# Every key is required; override any of them with `hfpc run ... --set KEY=VALUE` (dotted path).
# Frames: {b} robot base, {ws} table frame (origin on the believed table top at p_ws = (-0.7, 0, 0.075) m in {b}).
# Forces are magnitudes pressed onto the surface: positive pushes down.
name: drag_card
robot: arms/lwr4plus.yaml        # the arm file: URDF, frames, control period, start pose (docs/config.md)
max_duration_s: 60.0              # safety stop after this long in the task (s)

calibration:
  file: ""                        # calibration.yaml from `hfpc calibrate`; "" calibrates first (report 4.3)
  pose_set: optimal               # optimal: D-optimal poses for information | report60: the report's 60-pose set
  poses: 8                        # poses of that set (3..60; report60: its first N)
  samples_per_pose: 50            # raw readings averaged per pose
  joint_speed_fraction: 0.6       # peak speed of each joint move, share of the velocity limit (0.05..0.8)
  settle_speed_rad_s: 0.05        # still: every joint's estimated speed below this (rad/s)...
  settle_hold_s: 0.15             # ...for this long after the move, then sample (s)
  settle_max_s: 1.0               # sample anyway this long after the move (s, >= settle_hold_s)

world:
  physics_timestep_s: 0.0005      # MuJoCo step (s): 0.5 ms keeps the light objects' contacts quiet (README)
  seed: 1                         # sensor noise seed
  plant:                          # the arm behind FRI as a real LWR4+ (docs/sim.md: sources of every value)
    profile: realistic            # realistic | ideal (every effect below and the F/T timing off: a perfect twin)
    inertials: identified         # identified (models/lwr4plus_identified.urdf) | urdf (the controller's own)
    joint_coulomb_Nm: [0.5, 0.5, 0.4, 0.4, 0.3, 0.2, 0.2]  # residual Coulomb friction after the KRC's (Nm)
    joint_viscous_Nms_per_rad: [0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3]  # residual viscous friction (Nm s/rad)
    joint_friction_scale: 1.0     # scales both friction vectors (a sweep draws it, issue 11: 0.5-2)
    stiction_factor: 1.2          # break-away torque at rest / Coulomb
    stiction_velocity_rad_s: 0.01 # below this joint speed the friction blends to break-away (rad/s)
    krc_payload_error_kg: 0.065   # the hand is this much heavier than the KRC's load data (kg)
    command_delay_cycles: 1       # the command answering measurement k acts from cycle k + this
    torque_time_constant_s: 0.001 # joint-torque loop, first-order lag (s)
    timestamp_jitter_s: 0.0001    # uniform time stamp jitter (s)
    lost_datagram_probability: 0.001  # the robot keeps the last command
    joint_position_resolution_rad: 1.0e-5  # q_msr quantum (rad)
    joint_torque_noise_sigma_Nm: 0.05  # measured joint torque noise (Nm)
    joint_torque_offset_Nm: 0.1   # measured joint torque offset, alternating sign by joint (Nm)
  contact:                        # MuJoCo soft-contact parameters of every geom (sim/world_config.hpp)
    timeconst_s: 0.002            # solref time constant (s), >= 2 physics steps
    dampratio: 1.0                # solref damping ratio
    solimp_dmin: 0.95             # solimp impedance at zero penetration
    solimp_dmax: 0.99             # solimp impedance at full penetration
  table:
    height_offset_m: 0.0          # true table height minus believed height (m)
    edge_x_ws_m: -0.10            # the straight far edge, x in {ws} (m): nearer the robot than the ruler's
    friction: 0.4                 # table friction coefficient (object-table uses the larger of the two)
  hand:
    pad_stiffness_N_m: 1500.0     # soft palm pad stiffness (N/m), report §4.3.1 / authors' ROS package
    pad_damping_N_s_m: 6.0        # pad damping (N s/m)
    pad_mass_kg: 0.002            # pad mass, part of the hand's (kg): a thin rubber layer
    friction: 1.0                 # palm rubber friction
    model: softhand               # softhand: the Pisa/IIT SoftHand's fingers and motor (models/softhand.xml) | block: no fingers
  object:
    type: ruler                   # the thin box object: here an ISO/IEC 7810 ID-1 card, 85.6 x 54 x 0.76 mm
    x_ws_m: -0.0172               # card centre, x in {ws} (m): its far end 4 cm from the edge
    y_ws_m: 0.0                   # card centre, y in {ws} (m)
    yaw_rad: 0.0                  # card long axis about z_ws (rad); 0: along x_ws
    mass_kg: 0.005                # (kg)
    length_m: 0.0856              # (m)
    width_m: 0.054                # (m)
    thickness_m: 0.00076          # (m)
    friction: 0.4                 # card friction coefficient
  sensor:
    force_noise_sigma_N: [0.02, 0.02, 0.05]           # raw-sample noise, Fx Fy Fz (N), ATI Mini45 lab measurements
    torque_noise_sigma_Nm: [0.0005, 0.0005, 0.0003]   # raw-sample noise, Tx Ty Tz (Nm)
    filter_cutoff_Hz: 0.0         # the box's built-in low-pass (Hz; 0: off); the report's 8 Hz is controller.ft_filter_cutoff_Hz
    quantise: false               # quantise to the SI-145-5 resolution (hides errors below 0.03 N)
    force_drift_N_per_sqrt_s: 0.007  # zero drift, random walk (N/sqrt(s)); Mini45: 0.17 N in 10 min
    sample_rate_Hz: 500.0         # Net F/T stream as received, held between samples (Hz)
    latency_s: 0.001              # transport latency of each sample (s)
  faults:                         # injected faults (issue 7), all off here; times count from the task start
    ft_dropout_start_s: -1.0      # F/T dropout start (s); < 0: off
    ft_dropout_duration_s: 0.05   # (s)
    ft_dropout_mode: stale        # stale (last reading repeated) | nan
    ft_spike_rate_Hz: 0.0         # single-sample spikes per second (Hz)
    ft_spike_force_N: 50.0        # spike size on one force axis (N)
    ft_drift_ramp_N: [0.0, 0.0, 0.0]  # linear zero drift reached at the end of the ramp, {s} (N)
    ft_drift_ramp_duration_s: 20.0    # (s)
    encoder_glitch_rate_Hz: 0.0   # single-cycle encoder glitches per second (Hz)
    encoder_glitch_rad: 0.01      # glitch size (rad)
    skip_cycle_probability: 0.0   # the robot keeps the previous command with this probability
    timestamp_jitter_s: 0.0       # uniform time stamp jitter (s)
    slip_time_s: -1.0             # the object-table friction drops at this time (s); < 0: off
    slip_friction: 0.1            # friction after the drop
  mismatch:
    link_mass_scale: 1.0          # true link masses / believed (-)
    payload_mass_kg: -1.0         # true hand mass (kg); -1: as in the URDF
    payload_com_s_m: [0.0032, 0.0028, 0.112]  # true hand CoM in {s} (m), used when payload_mass_kg >= 0
  link_geometry: true             # the arm's collision capsules (issue 17; false: visual only, as before)
  self_collision: true            # collisions between non-adjacent arm bodies (docs/sim.md: about 1 % of the run)

task:
  kind: drag                      # press | drag
  contact_detect_s: 0.015         # a touch: the force above detect_N for this long (s; 5 cycles at 3 ms)
  contact_point_ws_m: [0.012, 0.0, 0.00076]  # where the palm touches: on the card, 2.9 cm from its centre (m)
  hand_heading_rad: 3.0           # ZYZ psi of the palm-down attitude (psi, pi/2, 0) (rad): the grasp's heading
  hover_height_m: 0.03            # pre-contact pose above the contact point (m)
  approach_duration_s: 3.0        # joint-space quintic to the pre-contact pose (s)
  approach_settle_s: 0.5          # wait after it (s)
  contact:
    force_N: 1.0                  # force reference until contact (N), report 6.2
    ramp_s: 0.3                   # cubic ramp to it (s)
    detect_N: 0.5                 # compensated force that counts as contact (N)
    timeout_s: 5.0                # no contact by then: safe stop (s)
    integral_limit_m_s2: 0.8      # force-integral clamp until contact (m/s^2): pushes through model error
    settle_s: 1.0                 # hold after contact (s)
  drag:
    force_N: 2.0                  # pressing force while dragging (N)
    force_ramp_s: 1.0             # cubic ramp from the contact force (s)
    settle_s: 1.0                 # hold before moving (s)
    displacement_ws_m: [-0.078, 0.0]  # quintic x/y motion of the palm in {ws} (m): 3.6 cm past the edge
    duration_s: 4.0               # (s)
    hold_s: 0.5                   # hold after the motion (s)
  grasp:                          # after the drag (report 6.4): release, move over the overhang, close, lift, hold, put back, open
    enabled: true                 # needs world.hand.model: softhand
    palm_point_ws_m: [-0.11, 0.0, 0.0038]  # palm centre E at the grasp, {ws} (m): 1 cm past the edge, z the palm surface
    heading_rad: 3.0              # ZYZ psi of the palm-down attitude at the grasp (rad): the fingers towards the edge
    clearance_m: 0.04             # lift-off after the release, and above the grasp point for the move (m)
    liftoff_duration_s: 1.0       # (s)
    move_duration_s: 3.0          # to above the grasp point (s)
    descend_duration_s: 1.5       # down to it (s)
    descend_force_limit_N: 4.5    # stops the descent at this pressing force (a stiff pad; N)
    closure: 0.8                  # hand motor reference while holding (0 open .. 1 closed): the fingers touch the card at 0.72
    close_s: 2.0                  # closing (about 1 s) and settling (s)
    lift_height_m: 0.10           # (m)
    lift_duration_s: 2.0          # lift, and the same to put it back (s)
    hold_s: 3.0                   # (s)
    place_speed_m_s: 0.01         # put back: a guarded move down at this speed until the table is felt (m/s)
    open_s: 4.0                   # opening on the table: the closure ramped from the measured one to open (s)
  release:
    force_N: 0.3                  # ramp the force down to this before lifting (N)
    ramp_s: 0.5                   # (s)
  retreat:
    height_m: 0.08                # lift under position control (m)
    duration_s: 1.5               # (s)

controller:
  impedance:                      # position/attitude laws of eq. 8, per DoF x y z psi theta phi (the report's ratios)
    stiffness: [450, 450, 450, 450, 450, 450]   # K (1/s^2), authors' ROS package
    damping: [30, 30, 30, 30, 30, 30]           # B (1/s)
  force:                          # --controller hybrid: a_z = -B_f zdot + K_f (F_des - F) + a_I (docs/control.md)
    K_f: 1.0                      # (1/kg); chosen with the loop model, margins over 300..10000 N/m (README)
    B_f: 30.0                     # (1/s)
    K_i: 3.0                      # a_I = K_i * integral of (F_des - F) dt, from contact on (1/(kg s))
    integral_limit_m_s2: 2.0      # anti-windup clamp on |a_I| (m/s^2): about 2.4 N at Lambda_z = 1.2 kg
    stiffness_scheduling: true    # scale K_f, K_i by design / estimated contact stiffness (stiffer only)
    design_stiffness_N_m: 600.0   # gains scaled by this / estimated stiffness above it (N/m, docs/control.md)
    oscillation_B_f: 60.0         # B_f along z while the force error oscillates (1/s, docs/control.md)
    oscillation_threshold_N: 0.3  # RMS of the force error's fast part that raises B_f (N; 0: off)
  report:                         # --controller report: eq. 8 exactly with the report's ruler gains (6.2-6.4)
    K_f: 2.5                      # (1/kg)
    B_f: 45.0                     # (1/s)
  force_feedback_xy: false        # -F term of eq. 8 in the x/y laws (README: off, as in the authors' final code)
  null_space:                     # gamma_0 of eq. 18 through Khatib's projector (report 3.2.1)
    kind: elbow_height_roll       # elbow_height_roll (the report's link-4 height, link-5 phi) | joint_posture
    elbow_height_roll:
      k_p_z: 500.0                # link-4 height stiffness (N/m)
      k_p_att: 100.0              # link-5 phi stiffness (Nm/rad)
      k_d: 10.0                   # damping on every internal-motion rate (N s/m, Nm s/rad)
    joint_posture:                # K_q (q_ref - q) - D_q qd, q_ref the posture at activation
      K_q: 20.0                   # (Nm/rad)
      D_q: 5.0                    # (Nm s/rad)
  min_abs_sin_theta: 0.1          # ZYZ singularity threshold on |sin theta|
  velocity_smoothing_time_constant_s: 0.01344426035317365  # joint rates, report 6.1.2: alpha = 1 - exp(-period / this) = 0.2 at 3 ms (s)
  ft_filter_cutoff_Hz: 8.0        # the report's F/T low-pass (6.1.1), here in software; the observer gets the unfiltered wrench (Hz; 0: off)
  ft_filter_cycle_mean: false     # the last F/T record (with the cycle's mean: mixed across seeds, docs/control.md)
  disturbance_observer:           # momentum observer cancelling residual friction (docs/control.md)
    K_o: 200.0                    # observer bandwidth (1/s); 0: off; 200: docs/control.md "Observer bandwidth"
    joints: [1, 2, 3, 4, 5, 6, 7] # joints whose estimate is cancelled (1-7)
    limit_Nm: 1.0                 # clamp of the cancelling torque per joint (Nm)
    command_delay_cycles: 1       # a command acts this many cycles after the next (FRI: 1)
  approach:                       # joint-space computed torque of section 5
    k_p: 700.0                    # (1/s^2)
    k_d: 30.0                     # (1/s)
  position_baseline:              # --controller position: every DoF position-controlled
    stiffness: [450, 450, 450, 450, 450, 450]   # K (1/s^2)
    damping: [30, 30, 30, 30, 30, 30]           # B (1/s)
    hand_stiffness_N_m: 1500.0    # what the baseline believes of the hand, to turn force into depth (N/m)

supervisor:                       # safety limits checked every cycle (issue 7); a violation stops safely
  contact_force_factor: 3.0       # abort above max(factor x set point, floor)
  contact_force_floor_N: 15.0     # (N)
  torque_limit_fraction: 0.95     # of each joint's torque limit, on the measured torque
  joint_position_margin_rad: 0.035  # from each position limit (rad)
  velocity_limit_fraction: 0.9    # of each joint's velocity limit
  workspace_min_ws_m: [-0.45, -0.6, -0.05]  # palm box in {ws} (m), checked after the approach
  workspace_max_ws_m: [0.75, 0.6, 1.0]      # (m)
  ft_stale_s: 0.015               # the raw F/T reading bit-identical this long is stale (s; 5 cycles at 3 ms); 0: off
  watchdog_factor: 1.5            # a time-stamp gap above this x the period is a missed cycle
  ft_spike_force_N: 5.0           # single-sample F/T outliers above this jump are rejected (N)
  q_glitch_rad: 0.0005            # single-cycle encoder glitches above this are rejected (rad)
  link_clearance_min_m: 0.02      # links 1-7, wrist, F/T sensor at least this far from the believed table (m); 0: off

success:                          # all must hold, and the task complete without a safe stop (exit code 0)
  force_error_max_N: 0.6          # every force window: max |set point - measured force| (N)
  force_error_rms_max_N: 0.15     # ... and its RMS (N), as in drag_ruler
  overhang_min_m: 0.03            # the card must stick out this far past the edge (m)
