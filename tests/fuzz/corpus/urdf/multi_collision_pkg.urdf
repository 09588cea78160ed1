<?xml version="1.0"?>
<!-- Inside package adcc_test_pkg: one relative mesh, one package:// mesh,
     three primitives, a continuous joint. -->
<robot name="multi_collision">
  <link name="base"/>
  <link name="wheel">
    <collision name="hub">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.3" length="0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 1" rpy="0 0 0"/>
      <geometry><sphere radius="0.1"/></geometry>
    </collision>
    <collision>
      <origin xyz="2 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.2 0.3"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 5 0" rpy="0 0 0"/>
      <geometry><mesh filename="../meshes/cube.obj" scale="2 2 2"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -3" rpy="0 0 0"/>
      <geometry><mesh filename="package://adcc_test_pkg/meshes/square.stl"/></geometry>
    </collision>
  </link>
  <link name="no_geometry"/>
  <joint name="spin" type="continuous">
    <parent link="base"/>
    <child link="wheel"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 3 4"/>
  </joint>
  <joint name="fixed_extra" type="fixed">
    <parent link="wheel"/>
    <child link="no_geometry"/>
  </joint>
</robot>
