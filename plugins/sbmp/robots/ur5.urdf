<!-- ur5_robotiq85: kinematics of the robot's public description; each collision mesh replaced by the
     smallest enclosing box, cylinder or capsule of its convex hull (examples/describe_robot.rs). -->
<robot name="ur5_robotiq85">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.000509 -0.018311 0.008999" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.091864" length="0.024003"/>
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
      <origin xyz="0.000311 -0.001333 0.186647" rpy="0 0 0"/>
      <geometry>
        <box size="0.116447 0.111687 0.489266"/>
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
      <origin xyz="0.000145 0.09 -0.004838" rpy="0 0 0"/>
      <geometry>
        <box size="0.07749 0.085001 0.104677"/>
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
      <origin xyz="0.000443 0.064575 0.002804" rpy="-1.570796 -1.570796 0"/>
      <geometry>
        <cylinder radius="0.040401" length="0.034501"/>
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
      <origin xyz="0.001389 -0.015646 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.022936 0.046242 0.024001"/>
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
      <origin xyz="0.001389 -0.015646 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.022936 0.046242 0.024001"/>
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
      <origin xyz="0.023573 -0.003059 0" rpy="3.141593 0 -0.129264"/>
      <geometry>
        <box size="0.0595 0.012011 0.027001"/>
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
      <origin xyz="0.023573 -0.003059 0" rpy="3.141593 0 -0.129264"/>
      <geometry>
        <box size="0.0595 0.012011 0.027001"/>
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
      <origin xyz="0.021515 -0.018761 0.000191" rpy="3.134932 -0.007262 -0.716132"/>
      <geometry>
        <box size="0.069377 0.012316 0.03915"/>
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
      <origin xyz="0.021515 -0.018761 0.000191" rpy="3.134932 -0.007262 -0.716132"/>
      <geometry>
        <box size="0.069377 0.012316 0.03915"/>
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
      <origin xyz="0.014131 -0.001383 0" rpy="0 0 0.410509"/>
      <geometry>
        <box size="0.063023 0.025792 0.022001"/>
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
      <origin xyz="0.014131 -0.001383 0" rpy="0 0 0.410509"/>
      <geometry>
        <box size="0.063023 0.025792 0.022001"/>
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