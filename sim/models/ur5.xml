<!--
  ur5.xml: Universal Robots UR5 (CB-series), six revolute joints (armctl,
  sim/models). Written for armctl from published numbers; no meshes.

  Sources:
  - Kinematics: UR's published standard-DH table for the UR5
    (d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465,
    d6 = 0.0823 m; alpha = [pi/2, 0, 0, pi/2, -pi/2, 0]; all theta offsets 0;
    a1 = a4 = a5 = a6 = 0, d2 = d3 = 0).
  - Masses [3.7, 8.393, 2.275, 1.219, 1.219, 0.1879] kg and centres of mass
    (per link, in that link's DH frame i): link1 (0, -0.02561, 0.00193),
    link2 (0.2125, 0, 0.11336), link3 (0.15, 0, 0.0265), link4 (0, -0.0018,
    0.01634), link5 (0, 0.0018, 0.01634), link6 (0, 0, -0.001159): UR's DH
    parameter page (same values as in abr_control's ur5.xml, §8.2 of
    reference/abr_control.md). Plausibility: link2's COM x = 0.2125 is half
    of |a2| (frame 2 sits at the elbow, the shoulder is at x = +0.425) and
    z = 0.113 is the upper arm's offset along the shoulder axis; link3's
    COM is 0.15 m from the wrist along the 0.392 m forearm; the wrist COMs
    are within 2 cm of their joint axes.
  - Inertias: NOT published. Plausible values: each link is taken as a
    solid cylinder about its COM, principal axes along its DH frame axes
    (I_axial = m r^2/2, I_transverse = m (3 r^2 + L^2)/12):
      link1 r 0.06  L 0.12   axis z1      link4 r 0.045 L 0.12 axis z4
      link2 r 0.06  L 0.425  axis x2      link5 r 0.045 L 0.12 axis z5
      link3 r 0.05  L 0.3922 axis x3      link6 r 0.0375 L 0.03 axis z6
  - Torque limits 150, 150, 150, 28, 28, 28 N m (the values armctl's issue 3
    specifies; UR's size-3 base/shoulder/elbow and size-1 wrist joints);
    joint ranges +-2 pi (+-360 degrees, UR's joint limits).

  Frame mapping (exact): the world frame IS the DH base frame 0, and the body
  frame of linkI IS the standard-DH frame I for every q:
      F_I = F_{I-1} Rz(q_I) Tz(d_I) Tx(a_I) Rx(alpha_I).
  So linkI's body pos = (a_I, 0, d_I) and quat = Rx(alpha_I) in the parent
  body, and its hinge (joint I-1, about z_{I-1} through the origin of frame
  I-1) is written in linkI's own frame: joint pos = (-a_I, -d_I sin alpha_I,
  -d_I cos alpha_I), axis = (0, sin alpha_I, cos alpha_I). The published COMs
  are therefore used verbatim as inertial pos. The EE site is the origin of
  link6 = DH frame 6, the tool flange (z out of the flange).
  Joint names joint0..joint5 drive link1..link6 (abr_control's naming).

  Contacts: every geom has contype = conaffinity = 0 (pure dynamics model,
  never any contact, including with the floor). No armature, no damping.

  Rest: keyframe "rest" = [0, -pi/2, pi/2, -pi/2, -pi/2, 0] (upper arm up,
  forearm horizontal, tool pointing down); not abr_control's START_ANGLES,
  which belong to its differently-defined SymPy UR5.
-->
<mujoco model="ur5">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" gravity="0 0 -9.81"/>

  <default>
    <geom contype="0" conaffinity="0" rgba=".7 .7 .75 1"/>
    <joint type="hinge" limited="true" range="-6.283185307179586 6.283185307179586"/>
    <motor gear="1" ctrllimited="true"/>
    <default class="housing">
      <geom type="cylinder" rgba=".2 .4 .8 1"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="2 2 0.1" rgba=".8 .8 .8 1"/>
    <geom name="base" type="cylinder" fromto="0 0 0 0 0 0.05" size="0.075" rgba=".3 .3 .3 1"/>

    <body name="link1" pos="0 0 0.089159" quat="0.70710678118654757 0.70710678118654757 0 0">
      <joint name="joint0" pos="0 -0.089159 0" axis="0 1 0"/>
      <inertial pos="0 -0.02561 0.00193" mass="3.7" diaginertia="0.00777 0.00777 0.00666"/>
      <geom name="link1_col" type="cylinder" fromto="0 -0.039 0 0 0 0" size="0.06"/>
      <geom name="link1_hsg" class="housing" fromto="0 0 -0.06 0 0 0.14" size="0.06"/>

      <body name="link2" pos="-0.425 0 0">
        <joint name="joint1" pos="0.425 0 0" axis="0 0 1"/>
        <inertial pos="0.2125 0 0.11336" mass="8.393" diaginertia="0.0151074 0.133886 0.133886"/>
        <geom name="link2_arm" type="capsule" fromto="0.425 0 0.136 0 0 0.136" size="0.05"/>
        <geom name="link2_hsg" class="housing" fromto="0 0 0.02 0 0 0.18" size="0.045"/>

        <body name="link3" pos="-0.39225 0 0">
          <joint name="joint2" pos="0.39225 0 0" axis="0 0 1"/>
          <inertial pos="0.15 0 0.0265" mass="2.275" diaginertia="0.00284375 0.0305912 0.0305912"/>
          <geom name="link3_arm" type="capsule" fromto="0.39225 0 0.02 0 0 0.02" size="0.038"/>
          <geom name="link3_hsg" class="housing" fromto="0 0 0.02 0 0 0.15" size="0.04"/>

          <body name="link4" pos="0 0 0.10915" quat="0.70710678118654757 0.70710678118654757 0 0">
            <joint name="joint3" pos="0 -0.10915 0" axis="0 1 0"/>
            <inertial pos="0 -0.0018 0.01634" mass="1.219" diaginertia="0.00207992 0.00207992 0.00123424"/>
            <geom name="link4_hsg" class="housing" fromto="0 0 -0.05 0 0 0.05" size="0.045"/>

            <body name="link5" pos="0 0 0.09465" quat="0.70710678118654757 -0.70710678118654757 0 0">
              <joint name="joint4" pos="0 0.09465 0" axis="0 -1 0"/>
              <inertial pos="0 0.0018 0.01634" mass="1.219" diaginertia="0.00207992 0.00207992 0.00123424"/>
              <geom name="link5_hsg" class="housing" fromto="0 0 -0.045 0 0 0.045" size="0.045"/>

              <body name="link6" pos="0 0 0.0823">
                <joint name="joint5" pos="0 0 -0.0823" axis="0 0 1"/>
                <inertial pos="0 0 -0.001159" mass="0.1879" diaginertia="8.01511e-05 8.01511e-05 0.000132117"/>
                <geom name="flange" type="cylinder" fromto="0 0 -0.025 0 0 0" size="0.0375" rgba=".3 .3 .3 1"/>
                <site name="EE" pos="0 0 0" size="0.01"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="joint0" joint="joint0" ctrlrange="-150 150"/>
    <motor name="joint1" joint="joint1" ctrlrange="-150 150"/>
    <motor name="joint2" joint="joint2" ctrlrange="-150 150"/>
    <motor name="joint3" joint="joint3" ctrlrange="-28 28"/>
    <motor name="joint4" joint="joint4" ctrlrange="-28 28"/>
    <motor name="joint5" joint="joint5" ctrlrange="-28 28"/>
  </actuator>

  <keyframe>
    <key name="rest" qpos="0 -1.5707963267948966 1.5707963267948966 -1.5707963267948966 -1.5707963267948966 0"/>
  </keyframe>
</mujoco>
