<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <!-- A segment: a link and a fixed joint, its origin a block. -->
  <xacro:macro name="segment" params="name parent length:=1.5 *origin">
    <link name="${name}" length="${length}"/>
    <joint name="${name}_joint" type="fixed">
      <parent link="${parent}"/>
      <child link="${name}"/>
      <xacro:insert_block name="origin"/>
    </joint>
  </xacro:macro>

  <xacro:macro name="holder" params="name *origin **content">
    <link name="${name}">
      <xacro:insert_block name="content"/>
    </link>
    <frame of="${name}"><xacro:insert_block name="origin"/></frame>
  </xacro:macro>

  <!-- ^ takes a parameter from the caller's scope, ^| with a default. -->
  <xacro:macro name="forwarding" params="span:=^ missing:=^|5 also:=^|${span + 1}">
    <forwarded span="${span}" missing="${missing}" also="${also}"/>
  </xacro:macro>

  <!-- Recursion through xacro:if. -->
  <xacro:macro name="tree" params="depth">
    <node depth="${depth}"/>
    <xacro:if value="${depth > 0}">
      <xacro:tree depth="${depth - 1}"/>
    </xacro:if>
  </xacro:macro>

  <xacro:macro name="scoped" params="">
    <xacro:property name="local" value="11"/>
    <xacro:property name="from_macro" value="${local * 2}" scope="parent"/>
    <xacro:property name="global_value" value="${local + 1}" scope="global"/>
    <xacro:macro name="inner" params="x"><inner x="${x}" local="${local}"/></xacro:macro>
    <xacro:inner x="${local}"/>
  </xacro:macro>
</robot>
