<?xml version="1.0"?>
<robot name="corpus">
  <link name="a"/>
  <link name="b"/>
  <joint name="ab" type="fixed">
    <parent link="a"/><child link="b"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="ba" type="fixed">
    <parent link="b"/><child link="a"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

</robot>
