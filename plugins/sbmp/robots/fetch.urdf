<!-- fetch: kinematics of the robot's public description; each collision mesh replaced by the
     smallest enclosing box, cylinder or capsule of its convex hull (examples/describe_robot.rs). -->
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
      <origin xyz="-0.024893 0 0.315752" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.19649" length="0.574505"/>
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
      <origin xyz="0.062745 -0.01125 0.036247" rpy="0 0 0"/>
      <geometry>
        <box size="0.229492 0.126501 0.168494"/>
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
      <origin xyz="0.056 0.00925 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.232001 0.122501 0.119343"/>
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
      <origin xyz="0.0685 -0.00925 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.233001 0.122501 0.104001"/>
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
      <origin xyz="0.057 0.00925 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.218001 0.122501 0.104001"/>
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
      <origin xyz="0.061472 -0.042086 -0.000026" rpy="-0.989433 1.570181 -1.570796"/>
      <geometry>
        <capsule radius="0.059769" length="0.15381"/>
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
      <origin xyz="0.002754 -0.004649 0.00993" rpy="-0.173232 0.419676 -1.570796"/>
      <geometry>
        <cylinder radius="0.017681" length="0.04306"/>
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
      <origin xyz="-0.009253 -0.000386 0.050646" rpy="1.616713 -0.118236 3.126862"/>
      <geometry>
        <box size="0.077518 0.021337 0.038239"/>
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
      <origin xyz="-0.100176 0 0.212368" rpy="1.571425 -1.570796 -0.000629"/>
      <geometry>
        <box size="0.461876 0.136223 0.310701"/>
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