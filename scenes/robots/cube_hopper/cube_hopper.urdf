<?xml version="1.0"?>
<!-- Written by tools/make_robots.py: the cube of scenes/cube_hopper.toml. -->
<robot name="cube_hopper">
  <link name="cube">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.001666666666666667" ixy="0" ixz="0" iyy="0.001666666666666667" iyz="0" izz="0.001666666666666667"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
    <collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="8.115427414408615e-05" ixy="0" ixz="0" iyy="0.00015897521495483898" iyz="0" izz="8.115427414408615e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.01"/></geometry>
    </visual>
  </link>
  <joint name="axle" type="continuous">
    <parent link="cube"/>
    <child link="wheel"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="1.0" velocity="1000.0"/>
  </joint>
  <transmission name="axle_motor">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="axle"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="wheel_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
</robot>
