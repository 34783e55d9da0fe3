<?xml version="1.0"?>
<!-- Written by tools/make_robots.py: a 12-DOF hexapod with flat disk feet. -->
<robot name="hexapod">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0011600000000000002" ixy="0" ixz="0" iyy="0.0034" iyz="0" izz="0.00424"/>
    </inertial>
    <visual><geometry><box size="0.18 0.1 0.04"/></geometry></visual>
  </link>
  <link name="lf_coxa">
    <inertial>
      <origin xyz="0 0.015 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="5e-07" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="2.5e-06"/>
    </inertial>
  </link>
  <link name="lf_leg">
    <inertial>
      <origin xyz="0 0.025 -0.035" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="3.700000000000001e-05" ixy="0" ixz="0" iyy="3.700000000000001e-05" iyz="0" izz="3.700000000000001e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0.05 -0.07" rpy="0 0 0"/>
      <geometry><mesh filename="foot.obj"/></geometry>
    </collision>
  </link>
  <joint name="lf_yaw" type="revolute">
    <parent link="base"/>
    <child link="lf_coxa"/>
    <origin xyz="0.07 0.05 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.8" upper="0.8" effort="2.0" velocity="20.0"/>
  </joint>
  <joint name="lf_lift" type="revolute">
    <parent link="lf_coxa"/>
    <child link="lf_leg"/>
    <origin xyz="0 0.03 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="1.0" effort="2.0" velocity="20.0"/>
  </joint>
  <link name="lm_coxa">
    <inertial>
      <origin xyz="0 0.015 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="5e-07" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="2.5e-06"/>
    </inertial>
  </link>
  <link name="lm_leg">
    <inertial>
      <origin xyz="0 0.025 -0.035" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="3.700000000000001e-05" ixy="0" ixz="0" iyy="3.700000000000001e-05" iyz="0" izz="3.700000000000001e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0.05 -0.07" rpy="0 0 0"/>
      <geometry><mesh filename="foot.obj"/></geometry>
    </collision>
  </link>
  <joint name="lm_yaw" type="revolute">
    <parent link="base"/>
    <child link="lm_coxa"/>
    <origin xyz="0.0 0.05 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.8" upper="0.8" effort="2.0" velocity="20.0"/>
  </joint>
  <joint name="lm_lift" type="revolute">
    <parent link="lm_coxa"/>
    <child link="lm_leg"/>
    <origin xyz="0 0.03 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="1.0" effort="2.0" velocity="20.0"/>
  </joint>
  <link name="lb_coxa">
    <inertial>
      <origin xyz="0 0.015 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="5e-07" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="2.5e-06"/>
    </inertial>
  </link>
  <link name="lb_leg">
    <inertial>
      <origin xyz="0 0.025 -0.035" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="3.700000000000001e-05" ixy="0" ixz="0" iyy="3.700000000000001e-05" iyz="0" izz="3.700000000000001e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0.05 -0.07" rpy="0 0 0"/>
      <geometry><mesh filename="foot.obj"/></geometry>
    </collision>
  </link>
  <joint name="lb_yaw" type="revolute">
    <parent link="base"/>
    <child link="lb_coxa"/>
    <origin xyz="-0.07 0.05 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.8" upper="0.8" effort="2.0" velocity="20.0"/>
  </joint>
  <joint name="lb_lift" type="revolute">
    <parent link="lb_coxa"/>
    <child link="lb_leg"/>
    <origin xyz="0 0.03 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="1.0" effort="2.0" velocity="20.0"/>
  </joint>
  <link name="rf_coxa">
    <inertial>
      <origin xyz="0 -0.015 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="5e-07" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="2.5e-06"/>
    </inertial>
  </link>
  <link name="rf_leg">
    <inertial>
      <origin xyz="0 -0.025 -0.035" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="3.700000000000001e-05" ixy="0" ixz="0" iyy="3.700000000000001e-05" iyz="0" izz="3.700000000000001e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.05 -0.07" rpy="0 0 0"/>
      <geometry><mesh filename="foot.obj"/></geometry>
    </collision>
  </link>
  <joint name="rf_yaw" type="revolute">
    <parent link="base"/>
    <child link="rf_coxa"/>
    <origin xyz="0.07 -0.05 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="2.0" velocity="20.0"/>
  </joint>
  <joint name="rf_lift" type="revolute">
    <parent link="rf_coxa"/>
    <child link="rf_leg"/>
    <origin xyz="0 -0.03 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.5" upper="1.0" effort="2.0" velocity="20.0"/>
  </joint>
  <link name="rm_coxa">
    <inertial>
      <origin xyz="0 -0.015 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="5e-07" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="2.5e-06"/>
    </inertial>
  </link>
  <link name="rm_leg">
    <inertial>
      <origin xyz="0 -0.025 -0.035" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="3.700000000000001e-05" ixy="0" ixz="0" iyy="3.700000000000001e-05" iyz="0" izz="3.700000000000001e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.05 -0.07" rpy="0 0 0"/>
      <geometry><mesh filename="foot.obj"/></geometry>
    </collision>
  </link>
  <joint name="rm_yaw" type="revolute">
    <parent link="base"/>
    <child link="rm_coxa"/>
    <origin xyz="0.0 -0.05 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="2.0" velocity="20.0"/>
  </joint>
  <joint name="rm_lift" type="revolute">
    <parent link="rm_coxa"/>
    <child link="rm_leg"/>
    <origin xyz="0 -0.03 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.5" upper="1.0" effort="2.0" velocity="20.0"/>
  </joint>
  <link name="rb_coxa">
    <inertial>
      <origin xyz="0 -0.015 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <inertia ixx="5e-07" ixy="0" ixz="0" iyy="2.5e-06" iyz="0" izz="2.5e-06"/>
    </inertial>
  </link>
  <link name="rb_leg">
    <inertial>
      <origin xyz="0 -0.025 -0.035" rpy="0 0 0"/>
      <mass value="0.06"/>
      <inertia ixx="3.700000000000001e-05" ixy="0" ixz="0" iyy="3.700000000000001e-05" iyz="0" izz="3.700000000000001e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.05 -0.07" rpy="0 0 0"/>
      <geometry><mesh filename="foot.obj"/></geometry>
    </collision>
  </link>
  <joint name="rb_yaw" type="revolute">
    <parent link="base"/>
    <child link="rb_coxa"/>
    <origin xyz="-0.07 -0.05 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="2.0" velocity="20.0"/>
  </joint>
  <joint name="rb_lift" type="revolute">
    <parent link="rb_coxa"/>
    <child link="rb_leg"/>
    <origin xyz="0 -0.03 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.5" upper="1.0" effort="2.0" velocity="20.0"/>
  </joint>
</robot>
