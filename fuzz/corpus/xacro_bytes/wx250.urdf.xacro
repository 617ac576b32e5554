<?xml version="1.0"?>
<!-- The kinematics of the Interbotix WidowX-250 (../shared/robots/wx250/wx250.urdf), written
     here as macros from its published dimensions: a revolute joint and a link per macro call,
     the gripper's fixed frames, jaw and fingers. Meshes only with meshes:=true (they are read
     from the package folder in ../shared/robots/wx250, which the caller names). -->
<robot name="wx250" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="robot_name" default="wx250"/>
  <xacro:arg name="meshes" default="false"/>

  <xacro:property name="ns" value="$(arg robot_name)/"/>
  <xacro:property name="meshes" value="$(arg meshes)"/>
  <xacro:property name="mm" value="0.001"/>
  <xacro:property name="turn" value="${pi}"/>
  <!-- The stops of a full turn joint: a hundredth of a milliradian inside ±π. -->
  <xacro:property name="full" value="${turn - 1e-5}"/>
  <xacro:property name="mesh_dir" value="package://interbotix_xsarm_descriptions/meshes/wx250_meshes"/>

  <xacro:macro name="part" params="name mesh:='' *placement">
    <link name="${ns}${name}">
      <xacro:if value="${meshes and mesh != ''}">
        <visual>
          <xacro:insert_block name="placement"/>
          <geometry><mesh filename="${mesh_dir}/wx250_${mesh}.stl" scale="${mm} ${mm} ${mm}"/></geometry>
        </visual>
      </xacro:if>
      <inertial>
        <mass value="${mass}"/>
        <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
      </inertial>
    </link>
  </xacro:macro>

  <xacro:macro name="drive" params="name parent child axis type:=revolute lower:=${-full} upper:=${full} effort:=1 speed:=${turn} *origin">
    <joint name="${name}" type="${type}">
      <axis xyz="${axis}"/>
      <xacro:if value="${type == 'continuous'}"><limit effort="${effort}" velocity="${speed}"/></xacro:if>
      <xacro:unless value="${type == 'continuous'}">
        <limit effort="${effort}" lower="${lower}" upper="${upper}" velocity="${speed}"/>
      </xacro:unless>
      <xacro:insert_block name="origin"/>
      <parent link="${ns}${parent}"/>
      <child link="${ns}${child}"/>
    </joint>
  </xacro:macro>

  <xacro:macro name="rigid" params="name parent child x">
    <joint name="${name}" type="fixed">
      <xacro:element xacro:name="origin" rpy="0 0 0">
        <xacro:attribute name="xyz" value="${x} 0 0"/>
      </xacro:element>
      <parent link="${ns}${parent}"/>
      <child link="${ns}${child}"/>
    </joint>
  </xacro:macro>

  <!-- The quarter turn every mesh of the arm is placed with. -->
  <xacro:property name="quarter">
    <origin rpy="0 0 ${turn / 2}" xyz="0 0 0"/>
  </xacro:property>

  <xacro:property name="mass" value="0.1"/>
  <xacro:part name="base_link" mesh="1_base"><xacro:insert_block name="quarter"/></xacro:part>
  <xacro:drive name="waist" parent="base_link" child="shoulder_link" axis="0 0 1" effort="10">
    <origin rpy="0 0 0" xyz="0 0 ${72 * mm}"/>
  </xacro:drive>
  <xacro:part name="shoulder_link" mesh="2_shoulder"><origin rpy="0 0 ${turn / 2}" xyz="0 0 ${-3 * mm}"/></xacro:part>
  <xacro:drive name="shoulder" parent="shoulder_link" child="upper_arm_link" axis="0 1 0"
               lower="${radians(-108)}" upper="${radians(114)}" effort="20">
    <origin rpy="0 0 0" xyz="0 0 ${38.65 * mm}"/>
  </xacro:drive>
  <xacro:part name="upper_arm_link" mesh="3_upper_arm"><xacro:insert_block name="quarter"/></xacro:part>
  <xacro:drive name="elbow" parent="upper_arm_link" child="forearm_link" axis="0 1 0"
               lower="${radians(-123)}" upper="${radians(92)}" effort="15">
    <origin rpy="0 0 0" xyz="${49.75 * mm} 0 ${250 * mm}"/>
  </xacro:drive>
  <xacro:part name="forearm_link" mesh="4_forearm"><xacro:insert_block name="quarter"/></xacro:part>
  <xacro:drive name="wrist_angle" parent="forearm_link" child="wrist_link" axis="0 1 0"
               lower="${radians(-100)}" upper="${radians(123)}" effort="5">
    <origin rpy="0 0 0" xyz="${250 * mm} 0 0"/>
  </xacro:drive>
  <xacro:part name="wrist_link" mesh="5_wrist"><xacro:insert_block name="quarter"/></xacro:part>
  <xacro:drive name="wrist_rotate" parent="wrist_link" child="gripper_link" axis="1 0 0">
    <origin rpy="0 0 0" xyz="${65 * mm} 0 0"/>
  </xacro:drive>
  <xacro:part name="gripper_link" mesh="6_gripper"><origin rpy="0 0 ${turn / 2}" xyz="${-20 * mm} 0 0"/></xacro:part>

  <xacro:property name="mass" value="0.001"/>
  <xacro:rigid name="ee_arm" parent="gripper_link" child="ee_arm_link" x="${43 * mm}"/>
  <xacro:part name="ee_arm_link"><origin/></xacro:part>
  <xacro:drive name="gripper" parent="ee_arm_link" child="gripper_prop_link" axis="1 0 0" type="continuous">
    <origin rpy="0 0 0" xyz="${5.5 * mm} 0 0"/>
  </xacro:drive>
  <xacro:part name="gripper_prop_link" mesh="7_gripper_prop"><origin rpy="0 0 ${turn / 2}" xyz="${-68.5 * mm} 0 0"/></xacro:part>
  <xacro:rigid name="gripper_bar" parent="ee_arm_link" child="gripper_bar_link" x="0"/>
  <xacro:part name="gripper_bar_link" mesh="8_gripper_bar"><origin rpy="0 0 ${turn / 2}" xyz="${-63 * mm} 0 0"/></xacro:part>
  <xacro:rigid name="ee_bar" parent="gripper_bar_link" child="fingers_link" x="${23 * mm}"/>
  <xacro:part name="fingers_link"><origin/></xacro:part>

  <xacro:macro name="finger" params="side sign">
    <joint name="${side}_finger" type="prismatic">
      <axis xyz="0 1 0"/>
      <xacro:if value="${sign > 0}"><limit effort="5" lower="${15 * mm}" upper="${37 * mm}" velocity="1"/></xacro:if>
      <xacro:if value="${sign &lt; 0}">
        <limit effort="5" lower="${-37 * mm}" upper="${-15 * mm}" velocity="1"/>
        <mimic joint="left_finger" multiplier="-1" offset="0"/>
      </xacro:if>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <parent link="${ns}fingers_link"/>
      <child link="${ns}${side}_finger_link"/>
    </joint>
    <xacro:part name="${side}_finger_link" mesh="9_gripper_finger">
      <origin rpy="${turn if sign > 0 else 0} ${turn} 0" xyz="0 ${sign * 5 * mm} 0"/>
    </xacro:part>
  </xacro:macro>
  <xacro:finger side="left" sign="1"/>
  <xacro:finger side="right" sign="-1"/>
  <xacro:rigid name="ee_gripper" parent="fingers_link" child="ee_gripper_link" x="${27.575 * mm}"/>
  <xacro:part name="ee_gripper_link"><origin/></xacro:part>
</robot>
