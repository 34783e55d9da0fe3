<?xml version="1.0"?>
<!-- Written by tools/make_robots.py: the seed paper's hopper (Table 1). -->
<robot name="paper_hopper">
  <link name="stepper">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.016"/>
      <inertia ixx="8.554666666666668e-06" ixy="0" ixz="0" iyy="4.821333333333333e-06" iyz="0" izz="1.3333333333333335e-05"/>
    </inertial>
    <visual><geometry><box size="0.06 0.08 0.004"/></geometry></visual>
    <collision><geometry><box size="0.06 0.08 0.004"/></geometry></collision>
  </link>
  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.074"/>
      <inertia ixx="7.153333333333334e-05" ixy="0" ixz="0" iyy="7.153333333333334e-05" iyz="0" izz="0.00012333333333333334"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.04"/></geometry></visual>
    <collision><geometry><box size="0.1 0.1 0.04"/></geometry></collision>
  </link>
  <joint name="spring" type="prismatic">
    <parent link="stepper"/>
    <child link="body"/>
    <origin xyz="0 0 0.043" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.021" upper="0.037" effort="0" velocity="0"/>
  </joint>
</robot>
