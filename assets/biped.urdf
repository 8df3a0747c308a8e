<?xml version="1.0"?>
<!-- gaitlab biped: ROBOTIS OP3-class 18-DOF humanoid, written from numbers (SPEC.md).
     Inertias are of solid primitives about their centroid: box Ixx = m(y²+z²)/12 etc.;
     cylinder (axis z) Ixx = Iyy = m(3r²+h²)/12, Izz = m r²/2. The collision shape of every link
     is the same primitive as its inertia. Joints are listed depth-first in the SPEC order
     (the loader numbers actuated joints in URDF depth-first order). Armature (0.011 kg·m²) is a
     model option, not URDF. Effort/velocity limits: Dynamixel XM430-W350. -->
<robot name="gaitlab_biped">
  <!-- Base (floating): frame origin at the midpoint between the hip joints. -->
  <link name="torso">
    <!-- 1.2 kg solid box 0.1 x 0.16 x 0.22 centred at (0 0 0.1) -->
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0074" ixy="0" ixz="0" iyy="0.00584" iyz="0" izz="0.00356"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.1 0.16 0.22"/></geometry>
    </collision>
  </link>
  <!-- Left leg: hip yaw, roll, pitch axes meet at (0, 0.05, 0); ankle pitch and roll meet at the ankle. -->
  <joint name="l_hip_yaw" type="revolute">
    <parent link="torso"/>
    <child link="l_hip_yaw_link"/>
    <origin xyz="0 0.05 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="l_hip_yaw_link">
    <!-- 0.03 kg solid box 0.03 x 0.03 x 0.03 centred at (0 0 0) -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </collision>
  </link>
  <joint name="l_hip_roll" type="revolute">
    <parent link="l_hip_yaw_link"/>
    <child link="l_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="l_hip_roll_link">
    <!-- 0.08 kg solid box 0.04 x 0.04 x 0.04 centred at (0 0 0) -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.133333333e-05" ixy="0" ixz="0" iyy="2.133333333e-05" iyz="0" izz="2.133333333e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.04"/></geometry>
    </collision>
  </link>
  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip_roll_link"/>
    <child link="l_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="0.6" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="l_thigh">
    <!-- 0.25 kg solid cylinder r 0.025, length 0.11 (axis z) centred at (0 0 -0.055) -->
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0002911458333" ixy="0" ixz="0" iyy="0.0002911458333" iyz="0" izz="7.8125e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.11"/></geometry>
    </collision>
  </link>
  <joint name="l_knee" type="revolute">
    <parent link="l_thigh"/>
    <child link="l_shank"/>
    <origin xyz="0 0 -0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="l_shank">
    <!-- 0.2 kg solid cylinder r 0.022, length 0.11 (axis z) centred at (0 0 -0.055) -->
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0002258666667" ixy="0" ixz="0" iyy="0.0002258666667" iyz="0" izz="4.84e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <geometry><cylinder radius="0.022" length="0.11"/></geometry>
    </collision>
  </link>
  <joint name="l_ankle_pitch" type="revolute">
    <parent link="l_shank"/>
    <child link="l_ankle_link"/>
    <origin xyz="0 0 -0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="l_ankle_link">
    <!-- 0.03 kg solid box 0.03 x 0.03 x 0.03 centred at (0 0 0) -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </collision>
  </link>
  <joint name="l_ankle_roll" type="revolute">
    <parent link="l_ankle_link"/>
    <child link="l_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <!-- Sole plate: its bottom face is 0.030 below the ankle axis, 0.25 below the hip. -->
  <link name="l_foot">
    <!-- 0.12 kg solid box 0.127 x 0.08 x 0.01 centred at (0 0 -0.025) -->
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="6.5e-05" ixy="0" ixz="0" iyy="0.00016229" iyz="0" izz="0.00022529"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.127 0.08 0.01"/></geometry>
    </collision>
  </link>
  <!-- Right leg: hip yaw, roll, pitch axes meet at (0, -0.05, 0); ankle pitch and roll meet at the ankle. -->
  <joint name="r_hip_yaw" type="revolute">
    <parent link="torso"/>
    <child link="r_hip_yaw_link"/>
    <origin xyz="0 -0.05 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="r_hip_yaw_link">
    <!-- 0.03 kg solid box 0.03 x 0.03 x 0.03 centred at (0 0 0) -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </collision>
  </link>
  <joint name="r_hip_roll" type="revolute">
    <parent link="r_hip_yaw_link"/>
    <child link="r_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="r_hip_roll_link">
    <!-- 0.08 kg solid box 0.04 x 0.04 x 0.04 centred at (0 0 0) -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.133333333e-05" ixy="0" ixz="0" iyy="2.133333333e-05" iyz="0" izz="2.133333333e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.04"/></geometry>
    </collision>
  </link>
  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip_roll_link"/>
    <child link="r_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="0.6" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="r_thigh">
    <!-- 0.25 kg solid cylinder r 0.025, length 0.11 (axis z) centred at (0 0 -0.055) -->
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.0002911458333" ixy="0" ixz="0" iyy="0.0002911458333" iyz="0" izz="7.8125e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.11"/></geometry>
    </collision>
  </link>
  <joint name="r_knee" type="revolute">
    <parent link="r_thigh"/>
    <child link="r_shank"/>
    <origin xyz="0 0 -0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="r_shank">
    <!-- 0.2 kg solid cylinder r 0.022, length 0.11 (axis z) centred at (0 0 -0.055) -->
    <inertial>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0002258666667" ixy="0" ixz="0" iyy="0.0002258666667" iyz="0" izz="4.84e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.055" rpy="0 0 0"/>
      <geometry><cylinder radius="0.022" length="0.11"/></geometry>
    </collision>
  </link>
  <joint name="r_ankle_pitch" type="revolute">
    <parent link="r_shank"/>
    <child link="r_ankle_link"/>
    <origin xyz="0 0 -0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="r_ankle_link">
    <!-- 0.03 kg solid box 0.03 x 0.03 x 0.03 centred at (0 0 0) -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </collision>
  </link>
  <joint name="r_ankle_roll" type="revolute">
    <parent link="r_ankle_link"/>
    <child link="r_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.6" upper="0.6" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <!-- Sole plate: its bottom face is 0.030 below the ankle axis, 0.25 below the hip. -->
  <link name="r_foot">
    <!-- 0.12 kg solid box 0.127 x 0.08 x 0.01 centred at (0 0 -0.025) -->
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="6.5e-05" ixy="0" ixz="0" iyy="0.00016229" iyz="0" izz="0.00022529"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.127 0.08 0.01"/></geometry>
    </collision>
  </link>
  <!-- Left arm -->
  <joint name="l_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="l_shoulder_link"/>
    <origin xyz="0 0.1 0.18" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="l_shoulder_link">
    <!-- 0.03 kg solid box 0.03 x 0.03 x 0.03 centred at (0 0 0) -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </collision>
  </link>
  <joint name="l_shoulder_roll" type="revolute">
    <parent link="l_shoulder_link"/>
    <child link="l_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.3" upper="1.6" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="l_upper_arm">
    <!-- 0.12 kg solid cylinder r 0.018, length 0.08 (axis z) centred at (0 0 -0.04) -->
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="7.372e-05" ixy="0" ixz="0" iyy="7.372e-05" iyz="0" izz="1.944e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="l_elbow" type="revolute">
    <parent link="l_upper_arm"/>
    <child link="l_forearm"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2" upper="0" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="l_forearm">
    <!-- 0.1 kg solid cylinder r 0.016, length 0.1 (axis z) centred at (0 0 -0.05) -->
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="8.973333333e-05" ixy="0" ixz="0" iyy="8.973333333e-05" iyz="0" izz="1.28e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.016" length="0.1"/></geometry>
    </collision>
  </link>
  <!-- Right arm -->
  <joint name="r_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="r_shoulder_link"/>
    <origin xyz="0 -0.1 0.18" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="r_shoulder_link">
    <!-- 0.03 kg solid box 0.03 x 0.03 x 0.03 centred at (0 0 0) -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="4.5e-06" ixy="0" ixz="0" iyy="4.5e-06" iyz="0" izz="4.5e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.03"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_roll" type="revolute">
    <parent link="r_shoulder_link"/>
    <child link="r_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.6" upper="0.3" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="r_upper_arm">
    <!-- 0.12 kg solid cylinder r 0.018, length 0.08 (axis z) centred at (0 0 -0.04) -->
    <inertial>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="7.372e-05" ixy="0" ixz="0" iyy="7.372e-05" iyz="0" izz="1.944e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.018" length="0.08"/></geometry>
    </collision>
  </link>
  <joint name="r_elbow" type="revolute">
    <parent link="r_upper_arm"/>
    <child link="r_forearm"/>
    <origin xyz="0 0 -0.08" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.2" upper="0" effort="4.1" velocity="4.8"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="r_forearm">
    <!-- 0.1 kg solid cylinder r 0.016, length 0.1 (axis z) centred at (0 0 -0.05) -->
    <inertial>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="8.973333333e-05" ixy="0" ixz="0" iyy="8.973333333e-05" iyz="0" izz="1.28e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.016" length="0.1"/></geometry>
    </collision>
  </link>
</robot>
