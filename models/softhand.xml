<?xml version="1.0"?>
<!--
  SPDX-License-Identifier: Apache-2.0
  The fingers of the Pisa/IIT SoftHand (right hand) for the simulator: 5 fingers, 19 joints (thumb: abduction and
  2 flexions; index, middle, ring, little: abduction and 3 flexions), one motor driving every joint through the
  adaptive synergy tau_q = R' tau_syn - E q (src/sim/softhand.hpp). The palm is the hand body of
  models/lwr4plus.urdf with its soft pad; src/sim/mjcf_builder.cpp attaches these fingers at E and takes their
  mass out of the hand body, so that the open hand keeps the report's payload (section 4.3.1).

  Sources (numbers only; NOTICE gives the licence and the commit checked):
    - CentroEPiaggio/pisa-iit-soft-hand (BSD-3, commit 174eebc6e9e33c886cab7995f749830a436de3e8):
      - soft_hand_description/model/soft_hand.urdf.xacro: joint ranges (abduction -30..30 deg, thumb 0..90 deg;
        every flexion two rolling half-joints of 0..45 deg, here one joint of 0..90 deg), the knuckle 0.009 m
        (thumb 0.0225 m) and each phalanx 0.013 + 0.009 = 0.022 m between joints, the finger roots on the palm
        (right hand: index y +0.0195, middle 0, ring -0.0195, little -0.039, thumb +0.0296; middle 0.1007, index
        and ring 0.0937, little 0.0837, thumb 0.0553 along the hand's axis; here shifted so that the middle
        finger starts 5 mm past the pad's tip);
      - soft_hand_description/model/soft_hand.transmission.xacro (AdaptiveSynergyTransmission): the reductions
        R (thumb abduction 1.3, index -0.2, middle 0.001, ring 0.2, little 0.4 abduction, every flexion 1.0),
        the joint elasticities E = 1.0 (Nm/rad) and the actuator reduction 4.5;
      - soft_hand_description/model/soft_hand.inertia.xacro: masses knuckle 9 g, phalanx 5 g, fingertip 10 g
        (the file's grams; it multiplies them by its own gr_to_Kg = 0.01 to make Gazebo stable, not used here),
        the phalanx width 14 mm (MeshLab bounding box) as the capsule diameter, the fingertip's 32.3 mm length
        of which 0.030 m past its joint (0.013 m rolling offset plus the tip: an estimate);
    - hfpc's own choices, not in that description: the roots 0.022 m behind the palm surface (15 mm clear of the
      pad's face, so the open fingers stay off the table while the pad presses, down to a 300 N/m pad at 3-5 N),
      the fingers along the hand's
      axis z_ee and the thumb along +y_ee when open, the motor's tendon torque limit 3 Nm (twice the 1.57 Nm
      that closes a free hand), the 1 s closing time of the SoftHand's datasheet class, the servo gains, the
      joint damping and the armature (reflected motor inertia) that keep the fingers stable at a 0.5 ms step,
      and the fingertip rubber friction 1.0.
-->
<softhand name="pisa_iit_softhand_right">
  <motor actuator_reduction="4.5" tendon_torque_limit_Nm="3.0" servo_gain_Nm_per_rad="50.0"
         servo_damping_Nms_per_rad="0.05" closing_time_s="1.0"/>
  <dynamics damping_Nms_per_rad="0.05" armature_kgm2="0.001" friction="1.0" radius_m="0.007"/>
  <finger name="thumb" root_ee_m="-0.022 0.0296 0.0046" direction_ee="0 1 0" flexion_axis_ee="0 0 -1">
    <joint name="abd" kind="abduction" reduction="1.3" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.0225" mass_kg="0.009"/>
    <joint name="inner" kind="flexion" reduction="1.0" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.022" mass_kg="0.005"/>
    <joint name="outer" kind="flexion" reduction="1.0" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.030" mass_kg="0.010"/>
  </finger>
  <finger name="index" root_ee_m="-0.022 0.0195 0.043" direction_ee="0 0 1" flexion_axis_ee="0 1 0">
    <joint name="abd" kind="abduction" reduction="-0.2" stiffness_Nm_per_rad="1.0" lower_rad="-0.5236"
           upper_rad="0.5236" length_m="0.009" mass_kg="0.009"/>
    <joint name="inner" kind="flexion" reduction="1.0" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.022" mass_kg="0.005"/>
    <joint name="middle" kind="flexion" reduction="1.0" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.022" mass_kg="0.005"/>
    <joint name="outer" kind="flexion" reduction="1.0" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.030" mass_kg="0.010"/>
  </finger>
  <finger name="middle" root_ee_m="-0.022 0.0 0.050" direction_ee="0 0 1" flexion_axis_ee="0 1 0">
    <joint name="abd" kind="abduction" reduction="0.001" stiffness_Nm_per_rad="1.0" lower_rad="-0.5236"
           upper_rad="0.5236" length_m="0.009" mass_kg="0.009"/>
    <joint name="inner" kind="flexion" reduction="1.0" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.022" mass_kg="0.005"/>
    <joint name="middle" kind="flexion" reduction="1.0" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.022" mass_kg="0.005"/>
    <joint name="outer" kind="flexion" reduction="1.0" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.030" mass_kg="0.010"/>
  </finger>
  <finger name="ring" root_ee_m="-0.022 -0.0195 0.043" direction_ee="0 0 1" flexion_axis_ee="0 1 0">
    <joint name="abd" kind="abduction" reduction="0.2" stiffness_Nm_per_rad="1.0" lower_rad="-0.5236"
           upper_rad="0.5236" length_m="0.009" mass_kg="0.009"/>
    <joint name="inner" kind="flexion" reduction="1.0" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.022" mass_kg="0.005"/>
    <joint name="middle" kind="flexion" reduction="1.0" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.022" mass_kg="0.005"/>
    <joint name="outer" kind="flexion" reduction="1.0" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.030" mass_kg="0.010"/>
  </finger>
  <finger name="little" root_ee_m="-0.022 -0.039 0.033" direction_ee="0 0 1" flexion_axis_ee="0 1 0">
    <joint name="abd" kind="abduction" reduction="0.4" stiffness_Nm_per_rad="1.0" lower_rad="-0.5236"
           upper_rad="0.5236" length_m="0.009" mass_kg="0.009"/>
    <joint name="inner" kind="flexion" reduction="1.0" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.022" mass_kg="0.005"/>
    <joint name="middle" kind="flexion" reduction="1.0" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.022" mass_kg="0.005"/>
    <joint name="outer" kind="flexion" reduction="1.0" stiffness_Nm_per_rad="1.0" lower_rad="0.0" upper_rad="1.5708"
           length_m="0.030" mass_kg="0.010"/>
  </finger>
</softhand>
