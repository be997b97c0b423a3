<!-- baxter: kinematics of the robot's public description; each collision mesh replaced by one to
     three boxes, cylinders or capsules enclosing its convex hull (examples/describe_robot.rs). -->
<robot name="baxter">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.018601 -0.000586 0.763888" rpy="-1.570796 -1.570796 0"/>
      <geometry>
        <capsule radius="0.15065" length="0.044225"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.021033 -0.000409 0.641109" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.208126" length="0.120427"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.009512 0.000017 0.24777" rpy="0 1.570796 0"/>
      <geometry>
        <cylinder radius="0.38353" length="0.418975"/>
      </geometry>
    </collision>
  </link>
  <link name="head">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.002119 0 -0.013595" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.076818" length="0.103751"/>
      </geometry>
    </collision>
  </link>
  <link name="sonar_ring">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.0347 0 0.00953" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.085" length="0.01"/>
      </geometry>
    </collision>
  </link>
  <link name="screen">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.089657 -0.013777 -0.018715" rpy="-0.626661 -1.242767 -0.92163"/>
      <geometry>
        <box size="0.049812 0.090239 0.192198"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.000016 -0.010699 -0.029733" rpy="-0.054236 1.297351 1.575128"/>
      <geometry>
        <box size="0.05897 0.107619 0.197902"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.089617 -0.013747 -0.01894" rpy="-2.516981 -1.244788 -2.221009"/>
      <geometry>
        <box size="0.049473 0.089973 0.192017"/>
      </geometry>
    </collision>
  </link>
  <link name="display">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="head_camera">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="dummyhead1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="collision_head_link_1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.001"/>
      </geometry>
    </collision>
  </link>
  <link name="collision_head_link_2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.001"/>
      </geometry>
    </collision>
  </link>
  <link name="right_arm_mount">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="right_upper_shoulder">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.023258 0 0.200248" rpy="0 0 0"/>
      <geometry>
        <box size="0.223379 0.281717 0.337836"/>
      </geometry>
    </collision>
  </link>
  <link name="right_lower_shoulder">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.023884 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.193768 0.152362 0.195001"/>
      </geometry>
    </collision>
  </link>
  <link name="right_upper_elbow">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.003704 -0.000019 0.052391" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.091163" length="0.080035"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.020196 0.000059 0.202723" rpy="0 0 0"/>
      <geometry>
        <box size="0.224529 0.158614 0.246113"/>
      </geometry>
    </collision>
  </link>
  <link name="right_lower_elbow">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.002698 0 -0.088663" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.071632" length="0.011968"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.011288 0 0.000005" rpy="0 0 0"/>
      <geometry>
        <box size="0.16076 0.139417 0.166256"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.002413 0 0.088668" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.071396" length="0.011958"/>
      </geometry>
    </collision>
  </link>
  <link name="right_upper_forearm">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.007667 -0.00648 0.311908" rpy="0.254939 -1.48151 2.875819"/>
      <geometry>
        <box size="0.024 0.059024 0.083674"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.001347 -0.001915 0.258621" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.066418" length="0.091654"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.006732 -0.000012 0.100427" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.079179" length="0.237127"/>
      </geometry>
    </collision>
  </link>
  <link name="right_lower_forearm">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.054598 -0.001604 -0.026656" rpy="0 0 0"/>
      <geometry>
        <box size="0.227306 0.121435 0.11197"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.054598 -0.001352 0.053146" rpy="0 0 0"/>
      <geometry>
        <box size="0.227306 0.120932 0.06499"/>
      </geometry>
    </collision>
  </link>
  <link name="right_wrist">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.000004 0 0.096405" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.056492" length="0.085144"/>
      </geometry>
    </collision>
  </link>
  <link name="right_hand">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.04" length="0.0464"/>
      </geometry>
    </collision>
  </link>
  <link name="right_hand_camera">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="right_hand_camera_axis">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="right_hand_range">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="right_hand_accelerometer">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="left_arm_mount">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="left_upper_shoulder">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.023258 0 0.200248" rpy="0 0 0"/>
      <geometry>
        <box size="0.223379 0.281717 0.337836"/>
      </geometry>
    </collision>
  </link>
  <link name="left_lower_shoulder">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.023884 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.193768 0.152362 0.195001"/>
      </geometry>
    </collision>
  </link>
  <link name="left_upper_elbow">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.003704 -0.000019 0.052391" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.091163" length="0.080035"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.020196 0.000059 0.202723" rpy="0 0 0"/>
      <geometry>
        <box size="0.224529 0.158614 0.246113"/>
      </geometry>
    </collision>
  </link>
  <link name="left_lower_elbow">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.002698 0 -0.088663" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.071632" length="0.011968"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.011288 0 0.000005" rpy="0 0 0"/>
      <geometry>
        <box size="0.16076 0.139417 0.166256"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.002413 0 0.088668" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.071396" length="0.011958"/>
      </geometry>
    </collision>
  </link>
  <link name="left_upper_forearm">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.007667 -0.00648 0.311908" rpy="0.254939 -1.48151 2.875819"/>
      <geometry>
        <box size="0.024 0.059024 0.083674"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.001347 -0.001915 0.258621" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.066418" length="0.091654"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.006732 -0.000012 0.100427" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.079179" length="0.237127"/>
      </geometry>
    </collision>
  </link>
  <link name="left_lower_forearm">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.054598 -0.001604 -0.026656" rpy="0 0 0"/>
      <geometry>
        <box size="0.227306 0.121435 0.11197"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.054598 -0.001352 0.053146" rpy="0 0 0"/>
      <geometry>
        <box size="0.227306 0.120932 0.06499"/>
      </geometry>
    </collision>
  </link>
  <link name="left_wrist">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.000004 0 0.096405" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.056492" length="0.085144"/>
      </geometry>
    </collision>
  </link>
  <link name="left_hand">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.0232" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.04" length="0.0464"/>
      </geometry>
    </collision>
  </link>
  <link name="left_hand_camera">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="left_hand_camera_axis">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="left_hand_range">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="left_hand_accelerometer">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="pedestal">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.056957 -0.000004 -0.556096" rpy="-1.570796 -1.570796 0"/>
      <geometry>
        <cylinder radius="0.549468" length="0.822802"/>
      </geometry>
    </collision>
  </link>
  <link name="left_gripper_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.001865 -0.042863 -0.001071" rpy="1.570796 0 3.141593"/>
      <geometry>
        <box size="0.058312 0.052891 0.01979"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.005669 -0.000007 -0.000827" rpy="1.570796 0 3.141593"/>
      <geometry>
        <box size="0.06592 0.053379 0.065972"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.001866 0.042856 -0.001071" rpy="1.570796 0 3.141593"/>
      <geometry>
        <box size="0.058314 0.052891 0.019804"/>
      </geometry>
    </collision>
  </link>
  <link name="l_gripper_l_finger">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.000548 0.015407 0.097744" rpy="-0.236707 0.022359 -0.02704"/>
      <geometry>
        <box size="0.010882 0.021981 0.030766"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.002015 0.008502 0.065286" rpy="-2.94132 -0.026383 3.07879"/>
      <geometry>
        <box size="0.013517 0.035801 0.03812"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.002869 -0.002775 0.025125" rpy="0 0 -3.141593"/>
      <geometry>
        <box size="0.014729 0.050405 0.050259"/>
      </geometry>
    </collision>
  </link>
  <link name="l_gripper_l_finger_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.0001 -0.003602 -0.014863" rpy="0 0 3.141593"/>
      <geometry>
        <box size="0.040406 0.008995 0.036012"/>
      </geometry>
    </collision>
  </link>
  <link name="l_gripper_r_finger">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.000548 -0.015407 0.097744" rpy="-0.236707 0.022359 3.114553"/>
      <geometry>
        <box size="0.010882 0.021981 0.030766"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.002015 -0.008502 0.065286" rpy="-2.94132 -0.026383 -0.062803"/>
      <geometry>
        <box size="0.013517 0.035801 0.03812"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.002869 0.002775 0.025125" rpy="0 0 0"/>
      <geometry>
        <box size="0.014729 0.050405 0.050259"/>
      </geometry>
    </collision>
  </link>
  <link name="l_gripper_r_finger_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.0001 0.003602 -0.014863" rpy="0 0 0"/>
      <geometry>
        <box size="0.040406 0.008995 0.036012"/>
      </geometry>
    </collision>
  </link>
  <link name="left_gripper">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="right_gripper_base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.001865 -0.042863 -0.001071" rpy="1.570796 0 3.141593"/>
      <geometry>
        <box size="0.058312 0.052891 0.01979"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.005669 -0.000007 -0.000827" rpy="1.570796 0 3.141593"/>
      <geometry>
        <box size="0.06592 0.053379 0.065972"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.001866 0.042856 -0.001071" rpy="1.570796 0 3.141593"/>
      <geometry>
        <box size="0.058314 0.052891 0.019804"/>
      </geometry>
    </collision>
  </link>
  <link name="r_gripper_l_finger">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.000548 0.015407 0.097744" rpy="-0.236707 0.022359 -0.02704"/>
      <geometry>
        <box size="0.010882 0.021981 0.030766"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.002015 0.008502 0.065286" rpy="-2.94132 -0.026383 3.07879"/>
      <geometry>
        <box size="0.013517 0.035801 0.03812"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.002869 -0.002775 0.025125" rpy="0 0 -3.141593"/>
      <geometry>
        <box size="0.014729 0.050405 0.050259"/>
      </geometry>
    </collision>
  </link>
  <link name="r_gripper_l_finger_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.000243 -0.00467 -0.01486" rpy="0 0 3.141593"/>
      <geometry>
        <box size="0.014166 0.011129 0.036037"/>
      </geometry>
    </collision>
  </link>
  <link name="r_gripper_r_finger">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.000548 -0.015407 0.097744" rpy="-0.236707 0.022359 3.114553"/>
      <geometry>
        <box size="0.010882 0.021981 0.030766"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.002015 -0.008502 0.065286" rpy="-2.94132 -0.026383 -0.062803"/>
      <geometry>
        <box size="0.013517 0.035801 0.03812"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.002869 0.002775 0.025125" rpy="0 0 0"/>
      <geometry>
        <box size="0.014729 0.050405 0.050259"/>
      </geometry>
    </collision>
  </link>
  <link name="r_gripper_r_finger_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.000243 0.00467 -0.01486" rpy="0 0 0"/>
      <geometry>
        <box size="0.014166 0.011129 0.036037"/>
      </geometry>
    </collision>
  </link>
  <link name="right_gripper">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="collision_head_1" type="fixed">
    <origin xyz="0.11 0 0.75" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="collision_head_link_1"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="collision_head_2" type="fixed">
    <origin xyz="0.11 0 0.75" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="collision_head_link_2"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="dummy" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="head"/>
    <child link="dummyhead1"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="torso_t0" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base"/>
    <child link="torso"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.01" upper="3.01" effort="50000" velocity="10000"/>
  </joint>
  <joint name="head_pan" type="revolute">
    <origin xyz="0.06 0 0.686" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="head"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.3963" upper="1.3963" effort="50000" velocity="10000"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="head_nod" type="fixed">
    <origin xyz="0.1227 0 0" rpy="1.75057 0 1.57079632679"/>
    <parent link="head"/>
    <child link="screen"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="head_camera" type="fixed">
    <origin xyz="0.12839 0 0.06368" rpy="1.75057 0 1.57079632679"/>
    <parent link="head"/>
    <child link="head_camera"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="display_joint" type="fixed">
    <origin xyz="0 -0.016 0" rpy="0 0 0"/>
    <parent link="screen"/>
    <child link="display"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="sonar_s0" type="fixed">
    <origin xyz="0.0947 0 0.817" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="sonar_ring"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="right_torso_arm_mount" type="fixed">
    <origin xyz="0.024645 -0.219645 0.118588" rpy="0 0 -0.7854"/>
    <parent link="torso"/>
    <child link="right_arm_mount"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="right_s0" type="revolute">
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <parent link="right_arm_mount"/>
    <child link="right_upper_shoulder"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70167993878" upper="1.70167993878" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="right_s1" type="revolute">
    <origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/>
    <parent link="right_upper_shoulder"/>
    <child link="right_lower_shoulder"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="right_e0" type="revolute">
    <origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <parent link="right_lower_shoulder"/>
    <child link="right_upper_elbow"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05417993878" upper="3.05417993878" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="right_e1" type="revolute">
    <origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/>
    <parent link="right_upper_elbow"/>
    <child link="right_lower_elbow"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="right_w0" type="revolute">
    <origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <parent link="right_lower_elbow"/>
    <child link="right_upper_forearm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="right_w1" type="revolute">
    <origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/>
    <parent link="right_upper_forearm"/>
    <child link="right_lower_forearm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="2.094" effort="15" velocity="4"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="right_w2" type="revolute">
    <origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <parent link="right_lower_forearm"/>
    <child link="right_wrist"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="right_hand" type="fixed">
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
    <parent link="right_wrist"/>
    <child link="right_hand"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="right_hand_camera" type="fixed">
    <origin xyz="0.03825 0.012 0.015355" rpy="0 0 -1.57079633"/>
    <parent link="right_hand"/>
    <child link="right_hand_camera"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="right_hand_camera_axis" type="fixed">
    <origin xyz="0.03825 0.012 0.015355" rpy="0 0 0"/>
    <parent link="right_hand"/>
    <child link="right_hand_camera_axis"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="right_hand_range" type="fixed">
    <origin xyz="0.032 -0.020245 0.0288" rpy="0 -1.57079632679 -1.57079632679"/>
    <parent link="right_hand"/>
    <child link="right_hand_range"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="right_hand_accelerometer" type="fixed">
    <origin xyz="0.00198 0.000133 -0.0146" rpy="0 0 0"/>
    <parent link="right_hand"/>
    <child link="right_hand_accelerometer"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="left_torso_arm_mount" type="fixed">
    <origin xyz="0.024645 0.219645 0.118588" rpy="0 0 0.7854"/>
    <parent link="torso"/>
    <child link="left_arm_mount"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="left_s0" type="revolute">
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <parent link="left_arm_mount"/>
    <child link="left_upper_shoulder"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70167993878" upper="1.70167993878" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="left_s1" type="revolute">
    <origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/>
    <parent link="left_upper_shoulder"/>
    <child link="left_lower_shoulder"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="left_e0" type="revolute">
    <origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <parent link="left_lower_shoulder"/>
    <child link="left_upper_elbow"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05417993878" upper="3.05417993878" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="left_e1" type="revolute">
    <origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/>
    <parent link="left_upper_elbow"/>
    <child link="left_lower_elbow"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" effort="50" velocity="1.5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="left_w0" type="revolute">
    <origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <parent link="left_lower_elbow"/>
    <child link="left_upper_forearm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="left_w1" type="revolute">
    <origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/>
    <parent link="left_upper_forearm"/>
    <child link="left_lower_forearm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57079632679" upper="2.094" effort="15" velocity="4"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="left_w2" type="revolute">
    <origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <parent link="left_lower_forearm"/>
    <child link="left_wrist"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" effort="15" velocity="4"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="left_hand" type="fixed">
    <origin xyz="0 0 0.11355" rpy="0 0 0"/>
    <parent link="left_wrist"/>
    <child link="left_hand"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="left_hand_camera" type="fixed">
    <origin xyz="0.03825 0.012 0.015355" rpy="0 0 -1.57079633"/>
    <parent link="left_hand"/>
    <child link="left_hand_camera"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="left_hand_camera_axis" type="fixed">
    <origin xyz="0.03825 0.012 0.015355" rpy="0 0 0"/>
    <parent link="left_hand"/>
    <child link="left_hand_camera_axis"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="left_hand_range" type="fixed">
    <origin xyz="0.032 -0.020245 0.0288" rpy="0 -1.57079632679 -1.57079632679"/>
    <parent link="left_hand"/>
    <child link="left_hand_range"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="left_hand_accelerometer" type="fixed">
    <origin xyz="0.00198 0.000133 -0.0146" rpy="0 0 0"/>
    <parent link="left_hand"/>
    <child link="left_hand_accelerometer"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="pedestal_fixed" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="torso"/>
    <child link="pedestal"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="l_gripper_l_finger_tip_joint" type="fixed">
    <origin xyz="0 0.01725 0.1127" rpy="0 0 0"/>
    <parent link="l_gripper_l_finger"/>
    <child link="l_gripper_l_finger_tip"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="l_gripper_r_finger_tip_joint" type="fixed">
    <origin xyz="0 -0.01725 0.1127" rpy="0 0 0"/>
    <parent link="l_gripper_r_finger"/>
    <child link="l_gripper_r_finger_tip"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="left_gripper_base" type="fixed">
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <parent link="left_hand"/>
    <child link="left_gripper_base"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="left_endpoint" type="fixed">
    <origin xyz="0 0 0.13269999999999998" rpy="0 -1.5707963267948966 0"/>
    <parent link="left_gripper_base"/>
    <child link="left_gripper"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="l_gripper_l_finger_joint" type="prismatic">
    <origin xyz="0 -0.0014999999999999996 0.02" rpy="0 0 0"/>
    <parent link="left_gripper_base"/>
    <child link="l_gripper_l_finger"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.020833" effort="20" velocity="5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="l_gripper_r_finger_joint" type="prismatic">
    <origin xyz="0 0.0014999999999999996 0.02" rpy="0 0 0"/>
    <parent link="left_gripper_base"/>
    <child link="l_gripper_r_finger"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.020833" upper="0" effort="20" velocity="5"/>
    <dynamics damping="0.7" friction="0"/>
    <mimic joint="l_gripper_l_finger_joint" multiplier="-1"/>
  </joint>
  <joint name="r_gripper_l_finger_tip_joint" type="fixed">
    <origin xyz="0 0.01725 0.1127" rpy="0 0 0"/>
    <parent link="r_gripper_l_finger"/>
    <child link="r_gripper_l_finger_tip"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="r_gripper_r_finger_tip_joint" type="fixed">
    <origin xyz="0 -0.01725 0.1127" rpy="0 0 0"/>
    <parent link="r_gripper_r_finger"/>
    <child link="r_gripper_r_finger_tip"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="right_gripper_base" type="fixed">
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
    <parent link="right_hand"/>
    <child link="right_gripper_base"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="right_endpoint" type="fixed">
    <origin xyz="0 0 0.13269999999999998" rpy="0 -1.5707963267948966 0"/>
    <parent link="right_gripper_base"/>
    <child link="right_gripper"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="r_gripper_l_finger_joint" type="prismatic">
    <origin xyz="0 -0.0014999999999999996 0.02" rpy="0 0 0"/>
    <parent link="right_gripper_base"/>
    <child link="r_gripper_l_finger"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.020833" effort="20" velocity="5"/>
    <dynamics damping="0.7" friction="0"/>
  </joint>
  <joint name="r_gripper_r_finger_joint" type="prismatic">
    <origin xyz="0 0.0014999999999999996 0.02" rpy="0 0 0"/>
    <parent link="right_gripper_base"/>
    <child link="r_gripper_r_finger"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.020833" upper="0" effort="20" velocity="5"/>
    <dynamics damping="0.7" friction="0"/>
    <mimic joint="r_gripper_l_finger_joint" multiplier="-1"/>
  </joint>
</robot>