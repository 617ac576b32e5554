<?xml version="1.0" ?>
<robot name="wx250">
  <link name="wx250/base_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
  <joint name="waist" type="revolute">
    <axis xyz="0 0 1"/>
    <limit effort="10" lower="-3.141582653589793" upper="3.141582653589793" velocity="3.141592653589793"/>
    <origin rpy="0 0 0" xyz="0 0 0.07200000000000001"/>
    <parent link="wx250/base_link"/>
    <child link="wx250/shoulder_link"/>
  </joint>
  <link name="wx250/shoulder_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <axis xyz="0 1 0"/>
    <limit effort="20" lower="-1.8849555921538759" upper="1.9896753472735358" velocity="3.141592653589793"/>
    <origin rpy="0 0 0" xyz="0 0 0.03865"/>
    <parent link="wx250/shoulder_link"/>
    <child link="wx250/upper_arm_link"/>
  </joint>
  <link name="wx250/upper_arm_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <axis xyz="0 1 0"/>
    <limit effort="15" lower="-2.1467549799530254" upper="1.6057029118347832" velocity="3.141592653589793"/>
    <origin rpy="0 0 0" xyz="0.04975 0 0.25"/>
    <parent link="wx250/upper_arm_link"/>
    <child link="wx250/forearm_link"/>
  </joint>
  <link name="wx250/forearm_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
  <joint name="wrist_angle" type="revolute">
    <axis xyz="0 1 0"/>
    <limit effort="5" lower="-1.7453292519943295" upper="2.1467549799530254" velocity="3.141592653589793"/>
    <origin rpy="0 0 0" xyz="0.25 0 0"/>
    <parent link="wx250/forearm_link"/>
    <child link="wx250/wrist_link"/>
  </joint>
  <link name="wx250/wrist_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
  <joint name="wrist_rotate" type="revolute">
    <axis xyz="1 0 0"/>
    <limit effort="1" lower="-3.141582653589793" upper="3.141582653589793" velocity="3.141592653589793"/>
    <origin rpy="0 0 0" xyz="0.065 0 0"/>
    <parent link="wx250/wrist_link"/>
    <child link="wx250/gripper_link"/>
  </joint>
  <link name="wx250/gripper_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
  <joint name="ee_arm" type="fixed">
    <origin rpy="0 0 0" xyz="0.043000000000000003 0 0">
    </origin>
    <parent link="wx250/gripper_link"/>
    <child link="wx250/ee_arm_link"/>
  </joint>
  <link name="wx250/ee_arm_link">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
  <joint name="gripper" type="continuous">
    <axis xyz="1 0 0"/>
    <limit effort="1" velocity="3.141592653589793"/>
    <origin rpy="0 0 0" xyz="0.0055 0 0"/>
    <parent link="wx250/ee_arm_link"/>
    <child link="wx250/gripper_prop_link"/>
  </joint>
  <link name="wx250/gripper_prop_link">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
  <joint name="gripper_bar" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 0">
    </origin>
    <parent link="wx250/ee_arm_link"/>
    <child link="wx250/gripper_bar_link"/>
  </joint>
  <link name="wx250/gripper_bar_link">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
  <joint name="ee_bar" type="fixed">
    <origin rpy="0 0 0" xyz="0.023 0 0">
    </origin>
    <parent link="wx250/gripper_bar_link"/>
    <child link="wx250/fingers_link"/>
  </joint>
  <link name="wx250/fingers_link">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
  <joint name="left_finger" type="prismatic">
    <axis xyz="0 1 0"/>
    <limit effort="5" lower="0.015" upper="0.037" velocity="1"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <parent link="wx250/fingers_link"/>
    <child link="wx250/left_finger_link"/>
  </joint>
  <link name="wx250/left_finger_link">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
  <joint name="right_finger" type="prismatic">
    <axis xyz="0 1 0"/>
    <limit effort="5" lower="-0.037" upper="-0.015" velocity="1"/>
    <mimic joint="left_finger" multiplier="-1" offset="0"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <parent link="wx250/fingers_link"/>
    <child link="wx250/right_finger_link"/>
  </joint>
  <link name="wx250/right_finger_link">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
  <joint name="ee_gripper" type="fixed">
    <origin rpy="0 0 0" xyz="0.027575 0 0">
    </origin>
    <parent link="wx250/fingers_link"/>
    <child link="wx250/ee_gripper_link"/>
  </joint>
  <link name="wx250/ee_gripper_link">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
  </link>
</robot>
