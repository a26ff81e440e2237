<!--
  threejoint.xml: planar three-link arm (armctl, sim/models). Written for armctl.

  Numbers: abr_control's threejoint config (reference/abr_control.md §1.2):
    joint-to-joint lengths 2.0, 1.2, 0.7 m (EE at x = 3.9 m when straight),
    link COMs 1.0, 0.6, 0.35 m from their joint, masses 1.98, 1.32, 0.8 kg,
    Izz = 10 kg m^2 about each COM. abr_control has Ixx = Iyy = 0, which
    MuJoCo rejects (principal inertias must satisfy A + B >= C); only Izz
    matters for a planar arm, so Ixx = Iyy = 5 (the smallest valid choice).
  Torque limits (+-100 N m) are not published (abr_control has none); chosen.

  Frames: world z up, gravity -z. All three hinges are about world (and body)
  +z, so the arm moves in the x-y plane and g(q) = 0. At q = 0 every link
  points along world +x and the EE site has the identity orientation.

  Contacts: every geom has contype = conaffinity = 0 (pure dynamics model, no
  contacts ever). No armature, no damping, no joint limits.

  Rest: keyframe "rest" = [pi/4, pi/4, pi/4], abr_control's START_ANGLES.
-->
<mujoco model="threejoint">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" gravity="0 0 -9.81"/>

  <default>
    <geom contype="0" conaffinity="0"/>
    <joint type="hinge" axis="0 0 1" limited="false"/>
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
