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
      <origin xyz="-0.008332 0 0.172669" rpy="0 0 0"/>
      <geometry>
        <box size="0.416615 0.671977 0.468388"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.01935 0 0.523959" rpy="0 0 0"/>
      <geometry>
        <box size="0.399301 0.499182 0.234194"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.000913 0 0.758153" rpy="0 0 0"/>
      <geometry>
        <box size="0.317071 0.323417 0.234194"/>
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
      <origin xyz="0 0 -0.058985" rpy="-3.141587 0 1.570796"/>
      <geometry>
        <cylinder radius="0.052523" length="0.01297"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.000868 -0.000032 -0.042775" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.066075" length="0.019454"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.002119 0 0.002616" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.076818" length="0.071329"/>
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
      <origin xyz="-0.000002 -0.013543 -0.019729" rpy="1.54621 1.309552 1.573959"/>
      <geometry>
        <box size="0.036291 0.197939 0.271323"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.000366 -0.007361 -0.042467" rpy="1.543038 1.309494 1.574458"/>
      <geometry>
        <box size="0.010916 0.142715 0.204529"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.000219 -0.004555 -0.052963" rpy="1.546622 1.309233 1.572324"/>
      <geometry>
        <box size="0.010897 0.075292 0.124389"/>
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
      <origin xyz="-0.057745 -0.000514 0.175029" rpy="0.001445 -0.022199 0.021656"/>
      <geometry>
        <box size="0.059497 0.185044 0.288446"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.037219 0 0.200163" rpy="0 0 0"/>
      <geometry>
        <box size="0.139612 0.281717 0.337665"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.120986 -0.000022 0.29969" rpy="0 1.570796 0"/>
      <geometry>
        <cylinder radius="0.143886" length="0.027923"/>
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
      <origin xyz="-0.06089 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.024222 0.105998 0.195001"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.035994 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.169548 0.152362 0.195001"/>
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
      <origin xyz="0.005226 -0.064377 0.161274" rpy="0 0 0"/>
      <geometry>
        <box size="0.173916 0.029741 0.297801"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.01885 -0.000021 0.1688" rpy="0.014926 -0.000966 1.563829"/>
      <geometry>
        <box size="0.100415 0.224462 0.315546"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.005103 0.064496 0.161219" rpy="0 0 0"/>
      <geometry>
        <box size="0.173523 0.029741 0.29769"/>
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
      <origin xyz="-0.059044 0.000007 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.020095 0.097325 0.186773"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.011288 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.12057 0.139162 0.189295"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.08162 0 0" rpy="0 1.570796 0"/>
      <geometry>
        <cylinder radius="0.08476" length="0.020095"/>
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
      <origin xyz="-0.006732 -0.000012 0.09937" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.079179" length="0.235011"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.001949 -0.00192 0.259604" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.06589" length="0.085459"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.009831 -0.006566 0.313016" rpy="0 0 0"/>
      <geometry>
        <box size="0.083702 0.059105 0.021365"/>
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
      <origin xyz="0.026184 -0.001604 0.0015" rpy="0 0 0"/>
      <geometry>
        <box size="0.170479 0.121435 0.168282"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.132734 -0.002455 0.000583" rpy="0 1.570796 0"/>
      <geometry>
        <cylinder radius="0.072753" length="0.04262"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.161147 -0.002055 0.000094" rpy="0 1.570796 0"/>
      <geometry>
        <cylinder radius="0.06176" length="0.014207"/>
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
      <origin xyz="-0.000004 0 0.069798" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.056492" length="0.031929"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.004405 0.000013 0.104388" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.052053" length="0.037251"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.019664 0.000004 0.130995" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.039607" length="0.015965"/>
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
      <origin xyz="-0.057745 -0.000514 0.175029" rpy="0.001445 -0.022199 0.021656"/>
      <geometry>
        <box size="0.059497 0.185044 0.288446"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.037219 0 0.200163" rpy="0 0 0"/>
      <geometry>
        <box size="0.139612 0.281717 0.337665"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.120986 -0.000022 0.29969" rpy="0 1.570796 0"/>
      <geometry>
        <cylinder radius="0.143886" length="0.027923"/>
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
      <origin xyz="-0.06089 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.024222 0.105998 0.195001"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.035994 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.169548 0.152362 0.195001"/>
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
      <origin xyz="0.005226 -0.064377 0.161274" rpy="0 0 0"/>
      <geometry>
        <box size="0.173916 0.029741 0.297801"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.01885 -0.000021 0.1688" rpy="0.014926 -0.000966 1.563829"/>
      <geometry>
        <box size="0.100415 0.224462 0.315546"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.005103 0.064496 0.161219" rpy="0 0 0"/>
      <geometry>
        <box size="0.173523 0.029741 0.29769"/>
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
      <origin xyz="-0.059044 0.000007 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.020095 0.097325 0.186773"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.011288 0 0" rpy="0 0 0"/>
      <geometry>
        <box size="0.12057 0.139162 0.189295"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.08162 0 0" rpy="0 1.570796 0"/>
      <geometry>
        <cylinder radius="0.08476" length="0.020095"/>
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
      <origin xyz="-0.006732 -0.000012 0.09937" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.079179" length="0.235011"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.001949 -0.00192 0.259604" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.06589" length="0.085459"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.009831 -0.006566 0.313016" rpy="0 0 0"/>
      <geometry>
        <box size="0.083702 0.059105 0.021365"/>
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
      <origin xyz="0.026184 -0.001604 0.0015" rpy="0 0 0"/>
      <geometry>
        <box size="0.170479 0.121435 0.168282"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.132734 -0.002455 0.000583" rpy="0 1.570796 0"/>
      <geometry>
        <cylinder radius="0.072753" length="0.04262"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.161147 -0.002055 0.000094" rpy="0 1.570796 0"/>
      <geometry>
        <cylinder radius="0.06176" length="0.014207"/>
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
      <origin xyz="-0.000004 0 0.069798" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.056492" length="0.031929"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.004405 0.000013 0.104388" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.052053" length="0.037251"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.019664 0.000004 0.130995" rpy="0 0 -1.570796"/>
      <geometry>
        <cylinder radius="0.039607" length="0.015965"/>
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
      <origin xyz="-0.042197 -0.000004 -0.707516" rpy="0 0 0"/>
      <geometry>
        <box size="0.914373 0.822802 0.433328"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.033588 0 -0.382521" rpy="0 0 0"/>
      <geometry>
        <box size="0.738446 0.702771 0.216664"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.018206 0 -0.165857" rpy="0 0 0"/>
      <geometry>
        <box size="0.553068 0.53226 0.216664"/>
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
      <origin xyz="-0.005788 0 -0.015839" rpy="1.570796 0 3.141593"/>
      <geometry>
        <box size="0.065682 0.023354 0.105516"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.002701 0 0.004177" rpy="1.570796 0 3.141593"/>
      <geometry>
        <box size="0.059985 0.016681 0.103221"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.001425 0 0.01919" rpy="1.570796 0 3.141593"/>
      <geometry>
        <box size="0.051589 0.013345 0.100122"/>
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
      <origin xyz="-0.002869 -0.00279 0.020999" rpy="0 0 -3.141593"/>
      <geometry>
        <box size="0.014729 0.050376 0.042006"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.002097 0.003419 0.059504" rpy="0 0 -3.141593"/>
      <geometry>
        <box size="0.013185 0.038821 0.035005"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.001006 0.010527 0.094509" rpy="0 0 -3.141593"/>
      <geometry>
        <box size="0.011001 0.025402 0.035005"/>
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
      <origin xyz="0.000077 0.000052 -0.014894" rpy="0 0 3.141593"/>
      <geometry>
        <box size="0.020495 0.001687 0.03595"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.000051 -0.001915 -0.014863" rpy="0 0 3.141593"/>
      <geometry>
        <box size="0.030694 0.002249 0.036012"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.0001 -0.00557 -0.014863" rpy="0 0 3.141593"/>
      <geometry>
        <box size="0.040406 0.00506 0.036011"/>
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
      <origin xyz="0.002869 0.00279 0.020999" rpy="0 0 0"/>
      <geometry>
        <box size="0.014729 0.050376 0.042006"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.002097 -0.003419 0.059504" rpy="0 0 0"/>
      <geometry>
        <box size="0.013185 0.038821 0.035005"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.001006 -0.010527 0.094509" rpy="0 0 0"/>
      <geometry>
        <box size="0.011001 0.025402 0.035005"/>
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
      <origin xyz="-0.000077 -0.000052 -0.014894" rpy="0 0 0"/>
      <geometry>
        <box size="0.020495 0.001687 0.03595"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.000051 0.001915 -0.014863" rpy="0 0 0"/>
      <geometry>
        <box size="0.030694 0.002249 0.036012"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.0001 0.00557 -0.014863" rpy="0 0 0"/>
      <geometry>
        <box size="0.040406 0.00506 0.036011"/>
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
      <origin xyz="-0.005788 0 -0.015839" rpy="1.570796 0 3.141593"/>
      <geometry>
        <box size="0.065682 0.023354 0.105516"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.002701 0 0.004177" rpy="1.570796 0 3.141593"/>
      <geometry>
        <box size="0.059985 0.016681 0.103221"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.001425 0 0.01919" rpy="1.570796 0 3.141593"/>
      <geometry>
        <box size="0.051589 0.013345 0.100122"/>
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
      <origin xyz="-0.002869 -0.00279 0.020999" rpy="0 0 -3.141593"/>
      <geometry>
        <box size="0.014729 0.050376 0.042006"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.002097 0.003419 0.059504" rpy="0 0 -3.141593"/>
      <geometry>
        <box size="0.013185 0.038821 0.035005"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.001006 0.010527 0.094509" rpy="0 0 -3.141593"/>
      <geometry>
        <box size="0.011001 0.025402 0.035005"/>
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
      <origin xyz="-0.000243 -0.003279 -0.01486" rpy="0 0 3.141593"/>
      <geometry>
        <box size="0.014166 0.008347 0.036037"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.000242 -0.008495 -0.01451" rpy="0 0 3.141593"/>
      <geometry>
        <box size="0.011473 0.002087 0.034301"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="-0.000243 -0.009886 -0.014438" rpy="0 0 3.141593"/>
      <geometry>
        <box size="0.006227 0.000696 0.030272"/>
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
      <origin xyz="0.002869 0.00279 0.020999" rpy="0 0 0"/>
      <geometry>
        <box size="0.014729 0.050376 0.042006"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.002097 -0.003419 0.059504" rpy="0 0 0"/>
      <geometry>
        <box size="0.013185 0.038821 0.035005"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.001006 -0.010527 0.094509" rpy="0 0 0"/>
      <geometry>
        <box size="0.011001 0.025402 0.035005"/>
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
      <origin xyz="0.000243 0.003279 -0.01486" rpy="0 0 0"/>
      <geometry>
        <box size="0.014166 0.008347 0.036037"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.000242 0.008495 -0.01451" rpy="0 0 0"/>
      <geometry>
        <box size="0.011473 0.002087 0.034301"/>
      </geometry>
    </collision>
    <collision>
      <origin xyz="0.000243 0.009886 -0.014438" rpy="0 0 0"/>
      <geometry>
        <box size="0.006227 0.000696 0.030272"/>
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