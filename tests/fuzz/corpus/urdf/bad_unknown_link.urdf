<?xml version="1.0"?>
<robot name="bad_link_ref">
  <link name="a"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
  <link name="b"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
  <joint name="dangling" type="fixed">
    <parent link="a"/>
    <child link="nowhere"/>

  </joint>
</robot>
