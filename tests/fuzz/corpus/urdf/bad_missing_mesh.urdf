<?xml version="1.0"?>
<robot name="bad_missing_mesh">
  <link name="link_3">
    <collision><geometry><box size="1 1 1"/></geometry></collision>
    <collision><geometry><mesh filename="package://x/y.stl"/></geometry></collision>
  </link>
</robot>
