<!--
  threejoint_limited.xml: sim/models/threejoint.xml with joint limits, for
  tools/examples/pygame/force_osc_xy_avoid_joint_limits (abr_control's
  AvoidJointLimits(min pi/5, max pi/2) on every joint: q in [0.628, 1.571]
  rad). Everything else is threejoint's (see that file for the numbers).
  The pygame plant does not simulate limit constraints (a planar model's
  plant is the dynamics only); armctld faults to HOLD if q leaves the limits
  by more than its limit-margin, so staying inside is the controller's job.
-->
<mujoco model="threejoint_limited">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" gravity="0 0 -9.81"/>

  <default>
    <geom contype="0" conaffinity="0"/>
    <joint type="hinge" axis="0 0 1" limited="true" range="0.6283185307179586 1.5707963267948966"/>
    <motor ctrllimited="true" ctrlrange="-100 100" gear="1"/>
  </default>

  <worldbody>
    <light pos="0 0 6" dir="0 0 -1"/>
    <geom name="floor" type="plane" pos="0 0 -0.2" size="5 5 0.1" rgba=".8 .8 .8 1"/>
    <geom name="base" type="cylinder" pos="0 0 -0.1" size="0.12 0.1" rgba=".3 .3 .3 1"/>

    <body name="link1" pos="0 0 0">
      <joint name="joint0"/>
      <inertial pos="1.0 0 0" mass="1.98" diaginertia="5 5 10"/>
      <geom name="link1" type="capsule" fromto="0 0 0 2.0 0 0" size="0.05" rgba=".9 .5 .1 1"/>

      <body name="link2" pos="2.0 0 0">
        <joint name="joint1"/>
        <inertial pos="0.6 0 0" mass="1.32" diaginertia="5 5 10"/>
        <geom name="link2" type="capsule" fromto="0 0 0 1.2 0 0" size="0.04" rgba=".1 .5 .9 1"/>

        <body name="link3" pos="1.2 0 0">
          <joint name="joint2"/>
          <inertial pos="0.35 0 0" mass="0.8" diaginertia="5 5 10"/>
          <geom name="link3" type="capsule" fromto="0 0 0 0.7 0 0" size="0.03" rgba=".2 .8 .3 1"/>
          <site name="EE" pos="0.7 0 0" size="0.03"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="joint0" joint="joint0"/>
    <motor name="joint1" joint="joint1"/>
    <motor name="joint2" joint="joint2"/>
  </actuator>

  <keyframe>
    <key name="rest" qpos="0.78539816339744828 0.78539816339744828 0.78539816339744828"/>
  </keyframe>
</mujoco>
