<!-- baxter: kinematics of the robot's public description; each collision mesh replaced by the
     smallest enclosing box, cylinder or capsule of its convex hull (examples/describe_robot.rs). -->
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
      <origin xyz="-0.009512 0 0.406862" rpy="0 0 0"/>
      <geometry>
        <box size="0.418975 0.671977 0.936776"/>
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
      <origin xyz="-0.00001 -0.010732 -0.030238" rpy="-1.577268 -0.261277 1.598687"/>
      <geometry>
        <box size="0.197791 0.058011 0.271229"/>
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
      <origin xyz="0.020196 0.000059 0.169076" rpy="0 0 0"/>
      <geometry>
        <box size="0.224529 0.158614 0.313405"/>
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
      <origin xyz="0.011288 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.16076 0.139417 0.189295"/>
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
      <origin xyz="-0.006732 -0.000012 0.152781" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.079179" length="0.341834"/>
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
      <origin xyz="0.054598 -0.001604 0.0015" rpy="0 0 0"/>
      <geometry>
        <box size="0.227306 0.121435 0.168282"/>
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
      <origin xyz="0.020196 0.000059 0.169076" rpy="0 0 0"/>
      <geometry>
        <box size="0.224529 0.158614 0.313405"/>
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
      <origin xyz="0.011288 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.16076 0.139417 0.189295"/>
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
      <origin xyz="-0.006732 -0.000012 0.152781" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.079179" length="0.341834"/>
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
      <origin xyz="0.054598 -0.001604 0.0015" rpy="0 0 0"/>
      <geometry>
        <box size="0.227306 0.121435 0.168282"/>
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
      <origin xyz="-0.042197 -0.000004 -0.490853" rpy="0 0 0"/>
      <geometry>
        <box size="0.914373 0.822802 0.866656"/>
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
      <origin xyz="-0.005669 0 -0.000827" rpy="1.570796 0 3.141593"/>
      <geometry>
        <box size="0.06592 0.053379 0.105516"/>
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
      <origin xyz="-0.002869 -0.002375 0.056003" rpy="0 0 -3.141593"/>
      <geometry>
        <box size="0.014729 0.051206 0.112015"/>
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
      <origin xyz="0.002869 0.002375 0.056003" rpy="0 0 0"/>
      <geometry>
        <box size="0.014729 0.051206 0.112015"/>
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
      <origin xyz="-0.005669 0 -0.000827" rpy="1.570796 0 3.141593"/>
      <geometry>
        <box size="0.06592 0.053379 0.105516"/>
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
      <origin xyz="-0.002869 -0.002375 0.056003" rpy="0 0 -3.141593"/>
      <geometry>
        <box size="0.014729 0.051206 0.112015"/>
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
      <origin xyz="0.002869 0.002375 0.056003" rpy="0 0 0"/>
      <geometry>
        <box size="0.014729 0.051206 0.112015"/>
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