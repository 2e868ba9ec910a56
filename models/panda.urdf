<?xml version="1.0"?>
<!--
  SPDX-License-Identifier: Apache-2.0
  Franka Emika Panda with an adapter, an ATI Mini45 F/T sensor and the same soft hand as models/lwr4plus.urdf: the
  Panda's description for hfpc (arms/panda.yaml). A plain URDF: Debian has no xacro, so the macros are expanded
  here by hand.

  Sources (numbers only; NOTICE gives each source's licence and the commit checked):
    - kinematics and limits: frankaemika/franka_ros, franka_description (Apache-2.0), commit
      c11f000c2737acc22ed8dfeff40555b2644a4294: robots/common/franka_arm.xacro (every joint origin and axis, the
      flange panda_link8 0.107 m past joint 7) and robots/panda/joint_limits.yaml (position, velocity and torque
      limits of joints 1-7).
    - the arm's inertial parameters: the identified set of C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano and
      A. De Luca, "Dynamic Identification of the Franka Emika Panda Robot With Retrieval of Feasible Parameters
      Using Penalty-Based Optimization", IEEE Robotics and Automation Letters 4(4), 2019, as franka_description
      ships it in robots/common/inertial.yaml (same commit): masses, centres of mass and inertia tensors of
      links 0-7 (link 0 belongs to the fixed base). Franka's own gripper is not mounted.
    - base: base_link is hfpc's, with the Panda's link0 turned pi about z on it, so that the arm's front (its
      +x at q1 = 0) faces the scenarios' table, which lies towards -x of the base (arms/panda.yaml: table).
    - adapter (hfpc's estimate): an aluminium plate between the Panda's ISO 9409-1-31.5-4-M6 flange and the
      Mini45, 63 mm in diameter and 10 mm thick, 0.085 kg, its CoM at its middle.
    - sensor and hand: exactly as models/lwr4plus.urdf past its flange (the report, section 4.3.1, and the
      authors' public ROS package, 2017; xEnVrE/lwr_force_position_controller): the sensor support and body
      0.293 kg, S ("ft_sensor") 0.041 m past the adapter, the hand 0.6848 kg with its CoM at (0.32, 0.28, 11.20) cm
      from S, E ("palm") on the wedge palm, 0.0475 m off the axis and 0.129 m past S, turned 0.25 rad about y_s.
-->
<robot name="panda">
  <link name="base_link"/>
  <joint name="panda_base_fixed" type="fixed">
    <parent link="base_link"/>
    <child link="panda_link0"/>
    <origin xyz="0 0 0" rpy="0 0 3.141592653589793"/>
  </joint>
  <link name="panda_link0">
    <inertial>
      <origin xyz="-0.041018 -0.00014 0.049974" rpy="0 0 0"/>
      <mass value="0.629769"/>
      <inertia ixx="0.00315" ixy="8.2904E-07" ixz="0.00015" iyy="0.00388" iyz="8.2299E-06" izz="0.004285"/>
    </inertial>
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87.0"/>
  </joint>
  <link name="panda_link1">
    <inertial>
      <origin xyz="0.003875 0.002081 -0.04762" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="0.70337" ixy="-0.00013900" ixz="0.0067720" iyy="0.70661" iyz="0.019169" izz="0.0091170"/>
    </inertial>
  </link>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="87.0"/>
  </joint>
  <link name="panda_link2">
    <inertial>
      <origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="0.0079620" ixy="-3.9250e-3" ixz="1.0254e-02" iyy="2.8110e-02" iyz="7.0400e-04" izz="2.5995e-02"/>
    </inertial>
  </link>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="87.0"/>
  </joint>
  <link name="panda_link3">
    <inertial>
      <origin xyz="2.7518e-02 3.9252e-02 -6.6502e-02" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="3.7242e-02" ixy="-4.7610e-03" ixz="-1.1396e-02" iyy="3.6155e-02" iyz="-1.2805e-02" izz="1.0830e-02"/>
    </inertial>
  </link>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="87.0"/>
  </joint>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-5.317e-02 1.04419e-01 2.7454e-02" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="2.5853e-02" ixy="7.7960e-03" ixz="-1.3320e-03" iyy="1.9552e-02" iyz="8.6410e-03" izz="2.8323e-02"/>
    </inertial>
  </link>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12.0"/>
  </joint>
  <link name="panda_link5">
    <inertial>
      <origin xyz="-1.1953e-02 4.1065e-02 -3.8437e-02" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="3.5549e-02" ixy="-2.1170e-03" ixz="-4.0370e-03" iyy="2.9474e-02" iyz="2.2900e-04" izz="8.6270e-03"/>
    </inertial>
  </link>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="12.0"/>
  </joint>
  <link name="panda_link6">
    <inertial>
      <origin xyz="6.0149e-02 -1.4117e-02 -1.0517e-02" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="1.9640e-03" ixy="1.0900e-04" ixz="-1.1580e-03" iyy="4.3540e-03" iyz="3.4100e-04" izz="5.4330e-03"/>
    </inertial>
  </link>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="12.0"/>
  </joint>
  <link name="panda_link7">
    <inertial>
      <origin xyz="1.0517e-02 -4.252e-03 6.1597e-02" rpy="0 0 0"/>
      <mass value="7.35522e-01"/>
      <inertia ixx="1.2516e-02" ixy="-4.2800e-04" ixz="-1.1960e-03" iyy="1.0027e-02" iyz="-7.4100e-04" izz="4.8150e-03"/>
    </inertial>
  </link>
  <!-- the flange: panda_link8 of franka_arm.xacro -->
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="flange"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <link name="flange"/>
  <!-- adapter plate to the Mini45 (hfpc's estimate): 0.085 kg, a disc r 0.0315 m, 0.01 m thick -->
  <joint name="adapter_fixed" type="fixed">
    <parent link="flange"/>
    <child link="adapter"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="adapter">
    <inertial>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <mass value="0.085"/>
      <inertia ixx="2.179e-05" ixy="0" ixz="0" iyy="2.179e-05" iyz="0" izz="4.217e-05"/>
    </inertial>
  </link>
  <!-- sensor support and sensor body as one body, as in models/lwr4plus.urdf, from the adapter's far face -->
  <joint name="ft_mount_fixed" type="fixed">
    <parent link="adapter"/>
    <child link="ft_mount"/>
    <origin xyz="0 0 0.01" rpy="0 0 0"/>
  </joint>
  <link name="ft_mount">
    <inertial>
      <origin xyz="0 0 0.0199266" rpy="0 0 0"/>
      <mass value="0.293"/>
      <inertia ixx="4.75472e-05" ixy="0" ixz="0" iyy="4.75472e-05" iyz="0" izz="2e-05"/>
    </inertial>
  </link>
  <!-- S: centre of the ATI Mini45 -->
  <joint name="ft_sensor_fixed" type="fixed">
    <parent link="ft_mount"/>
    <child link="ft_sensor"/>
    <origin xyz="0 0 0.041" rpy="0 0 0"/>
  </joint>
  <link name="ft_sensor"/>
  <joint name="hand_fixed" type="fixed">
    <parent link="ft_sensor"/>
    <child link="hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0.0032 0.0028 0.112" rpy="0 0 0"/>
      <mass value="0.6848"/>
      <inertia ixx="0.00587038" ixy="0" ixz="0" iyy="0.00587038" iyz="0" izz="0.00077254"/>
    </inertial>
  </link>
  <!-- E: palm centre on the wedge palm, as in models/lwr4plus.urdf -->
  <joint name="palm_fixed" type="fixed">
    <parent link="hand"/>
    <child link="palm"/>
    <origin xyz="0.0475 0 0.129" rpy="0 -0.25 0"/>
  </joint>
  <link name="palm"/>
</robot>
