<?xml version="1.0"?>
<!-- Every construct the expander reads, once or more; compared with ROS's xacro output. -->
<robot name="constructs" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="prefix" default="c_"/>
  <xacro:arg name="with_tool" default="true"/>
  <xacro:arg name="scale" default="2"/>

  <!-- properties: numbers, strings, lazy, eager, defaults, quoted -->
  <xacro:property name="span" value="0.25"/>
  <xacro:property name="twice" value="${span * 2}"/>
  <xacro:property name="later" value="${defined_after + 1}"/>
  <xacro:property name="defined_after" value="41"/>
  <xacro:property name="eager" value="${span / 4}" lazy_eval="false"/>
  <xacro:property name="span" default="9"/>
  <xacro:property name="fresh" default="7"/>
  <xacro:property name="word" value="'3'"/>
  <xacro:property name="flag" value="true"/>
  <xacro:property name="pre" value="$(arg prefix)"/>
  <xacro:property name="gone" value="1"/>
  <xacro:property name="gone" remove="true"/>

  <!-- a property block -->
  <xacro:property name="default_origin">
    <origin xyz="0 0 ${span}" rpy="0 0 0"/>
  </xacro:property>

  <xacro:include filename="inc/common.xacro"/>
  <xacro:include filename="$(find xacro_test)/urdf/inc/more.xacro"/>
  <xacro:include filename="inc/absent.xacro" optional="true"/>

  <link name="${pre}base" a="${twice}" b="${later}" c="${eager}" d="${span}" e="${fresh}"
        f="${word}" g="${flag}" h="${1/3}" i="${2**10}" j="${7//2}" k="${-7 % 3}" l="${1e-5}"
        m="${10.0**17}" n="${2**-1}" o="${-2**2}" p="${'a' + 'b'}" q="${3 > 2 and 1 &lt; 2}"
        r="${not flag}" s="${'x' if flag else 'y'}" t="${0 or 'z'}" u="${1 &lt; 2 &lt; 3}"
        v="${5 == 5.0}" w="literal $${escaped} $$(kept)" x="${python.abs(-3)} ${min(1, 2.5)} ${max(1, 2.5)}"
        y="${round(2.5)} ${round(3.14159, 2)} ${int(2.9)} ${float('1.5')} ${str(4) + '!'}"
        z="${math.floor(2.5)} ${math.ceil(2.1)} ${math.sqrt(2)} ${math.atan2(1, 1)}"/>
  <link name="${pre}trig" a="${pi}" b="${radians(90)}" c="${degrees(pi)}" d="${sin(pi/6)}"
        e="${cos(0.5)}" f="${tan(0.3)}" g="${asin(0.5)}" h="${acos(0.5)}" i="${atan(2)}"
        j="${exp(1)}" k="${log(10)}" l="${log10(1000)}" m="${pow(2, 0.5)}" n="${fabs(-1.5)}"
        o="${math.pi / 2}" p="${e}" q="${hypot(3, 4)}" r="${len(pre)}" s="$(arg scale)"
        t="${$(arg scale) * 1.5}"/>

  <xacro:segment name="${pre}seg1" parent="${pre}base" length="${twice}">
    <origin xyz="0 0 ${twice}"/>
  </xacro:segment>
  <xacro:segment name="${pre}seg2" parent="${pre}seg1">
    <origin xyz="1 2 3" rpy="${pi} 0 0"/>
  </xacro:segment>
  <xacro:holder name="${pre}held">
    <origin xyz="0 0 1"/>
    <content>
      <visual><geometry><box size="1 1 1"/></geometry></visual>
      <xacro:if value="${flag}"><collision/></xacro:if>
    </content>
  </xacro:holder>
  <xacro:forwarding/>
  <xacro:tree depth="3"/>
  <xacro:scoped/>
  <link name="${pre}after_scoped" v="${from_macro}" g="${global_value}"/>
  <xacro:call macro="segment" name="${pre}called" parent="${pre}base">
    <origin xyz="${span} 0 0"/>
  </xacro:call>

  <xacro:if value="$(arg with_tool)">
    <link name="${pre}tool"/>
  </xacro:if>
  <xacro:unless value="$(arg with_tool)">
    <link name="${pre}no_tool"/>
  </xacro:unless>
  <xacro:if value="0"><link name="never"/></xacro:if>
  <xacro:unless value="${span > 1}"><link name="${pre}short"/></xacro:unless>

  <xacro:element xacro:name="${'li' + 'nk'}" name="${pre}made">
    <xacro:attribute name="extra" value="${span * 4}"/>
  </xacro:element>
  <joint name="${pre}j" type="fixed">
    <xacro:insert_block name="default_origin"/>
    <parent link="${pre}base"/><child link="${pre}seg1"/>
  </joint>
  <leaf_user v="${leaf_value}"/>
</robot>
