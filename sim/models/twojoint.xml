<!--
  twojoint.xml: planar two-link arm (armctl, sim/models). Written for armctl.

  Numbers: abr_control's twojoint config (reference/abr_control.md §1.2), so
  that results are comparable with abr_control:
    joint-to-joint lengths 2.0 m and 1.2 m (EE at x = 3.2 m when straight),
    link COMs 1.0 m and 0.6 m from their joint, masses 1.98 kg and 1.32 kg,
    inertia about each COM isotropic 2.56 and 0.6336 kg m^2.
  Torque limits (+-100 N m) are not published anywhere (abr_control has none);
  they are a generous bound chosen for armctl.

  Frames: world z up, gravity -z. Both hinges are about world (and body) +z,
  so the arm moves in the x-y plane and gravity does no work: g(q) = 0.
  At q = 0 both links point along world +x; the EE site (end of link2) has the
  identity orientation. Body link1 sits at the world origin, link2 at
  (2, 0, 0) in link1.

  Contacts: every geom has contype = conaffinity = 0; this file is a pure
  dynamics model and never produces contacts (a scene that wants them adds
  its own colliding geoms). No armature, no damping, no joint limits (a
  planar model arm has none).

  Rest: keyframe "rest" = [pi/4, pi/4], abr_control's START_ANGLES.
-->
<mujoco model="twojoint">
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
      <inertial pos="1.0 0 0" mass="1.98" diaginertia="2.56 2.56 2.56"/>
      <geom name="link1" type="capsule" fromto="0 0 0 2.0 0 0" size="0.05" rgba=".9 .5 .1 1"/>

      <body name="link2" pos="2.0 0 0">
        <joint name="joint1"/>
        <inertial pos="0.6 0 0" mass="1.32" diaginertia="0.6336 0.6336 0.6336"/>
        <geom name="link2" type="capsule" fromto="0 0 0 1.2 0 0" size="0.04" rgba=".1 .5 .9 1"/>
        <site name="EE" pos="1.2 0 0" size="0.03"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="joint0" joint="joint0"/>
    <motor name="joint1" joint="joint1"/>
  </actuator>

  <keyframe>
    <key name="rest" qpos="0.78539816339744828 0.78539816339744828"/>
  </keyframe>
</mujoco>
