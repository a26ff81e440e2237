<!--
  jaco2.xml: Kinova Jaco2, 6-DOF curved wrist, three-finger hand (j2n6s300),
  all six arm joints (armctl, sim/models). Written for armctl; no meshes.

  Sources (reference/abr_control.md §8.5, the numbers of abr_control's
  jaco2.xml, whose inertias appear to derive from abr_jaco2's real-arm
  config §8.4):
  - Body positions, joint axes, ranges of joints 1 and 2, inertial pos,
    masses and (isotropic) principal inertias: §8.5, verbatim. Those
    inertias (0.3 kg m^2 for a 0.75 kg link) are far larger than the
    links' shapes suggest; they are kept so results compare with
    abr_control's MuJoCo Jaco2.
  - joint4's axis is §8.5's (0, -1.9, -1.1), written normalised to full
    precision (0, -0.86542628548112621, -0.50103627054170474): the curved
    wrist's 60-degree tilt lives in that axis, not in a body rotation.
  - Joint refs: abr_control wrote ref = 3.14 on joints 1 and 2, which is pi
    rounded: the pose as written (every link straight up along world z) is
    the one where those joints read 180 degrees. Here ref = pi exactly, so
    qpos0 = [0, pi, pi, 0, 0, 0] is exactly straight up and the physical
    rotation of joints 1 and 2 is (q - pi). Against abr_control's 3.14 this
    moves the EE by up to ~1 mm at the same q (tests/python/test_models.py
    checks both conventions).
  - Torque limits 40, 80, 40, 20, 20, 20 N m: the values armctl's issue 3
    specifies for the Jaco2 (large actuators on joints 0-2, small on 3-5).
  - Joints 0, 3, 4, 5 are continuous (no range, as in abr_control; the real
    joints turn through many revolutions); joints 1, 2 have the ranges of
    §8.5 (50..310 and 19..341 degrees).
  - EE site: the palm, (0, 0, 0.12) in link6, link6's orientation
    (abr_control's EE; a fingertip point would be (0, 0, 0.20222)).

  Hand: three fingers (thumb, index, pinky), each a proximal body on link6
  and a distal body on its proximal, with the positions, quats, axes, refs,
  ranges, stiffness, springref and damping of §8.5. The proximal joints
  have ref 1.1, so the hand as written has proximal qpos = 1.1, distal 0.
  abr_control's finger masses came from mesh volumes (not available), so
  each finger body has an explicit small inertial chosen here: proximal
  0.015 kg (rod 0.044 m x r 0.01), distal 0.010 kg (rod 0.04 m x r 0.009),
  total hand fingers 0.075 kg. Stiffness and damping are on the finger
  joints only: they are the hand's passive springs of abr_control's model,
  and the fingers are not part of the arm chain (codegen lumps them, rigid at
  their reference pose, into link6). The arm joints have no armature and no
  damping. Finger motors act on the three proximal joints; their +-6 N m is
  chosen (not published) so a motor can hold a proximal joint anywhere in
  its range against its 5 N m/rad spring (5 * 1.1 = 5.5 N m).

  Frames: world z up, gravity -z; base_link at the world origin, fixed.

  Contacts: every geom has contype = conaffinity = 0 (pure dynamics model:
  no contacts between links, fingers or floor; grasping needs a scene with
  its own colliding geoms).

  Rest: keyframe "rest": arm = abr_control's START_ANGLES
  [2.0, 3.14, 1.57, 4.71, 0.0, 3.04], fingers at their reference
  (proximal 1.1, distal 0). qpos order: joint0..joint5, joint_thumb,
  joint_thumb_distal, joint_index, joint_index_distal, joint_pinky,
  joint_pinky_distal.
-->
<mujoco model="jaco2">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" gravity="0 0 -9.81"/>

  <default>
    <geom contype="0" conaffinity="0" rgba=".25 .25 .3 1"/>
    <joint type="hinge" limited="false"/>
    <motor gear="1" ctrllimited="true"/>
    <default class="ring">
      <geom type="cylinder" rgba=".75 .75 .8 1"/>
    </default>
    <default class="proximal">
      <joint ref="1.1" limited="true" range="-0.2 1.1" stiffness="5" springref="0" damping="0.35"/>
      <geom type="capsule" size="0.009" rgba=".35 .35 .4 1"/>
    </default>
    <default class="distal">
      <joint limited="true" range="-0.4 0.4" stiffness="5" damping="0.5"/>
      <geom type="capsule" size="0.008" rgba=".35 .35 .4 1"/>
    </default>
  </default>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="2 2 0.1" rgba=".8 .8 .8 1"/>

    <body name="base_link" pos="0 0 0">
      <inertial pos="0 0 0.1255" mass="1.226" diaginertia="0.25 0.25 0.25"/>
      <geom name="base" type="cylinder" fromto="0 0 0 0 0 0.157" size="0.045"/>

      <body name="link1" pos="0 0 0.157">
        <joint name="joint0" axis="0 0 -1"/>
        <inertial pos="-0.000042 -0.001285 0.112784" mass="0.754" diaginertia="0.3 0.3 0.3"/>
        <geom name="link1" type="capsule" fromto="0 0 0.01 0 0 0.1186" size="0.04"/>
        <geom name="link1_ring" class="ring" fromto="0 0 0 0 0 0.02" size="0.046"/>

        <body name="link2" pos="0 0.0016 0.1186">
          <joint name="joint1" axis="0 -1 0" ref="3.141592653589793" limited="true" range="0.872665 5.41052"/>
          <inertial pos="0.000014 0.009353 0.329006" mass="1.010" diaginertia="0.3 0.3 0.3"/>
          <geom name="link2" type="capsule" fromto="0 0.03 0 0 0.03 0.41" size="0.04"/>
          <geom name="link2_ring" class="ring" fromto="0 -0.04 0 0 0.05 0" size="0.046"/>

          <body name="link3" pos="0 0 0.410">
            <joint name="joint2" axis="0 1 0" ref="3.141592653589793" limited="true" range="0.331613 5.95157"/>
            <inertial pos="-0.000039 -0.018069 0.153270" mass="0.559" diaginertia="0.275 0.275 0.275"/>
            <geom name="link3" type="capsule" fromto="0 -0.02 0 0 -0.0115 0.2072" size="0.035"/>
            <geom name="link3_ring" class="ring" fromto="0 -0.05 0 0 0.04 0" size="0.042"/>

            <body name="link4" pos="0 -0.0115 0.2072">
              <joint name="joint3" axis="0 0 -1"/>
              <inertial pos="0 0.032302 0.059705" mass="0.417" diaginertia="0.175 0.175 0.175"/>
              <geom name="link4" type="capsule" fromto="0 0 0 0 0.037 0.0641" size="0.032"/>

              <body name="link5" pos="0 0.037 0.0641">
                <joint name="joint4" axis="0 -0.86542628548112621 -0.50103627054170474"/>
                <inertial pos="0 0.035545 0.057833" mass="0.417" diaginertia="0.175 0.175 0.175"/>
                <geom name="link5" type="capsule" fromto="0 0 0 0 0.037 0.0641" size="0.032"/>

                <body name="link6" pos="0 0.037 0.0641">
                  <joint name="joint5" axis="0 0 -1"/>
                  <inertial pos="0.000030 -0.006840 0.082220" mass="0.727" diaginertia="0.025 0.025 0.025"/>
                  <geom name="link6" type="capsule" fromto="0 0 0 0 0 0.05" size="0.032"/>
                  <geom name="palm" type="cylinder" fromto="0 0 0.05 0 0 0.115" size="0.04"/>
                  <site name="EE" pos="0 0 0.12" size="0.01"/>

                  <body name="thumb_proximal" pos="0.002786 -0.03126 0.114668" quat="0.95922726 0.262085 0.02762996 -0.10213274">
                    <joint name="joint_thumb" class="proximal" axis="1 0 0"/>
                    <inertial pos="0 -0.0015 0.022" mass="0.015" diaginertia="2.795e-06 2.795e-06 7.5e-07"/>
                    <geom name="thumb_proximal" class="proximal" fromto="0 0 0 0 -0.003 0.044"/>
                    <body name="thumb_distal" pos="0 -0.003 0.044">
                      <joint name="joint_thumb_distal" class="distal" axis="-1 0 0" springref="-0.4"/>
                      <inertial pos="0 0 0.02" mass="0.010" diaginertia="1.5358e-06 1.5358e-06 4.05e-07"/>
                      <geom name="thumb_distal" class="distal" fromto="0 0 0 0 0 0.04"/>
                    </body>
                  </body>

                  <body name="index_proximal" pos="0.022256 0.027073 0.114668" quat="0.96181018 -0.25771638 0.0238668 -0.08907205">
                    <joint name="joint_index" class="proximal" axis="-1 0 0"/>
                    <inertial pos="0 0.0015 0.022" mass="0.015" diaginertia="2.795e-06 2.795e-06 7.5e-07"/>
                    <geom name="index_proximal" class="proximal" fromto="0 0 0 0 0.003 0.044"/>
                    <body name="index_distal" pos="0 0.003 0.044">
                      <joint name="joint_index_distal" class="distal" axis="1 0 0" springref="-0.4"/>
                      <inertial pos="0 0 0.02" mass="0.010" diaginertia="1.5358e-06 1.5358e-06 4.05e-07"/>
                      <geom name="index_distal" class="distal" fromto="0 0 0 0 0 0.04"/>
                    </body>
                  </body>

                  <body name="pinky_proximal" pos="-0.022256 0.027073 0.114816" quat="0.96181018 -0.25771638 -0.0238668 0.08907205">
                    <joint name="joint_pinky" class="proximal" axis="-1 0 0"/>
                    <inertial pos="0 0.0015 0.022" mass="0.015" diaginertia="2.795e-06 2.795e-06 7.5e-07"/>
                    <geom name="pinky_proximal" class="proximal" fromto="0 0 0 0 0.003 0.044"/>
                    <body name="pinky_distal" pos="0 0.003 0.044">
                      <joint name="joint_pinky_distal" class="distal" axis="1 0 0" springref="0.4"/>
                      <inertial pos="0 0 0.02" mass="0.010" diaginertia="1.5358e-06 1.5358e-06 4.05e-07"/>
                      <geom name="pinky_distal" class="distal" fromto="0 0 0 0 0 0.04"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="joint0" joint="joint0" ctrlrange="-40 40"/>
    <motor name="joint1" joint="joint1" ctrlrange="-80 80"/>
    <motor name="joint2" joint="joint2" ctrlrange="-40 40"/>
    <motor name="joint3" joint="joint3" ctrlrange="-20 20"/>
    <motor name="joint4" joint="joint4" ctrlrange="-20 20"/>
    <motor name="joint5" joint="joint5" ctrlrange="-20 20"/>
    <motor name="joint_thumb" joint="joint_thumb" ctrlrange="-6 6"/>
    <motor name="joint_index" joint="joint_index" ctrlrange="-6 6"/>
    <motor name="joint_pinky" joint="joint_pinky" ctrlrange="-6 6"/>
  </actuator>

  <keyframe>
    <key name="rest" qpos="2.0 3.14 1.57 4.71 0.0 3.04  1.1 0 1.1 0 1.1 0"/>
  </keyframe>
</mujoco>
