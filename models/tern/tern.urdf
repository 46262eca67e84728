<?xml version="1.0"?>
<!--
Generate models/tern/tern.urdf: "Tern", gaitmix's second robot.

Python 3.11, standard library only, deterministic output.

    python3 models/tern/generate_tern_urdf.py [- -out PATH]

Tern is not a copy of any robot. It is a small humanoid made up for gaitmix so that the
project walks a robot it was not tuned for, with everything H6 does not have:

- 33 kg and about 1.05 m tall (H6: 55 kg, 1.36 m);
- hips in pitch-roll-yaw order whose axes do not meet (roll 30 mm below pitch, yaw 40 mm
  below roll), and an ankle roll axis 15 mm below the ankle pitch axis: the analytic leg IK
  does not apply, the numerical one must;
- right-leg axes NOT mirrored: every joint axis of the right leg points the same way as the
  left leg's, so a joint angle means the opposite motion on the two sides for roll and yaw;
- the centre of mass off the mid-plane: the torso carries its battery 25 mm to the left;
- narrow feet: a 150 x 52 mm sole, with +-15 deg of ankle roll, and only 4 load cells per sole
  (at +-55 mm along and +-18 mm across the sole centre);
- 3-DOF arms and a fixed head.

Frames: metres, kilograms, radians; REP-103 axes; every frame world-aligned at zero pose; the
root link PELVIS has its origin at the midpoint of the hip-pitch joints. Inertias are solid
boxes of each link's mass and box, about the link's CoM (diagonal). Geometry: one box per
massive link, visual and collision alike.
-->
<robot name="tern">
  <link name="PELVIS">
    <inertial>
      <origin xyz="0.01 0.025 0.18" rpy="0 0 0"/>
      <mass value="13.5"/>
      <inertia ixx="0.22185" ixy="0" ixz="0" iyy="0.1746" iyz="0" izz="0.10485"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.17" rpy="0 0 0"/>
      <geometry><box size="0.16 0.26 0.36"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.17" rpy="0 0 0"/>
      <geometry><box size="0.16 0.26 0.36"/></geometry>
    </collision>
  </link>
  <link name="HEAD">
    <inertial>
      <origin xyz="0 0 0.44" rpy="0 0 0"/>
      <mass value="1.7"/>
      <inertia ixx="0.0064033333" ixy="0" ixz="0" iyy="0.0064033333" iyz="0" izz="0.0055533333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.44" rpy="0 0 0"/>
      <geometry><box size="0.14 0.14 0.16"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.44" rpy="0 0 0"/>
      <geometry><box size="0.14 0.14 0.16"/></geometry>
    </collision>
  </link>
  <joint name="HEAD_FIXED" type="fixed">
    <parent link="PELVIS"/>
    <child link="HEAD"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="L_HIP_P_LINK">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00040666667" ixy="0" ixz="0" iyy="0.00049333333" iyz="0" izz="0.00056666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.07 0.06 0.05"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.07 0.06 0.05"/></geometry>
    </collision>
  </link>
  <joint name="L_HIP_P" type="revolute">
    <parent link="PELVIS"/>
    <child link="L_HIP_P_LINK"/>
    <origin xyz="0 0.075 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="0.785398" effort="60" velocity="8"/>
  </joint>
  <link name="L_HIP_R_LINK">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.000555" ixy="0" ixz="0" iyy="0.000555" iyz="0" izz="0.000735"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.07 0.07 0.05"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.07 0.07 0.05"/></geometry>
    </collision>
  </link>
  <joint name="L_HIP_R" type="revolute">
    <parent link="L_HIP_P_LINK"/>
    <child link="L_HIP_R_LINK"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.436332" upper="0.610865" effort="60" velocity="8"/>
  </joint>
  <link name="L_HIP_Y_LINK">
    <inertial>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="0.0148" ixy="0" ixz="0" iyy="0.01514" iyz="0" izz="0.0029"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <geometry><box size="0.09 0.08 0.26"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <geometry><box size="0.09 0.08 0.26"/></geometry>
    </collision>
  </link>
  <joint name="L_HIP_Y" type="revolute">
    <parent link="L_HIP_R_LINK"/>
    <child link="L_HIP_Y_LINK"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.698132" upper="0.698132" effort="40" velocity="8"/>
  </joint>
  <link name="L_KNEE_P_LINK">
    <inertial>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0090625" ixy="0" ixz="0" iyy="0.00925" iyz="0" izz="0.0014125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <geometry><box size="0.08 0.07 0.26"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <geometry><box size="0.08 0.07 0.26"/></geometry>
    </collision>
  </link>
  <joint name="L_KNEE_P" type="revolute">
    <parent link="L_HIP_Y_LINK"/>
    <child link="L_KNEE_P_LINK"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.000000" upper="2.443461" effort="80" velocity="8"/>
  </joint>
  <link name="L_ANKLE_P_LINK">
    <inertial>
      <origin xyz="0 0 -0.0075" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.00013666667" ixy="0" ixz="0" iyy="0.00013666667" iyz="0" izz="0.00016666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0075" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.04"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0075" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.04"/></geometry>
    </collision>
  </link>
  <joint name="L_ANKLE_P" type="revolute">
    <parent link="L_KNEE_P_LINK"/>
    <child link="L_ANKLE_P_LINK"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.047198" upper="1.047198" effort="60" velocity="8"/>
  </joint>
  <link name="L_ANKLE_R_LINK">
    <inertial>
      <origin xyz="0.02 0 -0.025" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.00033419167" ixy="0" ixz="0" iyy="0.0014889583" iyz="0" izz="0.0014702333"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.15 0.052 0.055"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.02 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.15 0.052 0.055"/></geometry>
    </collision>
  </link>
  <joint name="L_ANKLE_R" type="revolute">
    <parent link="L_ANKLE_P_LINK"/>
    <child link="L_ANKLE_R_LINK"/>
    <origin xyz="0 0 -0.015" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.261799" upper="0.261799" effort="40" velocity="8"/>
  </joint>
  <link name="L_SHOULDER_P_LINK">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00036" ixy="0" ixz="0" iyy="0.00036" iyz="0" izz="0.00036"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.06"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.06"/></geometry>
    </collision>
  </link>
  <joint name="L_SHOULDER_P" type="revolute">
    <parent link="PELVIS"/>
    <child link="L_SHOULDER_P_LINK"/>
    <origin xyz="0 0.16 0.33" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141593" upper="1.047198" effort="20" velocity="8"/>
  </joint>
  <link name="L_SHOULDER_R_LINK">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.00327" ixy="0" ixz="0" iyy="0.00327" iyz="0" izz="0.00054"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.2"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.2"/></geometry>
    </collision>
  </link>
  <joint name="L_SHOULDER_R" type="revolute">
    <parent link="L_SHOULDER_P_LINK"/>
    <child link="L_SHOULDER_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.174533" upper="1.745329" effort="20" velocity="8"/>
  </joint>
  <link name="L_ELBOW_P_LINK">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.0024791667" ixy="0" ixz="0" iyy="0.0024791667" iyz="0" izz="0.00029166667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.2"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.2"/></geometry>
    </collision>
  </link>
  <joint name="L_ELBOW_P" type="revolute">
    <parent link="L_SHOULDER_R_LINK"/>
    <child link="L_ELBOW_P_LINK"/>
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.268928" upper="0.000000" effort="15" velocity="8"/>
  </joint>
  <link name="L_SOLE"/>
  <joint name="L_SOLE_FIXED" type="fixed">
    <parent link="L_ANKLE_R_LINK"/>
    <child link="L_SOLE"/>
    <origin xyz="0.02 0 -0.055" rpy="0 0 0"/>
  </joint>
  <link name="L_FSENSOR0"/>
  <joint name="L_FSENSOR0_FIXED" type="fixed">
    <parent link="L_ANKLE_R_LINK"/>
    <child link="L_FSENSOR0"/>
    <origin xyz="-0.035 -0.018 -0.055" rpy="0 0 0"/>
  </joint>
  <link name="L_FSENSOR1"/>
  <joint name="L_FSENSOR1_FIXED" type="fixed">
    <parent link="L_ANKLE_R_LINK"/>
    <child link="L_FSENSOR1"/>
    <origin xyz="-0.035 0.018 -0.055" rpy="0 0 0"/>
  </joint>
  <link name="L_FSENSOR2"/>
  <joint name="L_FSENSOR2_FIXED" type="fixed">
    <parent link="L_ANKLE_R_LINK"/>
    <child link="L_FSENSOR2"/>
    <origin xyz="0.075 -0.018 -0.055" rpy="0 0 0"/>
  </joint>
  <link name="L_FSENSOR3"/>
  <joint name="L_FSENSOR3_FIXED" type="fixed">
    <parent link="L_ANKLE_R_LINK"/>
    <child link="L_FSENSOR3"/>
    <origin xyz="0.075 0.018 -0.055" rpy="0 0 0"/>
  </joint>
  <link name="R_HIP_P_LINK">
    <inertial>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00040666667" ixy="0" ixz="0" iyy="0.00049333333" iyz="0" izz="0.00056666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.07 0.06 0.05"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.015" rpy="0 0 0"/>
      <geometry><box size="0.07 0.06 0.05"/></geometry>
    </collision>
  </link>
  <joint name="R_HIP_P" type="revolute">
    <parent link="PELVIS"/>
    <child link="R_HIP_P_LINK"/>
    <origin xyz="0 -0.075 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395" upper="0.785398" effort="60" velocity="8"/>
  </joint>
  <link name="R_HIP_R_LINK">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.000555" ixy="0" ixz="0" iyy="0.000555" iyz="0" izz="0.000735"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.07 0.07 0.05"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><box size="0.07 0.07 0.05"/></geometry>
    </collision>
  </link>
  <joint name="R_HIP_R" type="revolute">
    <parent link="R_HIP_P_LINK"/>
    <child link="R_HIP_R_LINK"/>
    <origin xyz="0 0 -0.03" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.610865" upper="0.436332" effort="60" velocity="8"/>
  </joint>
  <link name="R_HIP_Y_LINK">
    <inertial>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="0.0148" ixy="0" ixz="0" iyy="0.01514" iyz="0" izz="0.0029"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <geometry><box size="0.09 0.08 0.26"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <geometry><box size="0.09 0.08 0.26"/></geometry>
    </collision>
  </link>
  <joint name="R_HIP_Y" type="revolute">
    <parent link="R_HIP_R_LINK"/>
    <child link="R_HIP_Y_LINK"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.698132" upper="0.698132" effort="40" velocity="8"/>
  </joint>
  <link name="R_KNEE_P_LINK">
    <inertial>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0090625" ixy="0" ixz="0" iyy="0.00925" iyz="0" izz="0.0014125"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <geometry><box size="0.08 0.07 0.26"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <geometry><box size="0.08 0.07 0.26"/></geometry>
    </collision>
  </link>
  <joint name="R_KNEE_P" type="revolute">
    <parent link="R_HIP_Y_LINK"/>
    <child link="R_KNEE_P_LINK"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.000000" upper="2.443461" effort="80" velocity="8"/>
  </joint>
  <link name="R_ANKLE_P_LINK">
    <inertial>
      <origin xyz="0 0 -0.0075" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.00013666667" ixy="0" ixz="0" iyy="0.00013666667" iyz="0" izz="0.00016666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.0075" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.04"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.0075" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.04"/></geometry>
    </collision>
  </link>
  <joint name="R_ANKLE_P" type="revolute">
    <parent link="R_KNEE_P_LINK"/>
    <child link="R_ANKLE_P_LINK"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.047198" upper="1.047198" effort="60" velocity="8"/>
  </joint>
  <link name="R_ANKLE_R_LINK">
    <inertial>
      <origin xyz="0.02 0 -0.025" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.00033419167" ixy="0" ixz="0" iyy="0.0014889583" iyz="0" izz="0.0014702333"/>
    </inertial>
    <visual>
      <origin xyz="0.02 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.15 0.052 0.055"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.02 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.15 0.052 0.055"/></geometry>
    </collision>
  </link>
  <joint name="R_ANKLE_R" type="revolute">
    <parent link="R_ANKLE_P_LINK"/>
    <child link="R_ANKLE_R_LINK"/>
    <origin xyz="0 0 -0.015" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.261799" upper="0.261799" effort="40" velocity="8"/>
  </joint>
  <link name="R_SHOULDER_P_LINK">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.00036" ixy="0" ixz="0" iyy="0.00036" iyz="0" izz="0.00036"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.06"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.06"/></geometry>
    </collision>
  </link>
  <joint name="R_SHOULDER_P" type="revolute">
    <parent link="PELVIS"/>
    <child link="R_SHOULDER_P_LINK"/>
    <origin xyz="0 -0.16 0.33" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141593" upper="1.047198" effort="20" velocity="8"/>
  </joint>
  <link name="R_SHOULDER_R_LINK">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.00327" ixy="0" ixz="0" iyy="0.00327" iyz="0" izz="0.00054"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.2"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.2"/></geometry>
    </collision>
  </link>
  <joint name="R_SHOULDER_R" type="revolute">
    <parent link="R_SHOULDER_P_LINK"/>
    <child link="R_SHOULDER_R_LINK"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.745329" upper="0.174533" effort="20" velocity="8"/>
  </joint>
  <link name="R_ELBOW_P_LINK">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.0024791667" ixy="0" ixz="0" iyy="0.0024791667" iyz="0" izz="0.00029166667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.2"/></geometry>
      <material name="grey"><color rgba="0.6 0.62 0.65 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><box size="0.05 0.05 0.2"/></geometry>
    </collision>
  </link>
  <joint name="R_ELBOW_P" type="revolute">
    <parent link="R_SHOULDER_R_LINK"/>
    <child link="R_ELBOW_P_LINK"/>
    <origin xyz="0 0 -0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.268928" upper="0.000000" effort="15" velocity="8"/>
  </joint>
  <link name="R_SOLE"/>
  <joint name="R_SOLE_FIXED" type="fixed">
    <parent link="R_ANKLE_R_LINK"/>
    <child link="R_SOLE"/>
    <origin xyz="0.02 0 -0.055" rpy="0 0 0"/>
  </joint>
  <link name="R_FSENSOR0"/>
  <joint name="R_FSENSOR0_FIXED" type="fixed">
    <parent link="R_ANKLE_R_LINK"/>
    <child link="R_FSENSOR0"/>
    <origin xyz="-0.035 -0.018 -0.055" rpy="0 0 0"/>
  </joint>
  <link name="R_FSENSOR1"/>
  <joint name="R_FSENSOR1_FIXED" type="fixed">
    <parent link="R_ANKLE_R_LINK"/>
    <child link="R_FSENSOR1"/>
    <origin xyz="-0.035 0.018 -0.055" rpy="0 0 0"/>
  </joint>
  <link name="R_FSENSOR2"/>
  <joint name="R_FSENSOR2_FIXED" type="fixed">
    <parent link="R_ANKLE_R_LINK"/>
    <child link="R_FSENSOR2"/>
    <origin xyz="0.075 -0.018 -0.055" rpy="0 0 0"/>
  </joint>
  <link name="R_FSENSOR3"/>
  <joint name="R_FSENSOR3_FIXED" type="fixed">
    <parent link="R_ANKLE_R_LINK"/>
    <child link="R_FSENSOR3"/>
    <origin xyz="0.075 0.018 -0.055" rpy="0 0 0"/>
  </joint>
</robot>
