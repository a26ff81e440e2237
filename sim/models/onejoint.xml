<!--
  onejoint.xml: one hinge with one real link (armctl, sim/models). Written for armctl.

  abr_control's symbolic onejoint is massless (M = 0, g = 0; see
  reference/abr_control.md §1.2); this one is not. Chosen numbers:
    a 0.5 m link of 1 kg, modelled as a solid cylinder of radius 0.025 m:
    COM at 0.25 m from the hinge, principal inertias about the COM
    Ixx = m r^2 / 2 = 3.125e-4 (along the link), Iyy = Izz =
    m (3 r^2 + L^2) / 12 = 0.020989583333333333 kg m^2.
  Torque limit +-10 N m (holding it horizontal needs 1 * 9.81 * 0.25 =
  2.4525 N m); chosen, not published.

  Frames: world z up, gravity -z. The hinge is at the world origin about
  world -y (axis "0 -1 0"), so positive q raises the link: at q = 0 the link
  points along world +x (horizontal, where gravity loads it most) and at
  q = pi/2 it points straight up. The EE site is at the link's tip, (0.5, 0, 0)
  in link1, with link1's orientation (identity at q = 0).
  g(q) = m g_0 l_c cos(q) = 2.4525 cos(q) N m (armctl sign: the torque that
  holds the link; MuJoCo's qfrc_bias at dq = 0).

  Contacts: every geom has contype = conaffinity = 0 (pure dynamics model).
  No armature, no damping; the hinge is continuous (no limits).

  Rest: keyframe "rest" = [pi/2] (abr_control's START_ANGLES; here: straight up).
-->
<mujoco model="onejoint">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" gravity="0 0 -9.81"/>

  <default>
    <geom contype="0" conaffinity="0"/>
  </default>

  <worldbody>
    <light pos="0 -3 3" dir="0 1 -1"/>
    <geom name="floor" type="plane" pos="0 0 -0.6" size="2 2 0.1" rgba=".8 .8 .8 1"/>
    <geom name="post" type="cylinder" fromto="0 0 -0.6 0 0 -0.03" size="0.03" rgba=".3 .3 .3 1"/>

    <body name="link1" pos="0 0 0">
      <joint name="joint0" type="hinge" axis="0 -1 0" limited="false"/>
      <inertial pos="0.25 0 0" mass="1" diaginertia="0.0003125 0.020989583333333333 0.020989583333333333"/>
      <geom name="hub" type="cylinder" fromto="0 -0.04 0 0 0.04 0" size="0.04" rgba=".3 .3 .3 1"/>
      <geom name="link1" type="capsule" fromto="0 0 0 0.5 0 0" size="0.025" rgba=".9 .5 .1 1"/>
      <site name="EE" pos="0.5 0 0" size="0.02"/>
    </body>
  </worldbody>

  <actuator>
    <motor name="joint0" joint="joint0" gear="1" ctrllimited="true" ctrlrange="-10 10"/>
  </actuator>

  <keyframe>
    <key name="rest" qpos="1.5707963267948966"/>
  </keyframe>
</mujoco>
