<?xml version="1.0"?>
<!-- A mesh path with no file name: refused before assimp, whose OBJ importer aborts on it
     (found by fuzz_urdf, issue 19). -->
<robot name="bad_mesh_no_file_name">
  <link name="body">
    <collision><geometry><mesh filename="package://adcc_test_pkg/meshes/cube.obj/"/></geometry></collision>
  </link>
</robot>
