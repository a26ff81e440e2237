<?xml version="1.0"?>
<!-- Universal Robots UR5e as URDF, written for armctl from UR's published UR5e DH
     parameters, masses and centres of mass (the same numbers as ur5e.dh.toml; UR
     publishes no inertia tensors, so these are the same solid-cylinder ESTIMATES).
     Frames: link i is DH frame i-1 turned by joint i about its z axis (URDF puts
     the joint at the child link origin), so joint i+1 sits at xyz = (a_i, 0, d_i),
     rpy = (alpha_i, 0, 0) and each <inertial> holds the DH-frame COM and inertia
     with rpy = (alpha_i, 0, 0). tool0 is the flange = DH frame 6 = the EE.
     Equivalent to ur5e.dh.toml (tests/codegen/test_urdf.py checks it). -->
<robot name="ur5e">
  <link name="base_link">
    <visual><geometry><cylinder radius="0.075" length="0.05"/></geometry></visual>
  </link>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 -0.00193 0.13689" rpy="1.5707963267948966 0 0"/>
      <mass value="3.761"/>
      <inertia ixx="0.0104" ixy="0" ixz="0" iyy="0.0104" iyz="0" izz="0.0068"/>
    </inertial>
    <visual><geometry><cylinder radius="0.045" length="0.12"/></geometry></visual>
  </link>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 0.11336" rpy="0 0 0"/>
      <mass value="8.058"/>
      <inertia ixx="0.0118" ixy="0" ixz="0" iyy="0.1272" iyz="0" izz="0.1272"/>
    </inertial>
    <visual><geometry><cylinder radius="0.045" length="0.12"/></geometry></visual>
  </link>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.2422 0 0.0265" rpy="0 0 0"/>
      <mass value="2.846"/>
      <inertia ixx="0.0023" ixy="0" ixz="0" iyy="0.0376" iyz="0" izz="0.0376"/>
    </inertial>
    <visual><geometry><cylinder radius="0.045" length="0.12"/></geometry></visual>
  </link>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 -0.01634 0.1315" rpy="1.5707963267948966 0 0"/>
      <mass value="1.37"/>
      <inertia ixx="0.00234" ixy="0" ixz="0" iyy="0.00234" iyz="0" izz="0.00139"/>
    </inertial>
    <visual><geometry><cylinder radius="0.045" length="0.12"/></geometry></visual>
  </link>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0.01634 0.0979" rpy="-1.5707963267948966 0 0"/>
      <mass value="1.3"/>
      <inertia ixx="0.00222" ixy="0" ixz="0" iyy="0.00222" iyz="0" izz="0.00132"/>
    </inertial>
    <visual><geometry><cylinder radius="0.045" length="0.12"/></geometry></visual>
  </link>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 0.098441" rpy="0 0 0"/>
      <mass value="0.365"/>
      <inertia ixx="0.000156" ixy="0" ixz="0" iyy="0.000156" iyz="0" izz="0.000257"/>
    </inertial>
    <visual><geometry><cylinder radius="0.045" length="0.12"/></geometry></visual>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.141592653589793"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.1625" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.141592653589793"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.3922 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.1333" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.0997" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.141592653589793"/>
  </joint>
  <link name="tool0"/>
  <joint name="flange_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0996" rpy="0 0 0"/>
  </joint>
</robot>
