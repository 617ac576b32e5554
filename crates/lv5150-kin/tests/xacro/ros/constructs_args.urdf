<?xml version="1.0" ?>
<robot name="constructs">
  <more from="find"/>
  <link a="0.5" b="42" c="0.0625" d="0.25" e="7" f="3" g="True" h="0.3333333333333333" i="1024" j="3" k="2" l="1e-05" m="1e+17" n="0.5" name="x_base" o="-4" p="ab" q="True" r="False" s="x" t="z" u="True" v="True" w="literal ${escaped} $(kept)" x="3 1 2.5" y="2 3.14 2 1.5 4!" z="2 3 1.4142135623730951 0.7853981633974483"/>
  <link a="3.141592653589793" b="1.5707963267948966" c="180.0" d="0.49999999999999994" e="0.8775825618903728" f="0.30933624960962325" g="0.5235987755982989" h="1.0471975511965979" i="1.1071487177940904" j="2.718281828459045" k="2.302585092994046" l="3.0" m="1.4142135623730951" n="1.5" name="x_trig" o="1.5707963267948966" p="2.718281828459045" q="5.0" r="2" s="3" t="4.5"/>
  <link length="0.5" name="x_seg1"/>
  <joint name="x_seg1_joint" type="fixed">
    <parent link="x_base"/>
    <child link="x_seg1"/>
    <origin xyz="0 0 0.5"/>
  </joint>
  <link length="1.5" name="x_seg2"/>
  <joint name="x_seg2_joint" type="fixed">
    <parent link="x_seg1"/>
    <child link="x_seg2"/>
    <origin rpy="3.141592653589793 0 0" xyz="1 2 3"/>
  </joint>
  <link name="x_held">
    <visual>
      <geometry>
        <box size="1 1 1"/>
      </geometry>
    </visual>
    <collision/>
  </link>
  <frame of="x_held">
    <origin xyz="0 0 1"/>
  </frame>
  <forwarded also="1.25" missing="5" span="0.25"/>
  <node depth="3"/>
  <node depth="2"/>
  <node depth="1"/>
  <node depth="0"/>
  <inner local="11" x="11"/>
  <link g="12" name="x_after_scoped" v="22"/>
  <link length="1.5" name="x_called"/>
  <joint name="x_called_joint" type="fixed">
    <parent link="x_base"/>
    <child link="x_called"/>
    <origin xyz="0.25 0 0"/>
  </joint>
  <link name="x_no_tool"/>
  <link name="x_short"/>
  <link extra="1.0" name="x_made">
  </link>
  <joint name="x_j" type="fixed">
    <origin rpy="0 0 0" xyz="0 0 0.25"/>
    <parent link="x_base"/>
    <child link="x_seg1"/>
  </joint>
  <leaf_user v="2.5"/>
</robot>
