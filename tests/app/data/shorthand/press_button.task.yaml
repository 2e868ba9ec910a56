# SPDX-License-Identifier: Apache-2.0
# The task section of scenarios/press_button.yaml in the press shorthand, as shipped before the sequence form (tests/app/test_sequence_task.cpp).
task:
  kind: press                     # press | drag
  contact_point_ws_m: [0.0, 0.0, 0.055]   # where the palm touches: the top of the button head (m)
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
  setpoints:                      # after contact: cubic ramp to each, then hold (report 6.2)
    - {force_N: 2.5, ramp_s: 1.0, hold_s: 3.0}   # pressing force (N), ramp (s), hold (s)
    - {force_N: 1.5, ramp_s: 1.0, hold_s: 3.0}
    - {force_N: 3.5, ramp_s: 1.0, hold_s: 3.0}
    - {force_N: 1.0, ramp_s: 1.0, hold_s: 3.0}
  release:
    force_N: 0.3                  # ramp the force down to this before lifting (N)
    ramp_s: 0.5                   # (s)
  retreat:
    height_m: 0.08                # lift under position control (m)
    duration_s: 1.5               # (s)

