<!-- ur5_robotiq85: kinematics of the robot's public description; each collision mesh replaced by one to
     three boxes, cylinders or capsules enclosing its convex hull (examples/describe_robot.rs). -->
<robot name="ur5_robotiq85">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.000759 -0.00465 0.008999" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.078332" length="0.024003"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.000485 -0.086116 0.007152" rpy="0 1.570796 0"/>
      <geometry>
        <cylinder radius="0.01463" length="0.066452"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.000599 -0.103646 0.006185" rpy="0 1.570796 0"/>
      <geometry>
        <capsule radius="0.008392" length="0.019426"/>
      </geometry>
    </collision>
  </link>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.002304 0.063294 -0.048233" rpy="-1.532601 0.535935 1.610515"/>
      <geometry>
        <box size="0.022388 0.055923 0.106122"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.000048 0.005377 0.00163" rpy="0 0 0"/>
      <geometry>
        <box size="0.118905 0.130248 0.13366"/>
      </geometry>
    </collision>
  </link>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.000206 0.001699 0.212576" rpy="0 0 0"/>
      <geometry>
        <box size="0.119373 0.133798 0.544646"/>
      </geometry>
    </collision>
  </link>
  <link name="forearm_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.000484 0.024018 0.048216" rpy="0.002165 0.104463 -1.570796"/>
      <geometry>
        <cylinder radius="0.063383" length="0.216767"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.000989 0.003134 0.216793" rpy="-0.074599 0.001664 -3.09723"/>
      <geometry>
        <box size="0.102182 0.106473 0.126211"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.000018 -0.003455 0.352343" rpy="0 0 0"/>
      <geometry>
        <box size="0.089182 0.107442 0.157874"/>
      </geometry>
    </collision>
  </link>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.000145 0.09 -0.000746" rpy="0 0 0"/>
      <geometry>
        <box size="0.07749 0.085001 0.096493"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.000864 0.09242 -0.049614" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.038506" length="0.015124"/>
      </geometry>
    </collision>
  </link>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.000098 -0.004844 0.091266" rpy="0 0 0"/>
      <geometry>
        <box size="0.077585 0.104689 0.084233"/>
      </geometry>
    </collision>
  </link>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.001093 0.060289 0.0403" rpy="3.112275 -0.076844 1.570796"/>
      <geometry>
        <cylinder radius="0.013616" length="0.005532"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.000207 0.064575 0.001128" rpy="-1.570796 -1.570796 0"/>
      <geometry>
        <cylinder radius="0.038766" length="0.034501"/>
      </geometry>
    </collision>
  </link>
  <link name="ee_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.01 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.01 0.01 0.01"/>
      </geometry>
    </collision>
  </link>
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="tool0">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="fts_robotside">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.018747 -0.024032 0.030072" rpy="-0.554939 0.034803 -1.570796"/>
      <geometry>
        <cylinder radius="0.022215" length="0.00486"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0 -0.02075 0" rpy="-1.570796 -1.570796 0"/>
      <geometry>
        <cylinder radius="0.037827" length="0.0415"/>
      </geometry>
    </collision>
  </link>
  <link name="robotiq_force_torque_frame_id">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="fts_toolside">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="robotiq_85_base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.039492 0 0" rpy="0 1.570796 0"/>
      <geometry>
        <capsule radius="0.042726" length="0.031837"/>
      </geometry>
    </collision>
  </link>
  <link name="robotiq_85_left_knuckle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.000284 0.001435 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.016329 0.01208 0.015929"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.001036 -0.009988 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.01977 0.012662 0.020858"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.001389 -0.026969 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.022936 0.023596 0.024001"/>
      </geometry>
    </collision>
  </link>
  <link name="robotiq_85_right_knuckle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.000284 0.001435 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.016329 0.01208 0.015929"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.001036 -0.009988 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.01977 0.012662 0.020858"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.001389 -0.026969 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.022936 0.023596 0.024001"/>
      </geometry>
    </collision>
  </link>
  <link name="robotiq_85_left_finger_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.023573 -0.003059 0" rpy="-1.570796 0 -1.700061"/>
      <geometry>
        <box size="0.012011 0.027001 0.0595"/>
      </geometry>
    </collision>
  </link>
  <link name="robotiq_85_right_finger_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.023573 -0.003059 0" rpy="-1.570796 0 -1.700061"/>
      <geometry>
        <box size="0.012011 0.027001 0.0595"/>
      </geometry>
    </collision>
  </link>
  <link name="robotiq_85_left_inner_knuckle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.021332 -0.018595 0.001453" rpy="1.623837 -0.006057 -2.287312"/>
      <geometry>
        <box size="0.012278 0.039684 0.070723"/>
      </geometry>
    </collision>
  </link>
  <link name="robotiq_85_right_inner_knuckle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.021332 -0.018595 0.001453" rpy="1.623837 -0.006057 -2.287312"/>
      <geometry>
        <box size="0.012278 0.039684 0.070723"/>
      </geometry>
    </collision>
  </link>
  <link name="robotiq_85_left_finger_tip_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.008611 -0.015903 0.000003" rpy="-0.009702 -0.005027 -2.901095"/>
      <geometry>
        <box size="0.008925 0.016991 0.016936"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.008664 -0.00361 0.000445" rpy="-1.746298 1.495615 -1.329321"/>
      <geometry>
        <box size="0.022775 0.026629 0.035791"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.035319 0.003286 -0.000066" rpy="-3.106477 0.003078 1.922075"/>
      <geometry>
        <box size="0.017011 0.020753 0.02252"/>
      </geometry>
    </collision>
  </link>
  <link name="robotiq_85_right_finger_tip_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.008611 -0.015903 0.000003" rpy="-0.009702 -0.005027 -2.901095"/>
      <geometry>
        <box size="0.008925 0.016991 0.016936"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.008664 -0.00361 0.000445" rpy="-1.746298 1.495615 -1.329321"/>
      <geometry>
        <box size="0.022775 0.026629 0.035791"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.035319 0.003286 -0.000066" rpy="-3.106477 0.003078 1.922075"/>
      <geometry>
        <box size="0.017011 0.020753 0.02252"/>
      </geometry>
    </collision>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="150" velocity="3.15"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <origin xyz="0 0.13585 0" rpy="0 1.570796325 0"/>
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="150" velocity="3.15"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <origin xyz="0 -0.1197 0.425" rpy="0 0 0"/>
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="150" velocity="3.15"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <origin xyz="0 0 0.39225" rpy="0 1.570796325 0"/>
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="28" velocity="3.2"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <origin xyz="0 0.093 0" rpy="0 0 0"/>
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="28" velocity="3.2"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <origin xyz="0 0 0.09465" rpy="0 0 0"/>
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="28" velocity="3.2"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ee_fixed_joint" type="fixed">
    <origin xyz="0 0.0823 0" rpy="0 0 1.570796325"/>
    <parent link="wrist_3_link"/>
    <child link="ee_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="base_link-base_fixed_joint" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 -3.14159265"/>
    <parent link="base_link"/>
    <child link="base"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed">
    <origin xyz="0 0.0823 0" rpy="-1.570796325 0 0"/>
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="fts_fix" type="fixed">
    <origin xyz="0.035 0 0" rpy="0 0 -1.57"/>
    <parent link="ee_link"/>
    <child link="fts_robotside"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="measurment_joint" type="fixed">
    <origin xyz="0 0 0.01625" rpy="0 0 0"/>
    <parent link="fts_robotside"/>
    <child link="robotiq_force_torque_frame_id"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="toolside_joint" type="fixed">
    <origin xyz="0 0 0.0375" rpy="0 0 0"/>
    <parent link="fts_robotside"/>
    <child link="fts_toolside"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="robotiq_85_base_joint" type="fixed">
    <origin xyz="0 0 -0.037" rpy="0 0 1.57"/>
    <parent link="fts_toolside"/>
    <child link="robotiq_85_base_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="robotiq_85_left_knuckle_joint" type="revolute">
    <origin xyz="0.05490451627 0.03060114443 0" rpy="3.14159 0 0"/>
    <parent link="robotiq_85_base_link"/>
    <child link="robotiq_85_left_knuckle_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.804" effort="50" velocity="0.5"/>
    <dynamics damping="100" friction="0"/>
  </joint>
  <joint name="robotiq_85_right_knuckle_joint" type="continuous">
    <origin xyz="0.05490451627 -0.03060114443 0" rpy="0 0 0"/>
    <parent link="robotiq_85_base_link"/>
    <child link="robotiq_85_right_knuckle_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="50" velocity="100"/>
    <dynamics damping="100" friction="0"/>
    <mimic joint="robotiq_85_left_knuckle_joint"/>
  </joint>
  <joint name="robotiq_85_left_finger_joint" type="fixed">
    <origin xyz="-0.00408552455 -0.03148604435 0" rpy="0 0 0"/>
    <parent link="robotiq_85_left_knuckle_link"/>
    <child link="robotiq_85_left_finger_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="robotiq_85_right_finger_joint" type="fixed">
    <origin xyz="-0.00408552455 -0.03148604435 0" rpy="0 0 0"/>
    <parent link="robotiq_85_right_knuckle_link"/>
    <child link="robotiq_85_right_finger_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="robotiq_85_left_inner_knuckle_joint" type="continuous">
    <origin xyz="0.06142 0.0127 0" rpy="3.14159 0 0"/>
    <parent link="robotiq_85_base_link"/>
    <child link="robotiq_85_left_inner_knuckle_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="0.1" velocity="100"/>
    <mimic joint="robotiq_85_left_knuckle_joint" offset="0"/>
  </joint>
  <joint name="robotiq_85_right_inner_knuckle_joint" type="continuous">
    <origin xyz="0.06142 -0.0127 0" rpy="0 0 0"/>
    <parent link="robotiq_85_base_link"/>
    <child link="robotiq_85_right_inner_knuckle_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="0.1" velocity="100"/>
    <mimic joint="robotiq_85_left_knuckle_joint" offset="0"/>
  </joint>
  <joint name="robotiq_85_left_finger_tip_joint" type="continuous">
    <origin xyz="0.04303959807 -0.03759940821 0" rpy="0 0 0"/>
    <parent link="robotiq_85_left_inner_knuckle_link"/>
    <child link="robotiq_85_left_finger_tip_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="0.1" velocity="100"/>
    <mimic joint="robotiq_85_left_knuckle_joint" multiplier="-1"/>
  </joint>
  <joint name="robotiq_85_right_finger_tip_joint" type="continuous">
    <origin xyz="0.04303959807 -0.03759940821 0" rpy="0 0 0"/>
    <parent link="robotiq_85_right_inner_knuckle_link"/>
    <child link="robotiq_85_right_finger_tip_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="0.1" velocity="100"/>
    <mimic joint="robotiq_85_left_knuckle_joint" multiplier="-1"/>
  </joint>
</robot>