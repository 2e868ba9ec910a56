# SPDX-License-Identifier: Apache-2.0
# The task section of scenarios/drag_ruler.yaml in the drag shorthand, as shipped before the sequence form (tests/app/test_sequence_task.cpp).
task:
  kind: drag                      # press | drag
  contact_point_ws_m: [0.03, 0.0, 0.003]  # where the palm touches: on the ruler, 6 cm from its centre (m)
  hand_heading_rad: 2.1416        # ZYZ psi of the palm-down attitude (psi, pi/2, 0) (rad)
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
    force_N: 3.0                  # pressing force while dragging (N)
    force_ramp_s: 1.0             # cubic ramp from the contact force (s)
    settle_s: 1.0                 # hold before moving (s)
    displacement_ws_m: [-0.15, 0.0]  # quintic x/y motion of the palm in {ws} (m)
    duration_s: 5.0               # (s)
    hold_s: 0.5                   # hold after the motion (s)
  grasp:                          # after the drag (report 6.4): release, move over the overhang, close, lift, hold, put back, open
    enabled: true                 # needs world.hand.model: softhand
    palm_point_ws_m: [-0.285, 0.0, 0.006]  # palm centre E at the grasp, {ws} (m): fingers past the end, z the palm surface
    heading_rad: 3.0              # ZYZ psi of the palm-down attitude at the grasp (rad): the fingers towards the edge
    clearance_m: 0.04             # lift-off after the release, and above the grasp point for the move (m)
    liftoff_duration_s: 1.0       # (s)
    move_duration_s: 3.0          # to above the grasp point (s)
    descend_duration_s: 1.5       # down to it (s)
    descend_force_limit_N: 4.5    # stops the descent at this pressing force (a stiff pad; N)
    closure: 1.0                  # hand motor reference while holding (0 open .. 1 closed)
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

