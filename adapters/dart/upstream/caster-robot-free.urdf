<?xml version="1.0"?>
<!-- The three-caster robot of Chung, Yi, Kim and Lee, written by caster-validate from scene freeroot-fig08-headon-plastic.toml. -->
<!-- Root link `platform` (a floating base): its frame at the platform centre C, at the -->
<!-- steering-joint height; place it at 0 0 0.07 (m), heading 0 rad. -->
<!-- Joint zero is the exported steering configuration; positive rates are the paper's phi_dot and theta_dot. -->
<!-- Not expressible in URDF (docs/export.md): the wheel friction (1000), and that the bumper -->
<!-- touches only walls and the wheels only the ground: a loader must filter those contacts. -->
<robot name="caster">
  <link name="platform">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.0125" ixy="0" ixz="0" iyy="0.0125" iyz="0" izz="0.025"/>
    </inertial>
    <collision name="bumper">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.16"/></geometry>
    </collision>
  </link>
  <link name="link_1">
    <inertial>
      <origin xyz="0.0125 0 -0.0225" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.000008438" ixy="0" ixz="0" iyy="0.000011042" iyz="0" izz="0.000002604"/>
    </inertial>
  </link>
  <link name="link_2">
    <inertial>
      <origin xyz="0.0125 0 -0.0225" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.000008438" ixy="0" ixz="0" iyy="0.000011042" iyz="0" izz="0.000002604"/>
    </inertial>
  </link>
  <link name="link_3">
    <inertial>
      <origin xyz="0.0125 0 -0.0225" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.000008438" ixy="0" ixz="0" iyy="0.000011042" iyz="0" izz="0.000002604"/>
    </inertial>
  </link>
  <link name="wheel_1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00007813" ixy="0" ixz="0" iyy="0.00015625" iyz="0" izz="0.00007813"/>
    </inertial>
    <collision name="wheel_1">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
  </link>
  <link name="wheel_2">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00007813" ixy="0" ixz="0" iyy="0.00015625" iyz="0" izz="0.00007813"/>
    </inertial>
    <collision name="wheel_2">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
  </link>
  <link name="wheel_3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00007813" ixy="0" ixz="0" iyy="0.00015625" iyz="0" izz="0.00007813"/>
    </inertial>
    <collision name="wheel_3">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
  </link>
  <joint name="steer_1" type="continuous">
    <parent link="platform"/>
    <child link="link_1"/>
    <origin xyz="-0.0865 -0.05 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
  </joint>
  <joint name="spin_1" type="continuous">
    <parent link="link_1"/>
    <child link="wheel_1"/>
    <origin xyz="0.025 0 -0.045" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="steer_2" type="continuous">
    <parent link="platform"/>
    <child link="link_2"/>
    <origin xyz="0.0865 -0.05 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
  </joint>
  <joint name="spin_2" type="continuous">
    <parent link="link_2"/>
    <child link="wheel_2"/>
    <origin xyz="0.025 0 -0.045" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="steer_3" type="continuous">
    <parent link="platform"/>
    <child link="link_3"/>
    <origin xyz="0 0.1 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
  </joint>
  <joint name="spin_3" type="continuous">
    <parent link="link_3"/>
    <child link="wheel_3"/>
    <origin xyz="0.025 0 -0.045" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
