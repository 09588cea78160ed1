<?xml version="1.0"?>
<robot name="bad_floating">
  <link name="a"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
  <link name="b"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
  <joint name="free_body" type="floating">
    <parent link="a"/>
    <child link="b"/>

  </joint>
</robot>
