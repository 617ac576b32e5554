<!-- The kinematics of the Interbotix WidowX-250 (../shared/robots/wx250/wx250.urdf) as a
     MuJoCo model of our own, written to exercise what the reader reads: frames given by
     euler, quat, axisangle, xyaxes and zaxis; a hinge away from its body's origin; classes
     with childclass; an include; inertials both ways; primitive geoms; a tool site. -->
<mujoco model="wx250">
  <compiler angle="degree" eulerseq="xyz" autolimits="true"/>
  <include file="wx250_defaults.xml"/>
  <worldbody>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="base_link" axisangle="0 0 1 0">
      <geom type="cylinder" size="0.05 0.02" pos="0 0 0.02"/>
      <inertial pos="-0.038 0.0006 0.019" mass="0.54" diaginertia="0.0021 0.0007 0.0025"/>
      <body name="shoulder_link" pos="0 0 0.072">
        <joint name="waist" axis="0 0 1" range="-180 180"/>
        <geom type="box" size="0.03 0.03 0.02"/>
        <inertial pos="0 0 0.006" quat="0.7071067811865476 0 0 0.7071067811865476" mass="0.48" diaginertia="0.0009 0.0005 0.0009"/>
        <!-- The upper arm's frame turned a quarter about z: its shoulder axis is its x. -->
        <body name="upper_arm_link" pos="0 0 0.03865" euler="0 0 90" childclass="pitch">
          <joint name="shoulder" axis="1 0 0" range="-108 114"/>
          <geom type="capsule" fromto="0 0 0 0 -0.04975 0.25" size="0.02"/>
          <inertial pos="0 0.017 0.19" mass="0.43" fullinertia="0.0034 0.0035 0.0006 0 0 0.0001"/>
          <body name="forearm_link" pos="0 -0.04975 0.25" quat="0.7071067811865476 0 0 -0.7071067811865476">
            <joint name="elbow" range="-123 92"/>
            <geom class="collide" type="capsule" fromto="0 0 0 0.25 0 0" size="0.018"/>
            <!-- The wrist body starts a centimetre beyond its hinge. -->
            <body name="wrist_link" pos="0.26 0 0">
              <joint name="wrist_angle" pos="-0.01 0 0" range="-100 123"/>
              <geom type="sphere" size="0.02"/>
              <body name="gripper_link" pos="0.055 0 0" xyaxes="1 0 0 0 1 0">
                <joint name="wrist_rotate" class="main" axis="1 0 0" range="-180 180"/>
                <geom type="box" size="0.02 0.03 0.015"/>
                <site name="ee_gripper" pos="0.093575 0 0" zaxis="0 0 1"/>
                <body name="left_finger_link" pos="0.066 0 0">
                  <joint name="left_finger" type="slide" axis="0 1 0" range="0.015 0.037"/>
                  <geom type="box" size="0.01 0.003 0.01"/>
                </body>
                <body name="right_finger_link" pos="0.066 0 0">
                  <joint name="right_finger" type="slide" axis="0 1 0" range="-0.037 -0.015"/>
                  <geom type="box" size="0.01 0.003 0.01"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
