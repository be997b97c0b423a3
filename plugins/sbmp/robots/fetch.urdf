<!-- fetch: kinematics of the robot's public description; each collision mesh replaced by one to
     three boxes, cylinders or capsules enclosing its convex hull (examples/describe_robot.rs). -->
<robot name="fetch">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.000618 -0.000017 0.179457" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.287185" length="0.358913"/>
      </geometry>
    </collision>
  </link>
  <link name="r_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="-1.570796 -1.570796 0"/>
      <geometry>
        <capsule radius="0.060326" length="0.000001"/>
      </geometry>
    </collision>
  </link>
  <link name="l_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="-1.570796 -1.570796 0"/>
      <geometry>
        <capsule radius="0.060326" length="0.000001"/>
      </geometry>
    </collision>
  </link>
  <link name="torso_lift_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.006809 0 0.351015" rpy="0 0 0"/>
      <geometry>
        <box size="0.35681 0.341677 0.50398"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.042541 0 0.064515" rpy="0 0 0"/>
      <geometry>
        <box size="0.285347 0.341678 0.072031"/>
      </geometry>
    </collision>
  </link>
  <link name="shoulder_pan_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.040159 0.015394 -0.002028" rpy="-3.120513 0.177093 2.806096"/>
      <geometry>
        <box size="0.033776 0.097021 0.100965"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.019418 0.006935 -0.004753" rpy="2.817108 -1.328073 3.141593"/>
      <geometry>
        <cylinder radius="0.069606" length="0.019052"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.079236 -0.025436 0.042204" rpy="-1.334876 0.039615 -1.858415"/>
      <geometry>
        <box size="0.106953 0.161164 0.213528"/>
      </geometry>
    </collision>
  </link>
  <link name="shoulder_lift_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.049093 0.054965 0.000035" rpy="0 1.570796 0"/>
      <geometry>
        <cylinder radius="0.041551" length="0.021815"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.023363 0.027625 0.000256" rpy="1.580697 0.006498 -1.809904"/>
      <geometry>
        <box size="0.106887 0.119707 0.155244"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.133841 0.001549 0.000138" rpy="2.894509 -1.56766 3.141593"/>
      <geometry>
        <cylinder radius="0.059239" length="0.097993"/>
      </geometry>
    </collision>
  </link>
  <link name="upperarm_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.005029 -0.004636 0" rpy="0.142887 1.570796 0"/>
      <geometry>
        <cylinder radius="0.057" length="0.101197"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.104765 -0.025075 0" rpy="-0.256272 -1.570796 0"/>
      <geometry>
        <cylinder radius="0.060978" length="0.17192"/>
      </geometry>
    </collision>
  </link>
  <link name="elbow_flex_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.133598 -0.000344 0.000008" rpy="0.335101 1.570608 0"/>
      <geometry>
        <cylinder radius="0.059267" length="0.092873"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.028053 0.029581 -0.000562" rpy="1.600231 0.023582 -1.86427"/>
      <geometry>
        <box size="0.107412 0.107439 0.1477"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.041019 0.058 -0.000002" rpy="0 1.570796 0"/>
      <geometry>
        <cylinder radius="0.037718" length="0.021963"/>
      </geometry>
    </collision>
  </link>
  <link name="forearm_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.07616 -0.045886 -0.00028" rpy="2.042017 1.564708 1.570796"/>
      <geometry>
        <cylinder radius="0.055059" length="0.205766"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.017643 0.002513 -0.000006" rpy="-2.111498 -1.567738 1.570796"/>
      <geometry>
        <cylinder radius="0.055193" length="0.018166"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.013776 0.024044 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.036449 0.055913 0.103704"/>
      </geometry>
    </collision>
  </link>
  <link name="wrist_flex_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.03225 0.0065 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.168501 0.121001 0.104001"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.039231 0.052199 -0.00086" rpy="-2.070015 -1.478571 1.570796"/>
      <geometry>
        <cylinder radius="0.048013" length="0.026259"/>
      </geometry>
    </collision>
  </link>
  <link name="wrist_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.00175 0 0" rpy="0 1.570796 0"/>
      <geometry>
        <cylinder radius="0.052001" length="0.042501"/>
      </geometry>
    </collision>
  </link>
  <link name="gripper_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.093 0 -0.000129" rpy="0 0 0"/>
      <geometry>
        <box size="0.12195 0.126076 0.079459"/>
      </geometry>
    </collision>
  </link>
  <link name="r_gripper_finger_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.001 -0.008575 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.060001 0.014301 0.026301"/>
      </geometry>
    </collision>
  </link>
  <link name="l_gripper_finger_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="0.001 0.008575 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.060001 0.014301 0.026301"/>
      </geometry>
    </collision>
  </link>
  <link name="estop_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.008319 -0.000761 0.012433" rpy="2.811557 -0.380148 2.868886"/>
      <geometry>
        <box size="0.009101 0.028682 0.035917"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.004848 -0.005064 0.00936" rpy="2.827104 -0.303513 2.845841"/>
      <geometry>
        <box size="0.022091 0.03198 0.042991"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.01622 -0.008588 0.004218" rpy="-2.845757 0.322744 -0.287125"/>
      <geometry>
        <box size="0.004569 0.020016 0.039402"/>
      </geometry>
    </collision>
  </link>
  <link name="laser_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.026033 -0.000148 0.053157" rpy="0.290452 1.448035 -2.871675"/>
      <geometry>
        <box size="0.01989 0.038117 0.043756"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.000429 0.002935 0.046954" rpy="0.092076 1.508998 -1.570796"/>
      <geometry>
        <cylinder radius="0.00885" length="0.026116"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.014937 0.009329 0.041496" rpy="2.046562 -0.633759 1.570796"/>
      <geometry>
        <cylinder radius="0.009448" length="0.029706"/>
      </geometry>
    </collision>
  </link>
  <link name="torso_fixed_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <origin xyz="-0.100176 0 0.212368" rpy="0 -0.000001 3.141592"/>
      <geometry>
        <box size="0.136223 0.310701 0.461876"/>
      </geometry>
    </collision>
  </link>
  <joint name="r_wheel_joint" type="continuous">
    <origin xyz="0.0012914 -0.18738 0.055325" rpy="-0.00000000000000006123 0 0"/>
    <parent link="base_link"/>
    <child link="r_wheel_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0" effort="8.85" velocity="17.4"/>
  </joint>
  <joint name="l_wheel_joint" type="continuous">
    <origin xyz="0.0012914 0.18738 0.055325" rpy="-0.00000000000000006123 0 0"/>
    <parent link="base_link"/>
    <child link="l_wheel_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0" effort="8.85" velocity="17.4"/>
  </joint>
  <joint name="torso_lift_joint" type="prismatic">
    <origin xyz="-0.086875 0 0.37743" rpy="-0.00000000000000006123 0 0"/>
    <parent link="base_link"/>
    <child link="torso_lift_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.38615" effort="450" velocity="0.1"/>
    <dynamics damping="100" friction="0"/>
  </joint>
  <joint name="shoulder_pan_joint" type="revolute">
    <origin xyz="0.119525 0 0.34858" rpy="0 0 0"/>
    <parent link="torso_lift_link"/>
    <child link="shoulder_pan_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.6056" upper="1.6056" effort="33.82" velocity="1.256"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <origin xyz="0.117 0 0.0599999999999999" rpy="0 0 0"/>
    <parent link="shoulder_pan_link"/>
    <child link="shoulder_lift_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.221" upper="1.518" effort="131.76" velocity="1.454"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="upperarm_roll_joint" type="continuous">
    <origin xyz="0.219 0 0" rpy="0 0 0"/>
    <parent link="shoulder_lift_link"/>
    <child link="upperarm_roll_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="76.94" velocity="1.571"/>
    <dynamics damping="5" friction="0"/>
  </joint>
  <joint name="elbow_flex_joint" type="revolute">
    <origin xyz="0.133 0 0" rpy="0 0 0"/>
    <parent link="upperarm_roll_link"/>
    <child link="elbow_flex_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.251" upper="2.251" effort="66.18" velocity="1.521"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="forearm_roll_joint" type="continuous">
    <origin xyz="0.197 0 0" rpy="0 0 0"/>
    <parent link="elbow_flex_link"/>
    <child link="forearm_roll_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="29.35" velocity="1.571"/>
    <dynamics damping="5" friction="0"/>
  </joint>
  <joint name="wrist_flex_joint" type="revolute">
    <origin xyz="0.1245 0 0" rpy="0 0 0"/>
    <parent link="forearm_roll_link"/>
    <child link="wrist_flex_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.16" upper="2.16" effort="25.7" velocity="2.268"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <joint name="wrist_roll_joint" type="continuous">
    <origin xyz="0.1385 0 0" rpy="0 0 0"/>
    <parent link="wrist_flex_link"/>
    <child link="wrist_roll_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0" effort="7.36" velocity="2.268"/>
    <dynamics damping="5" friction="0"/>
  </joint>
  <joint name="gripper_axis" type="fixed">
    <origin xyz="0.16645 0 0" rpy="0 0 0"/>
    <parent link="wrist_roll_link"/>
    <child link="gripper_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="r_gripper_finger_joint" type="prismatic">
    <origin xyz="0 0.015425 0" rpy="0 0 0"/>
    <parent link="gripper_link"/>
    <child link="r_gripper_finger_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.05" effort="60" velocity="0.05"/>
    <dynamics damping="100" friction="0"/>
  </joint>
  <joint name="l_gripper_finger_joint" type="prismatic">
    <origin xyz="0 -0.015425 0" rpy="0 0 0"/>
    <parent link="gripper_link"/>
    <child link="l_gripper_finger_link"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.05" effort="60" velocity="0.05"/>
    <dynamics damping="100" friction="0"/>
  </joint>
  <joint name="estop_joint" type="fixed">
    <origin xyz="-0.12465 0.23892 0.31127" rpy="1.5708 0 0"/>
    <parent link="base_link"/>
    <child link="estop_link"/>
    <axis xyz="0 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="laser_joint" type="fixed">
    <origin xyz="0.235 0 0.2878" rpy="3.14159265359 0 0"/>
    <parent link="base_link"/>
    <child link="laser_link"/>
    <axis xyz="0 0 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
  <joint name="torso_fixed_joint" type="fixed">
    <origin xyz="-0.086875 0 0.377425" rpy="-0.0000000000000000612303176911189 0 0"/>
    <parent link="base_link"/>
    <child link="torso_fixed_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/>
  </joint>
</robot>