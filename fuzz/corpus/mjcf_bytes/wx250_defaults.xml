<mujoco>
  <!-- Classes of our WidowX-250 model: every joint damped, the pitch joints about y. -->
  <default>
    <joint damping="0.1"/>
    <geom contype="0" conaffinity="0" rgba="0.2 0.2 0.2 1"/>
    <default class="pitch">
      <joint axis="0 1 0" limited="true"/>
      <default class="collide">
        <geom contype="1" conaffinity="1" group="3"/>
      </default>
    </default>
  </default>
</mujoco>
