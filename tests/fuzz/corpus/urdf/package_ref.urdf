<?xml version="1.0"?>
<!-- Outside its package: package:// resolves only with MeshSearchPath{pkgs}. -->
<robot name="package_ref">
  <link name="body">
    <collision><geometry><mesh filename="package://adcc_test_pkg/meshes/cube.obj"/></geometry></collision>
  </link>
</robot>
