<?xml version="1.0"?>
<robot name="bad_empty_mesh">
  <link name="hollow">
    <collision><geometry><mesh filename="../meshes/no_triangles.obj"/></geometry></collision>
  </link>
</robot>
