<!-- demo_vertical2: a small two-link arm in a VERTICAL plane, the plant of `make demo`.

     Both hinges turn about world y (axis 0 -1 0, so q > 0 lifts a link, i.e.
     counter-clockwise as seen by the "front" camera looking along +y); gravity
     is -z. At q = 0 both links point along +x (horizontal, the worst case for
     gravity). Link geometry (m):
       shoulder anchor  (0, 0, 0.9)
       link1  length 0.40, COM 0.20 along it, mass 1.5 kg
       link2  length 0.35, COM 0.175 along it, mass 1.0 kg
     Masses and COMs are explicit <inertial> elements: codegen generates the
     controller's dynamics (demo_vertical2_model) from this file, and
     sim/demo/demo_gcheck.c compares its g(q) with qfrc_bias. The arm never reaches
     the floor (lowest EE z = 0.9 - 0.75 = 0.15 m).

     Collision: only the floor takes contacts (conaffinity 1); link geoms have
     contype 1 / conaffinity 0 so they never touch each other; decorative geoms
     (pedestal, joint caps, EE ball) have contype 0 / conaffinity 0. -->
<mujoco model="demo_vertical2">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="Euler"/>

  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="2048"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.68 0.85" rgb2="0.95 0.96 0.98" width="256" height="256"/>
    <texture name="checker" type="2d" builtin="checker" rgb1="0.82 0.82 0.80" rgb2="0.68 0.68 0.66" width="256" height="256"/>
    <material name="floor" texture="checker" texrepeat="6 6" reflectance="0"/>
    <material name="pedestal" rgba="0.35 0.35 0.38 1"/>
    <material name="link1" rgba="0.95 0.45 0.10 1" specular="0.3"/>
    <material name="link2" rgba="0.15 0.40 0.90 1" specular="0.3"/>
    <material name="joint" rgba="0.15 0.15 0.15 1"/>
    <material name="ee" rgba="0.95 0.80 0.10 1"/>
  </asset>

  <worldbody>
    <light name="key" directional="true" pos="0 -1.5 3" dir="0.2 0.5 -1" diffuse="0.7 0.7 0.7" castshadow="true"/>
    <light name="fill" directional="true" pos="0 -2 1" dir="0 1 -0.2" diffuse="0.25 0.25 0.25" castshadow="false"/>
    <camera name="front" pos="0 -2.4 1.05" xyaxes="1 0 0 0 0.08 1" fovy="45"/>

    <geom name="floor" type="plane" size="3 3 0.05" material="floor" contype="0" conaffinity="1"/>
    <geom name="pedestal" type="cylinder" fromto="0 0.08 0 0 0.08 0.86" size="0.04" material="pedestal" contype="0" conaffinity="0"/>
    <geom name="shoulder_mount" type="box" pos="0 0.08 0.9" size="0.05 0.025 0.05" material="pedestal" contype="0" conaffinity="0"/>

    <body name="link1" pos="0 0 0.9">
      <joint name="shoulder" type="hinge" axis="0 -1 0" pos="0 0 0" damping="0.05"/>
      <inertial pos="0.2 0 0" mass="1.5" diaginertia="0.0015 0.0215 0.0215"/>
      <geom name="link1" type="capsule" fromto="0 0 0 0.4 0 0" size="0.03" material="link1" contype="1" conaffinity="0"/>
      <geom name="shoulder_cap" type="cylinder" fromto="0 -0.04 0 0 0.04 0" size="0.045" material="joint" contype="0" conaffinity="0"/>

      <body name="link2" pos="0.4 0 0">
        <joint name="elbow" type="hinge" axis="0 -1 0" pos="0 0 0" damping="0.05"/>
        <inertial pos="0.175 0 0" mass="1.0" diaginertia="0.0008 0.0110 0.0110"/>
        <geom name="link2" type="capsule" fromto="0 0 0 0.35 0 0" size="0.025" material="link2" contype="1" conaffinity="0"/>
        <geom name="elbow_cap" type="cylinder" fromto="0 -0.035 0 0 0.035 0" size="0.038" material="joint" contype="0" conaffinity="0"/>
        <geom name="ee_ball" type="sphere" pos="0.35 0 0" size="0.035" material="ee" contype="0" conaffinity="0"/>
        <site name="EE" pos="0.35 0 0" size="0.01"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="shoulder" joint="shoulder" gear="1" ctrllimited="true" ctrlrange="-20 20"/>
    <motor name="elbow" joint="elbow" gear="1" ctrllimited="true" ctrlrange="-10 10"/>
  </actuator>
</mujoco>
