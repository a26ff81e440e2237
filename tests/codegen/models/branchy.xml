<!-- branchy.xml: codegen smoke-test arm (tests/codegen/test_codegen_smoke.py).
     3 chain joints (hinge, slide, hinge) with default classes and childclass,
     degrees with a mixed eulerseq, fullinertia, a welded body in the chain, and
     a two-body "finger" with its own hinge off the chain (lumped by codegen). -->
<mujoco model="branchy">
  <compiler angle="degree" eulerseq="zYx"/>
  <option gravity="0.3 -0.2 -9.81"/>
  <default>
    <geom contype="0" conaffinity="0"/>
    <joint axis="0 1 0"/>
    <default class="slider">
      <joint type="slide" axis="1 0 0.2"/>
    </default>
    <default class="tilted">
      <joint axis="0.3 0.2 1" ref="10"/>
      <site pos="0 0 0.05"/>
    </default>
  </default>
  <worldbody>
    <geom type="plane" size="1 1 0.1"/>
    <body name="base" pos="0 0 0.1" euler="0 0 30">
      <geom type="cylinder" size="0.05 0.05"/>
      <body name="upper" pos="0 0 0.1" axisangle="1 0 0 20">
        <joint name="shoulder" pos="0 0 -0.02" limited="true" range="-90 90"/>
        <inertial pos="0.1 0 0.01" quat="0.9 0.1 0 0.2" mass="1.5" diaginertia="0.02 0.015 0.01"/>
        <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.02"/>
        <body name="weld" pos="0.3 0 0" xyaxes="0 1 0 -1 0 0.1">
          <inertial pos="0 0 0" mass="0.2" diaginertia="0.001 0.001 0.001"/>
          <body name="slider" pos="0.05 0 0" childclass="slider">
            <joint name="extend"/>
            <inertial pos="0.05 0.01 0" mass="0.8" fullinertia="0.01 0.012 0.008 0.001 -0.0005 0.0007"/>
            <geom type="box" size="0.05 0.02 0.02"/>
            <body name="fore" pos="0.1 0 0" zaxis="0.2 0.1 1" childclass="tilted">
              <joint name="wrist" pos="0.01 0 0"/>
              <inertial pos="0 0.02 0.1" mass="0.5" diaginertia="0.003 0.002 0.002"/>
              <geom type="capsule" fromto="0 0 0 0 0 0.2" size="0.015"/>
              <site name="mid"/>
              <site name="EE" pos="0 0 0.2" euler="10 20 30"/>
              <body name="finger" pos="0.02 0 0.2" quat="1 0 0.3 0">
                <joint name="finger_joint" axis="1 0 0" limited="true" range="0 60"/>
                <inertial pos="0 0 0.02" mass="0.05" diaginertia="2e-5 2e-5 1e-5"/>
                <geom type="capsule" fromto="0 0 0 0 0 0.04" size="0.005"/>
                <body name="fingertip" pos="0 0 0.04">
                  <inertial pos="0 0 0.01" mass="0.02" diaginertia="1e-6 1e-6 1e-6"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="shoulder" ctrllimited="true" ctrlrange="-2 2" gear="10"/>
    <motor joint="extend" forcelimited="true" forcerange="-30 40"/>
    <motor joint="finger_joint" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
  <keyframe>
    <key name="rest" qpos="0.1 0.02 0.3 0.5"/>
  </keyframe>
</mujoco>
