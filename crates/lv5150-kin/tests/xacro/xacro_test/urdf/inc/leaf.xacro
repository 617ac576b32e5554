<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="leaf_value" value="${span * 10}"/>
</robot>
