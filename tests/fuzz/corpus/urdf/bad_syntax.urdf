<?xml version="1.0"?>
<robot name="bad_syntax">
  <link name="a">
    <collision><geometry><box size="1 1 1"/></geometry></collision>
  <link name="b"/>
</robot>
