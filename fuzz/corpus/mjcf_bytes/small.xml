<mujoco model="small">
  <compiler angle="radian"/>
  <default><joint axis="0 1 0" range="-2 2"/><geom type="capsule" size="0.02"/></default>
  <worldbody>
    <body name="base">
      <body name="b1" pos="0 0 0.1"><joint name="j1" axis="0 0 1" range="-3 3"/>
        <body name="b2" pos="0 0 0.05" euler="0 0 1.5707963"><joint name="j2"/>
          <geom fromto="0 0 0 0 0 0.2"/>
          <body name="b3" pos="0 0 0.2" quat="1 0 0 0"><joint name="j3"/>
            <body name="b4" pos="0 0 0.2" axisangle="0 0 1 0"><joint name="j4"/>
              <body name="b5" pos="0 0 0.05" zaxis="0 0 1"><joint name="j5" axis="0 0 1"/>
                <geom type="box" size="0.01 0.02 0.03"/>
                <inertial pos="0 0 0" mass="0.1" diaginertia="1e-4 1e-4 1e-4"/>
                <site name="tool" pos="0 0 0.05"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
