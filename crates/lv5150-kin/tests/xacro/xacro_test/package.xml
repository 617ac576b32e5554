<?xml version="1.0"?>
<package format="3">
  <name>xacro_test</name>
  <version>0.1.0</version>
  <description>Our own xacro files exercising each construct the expander reads.</description>
  <maintainer email="dev@example.invalid">lv5150 developers</maintainer>
  <license>MIT OR Apache-2.0</license>
</package>
