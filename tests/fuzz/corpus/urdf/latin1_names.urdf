<?xml version="1.0" encoding="ISO-8859-1"?>
<!-- A Latin-1 file: the link, joint and robot names hold the byte 0xE9 (e-acute in Latin-1),
     which is not valid UTF-8. The loaders must turn it into U+FFFD. -->
<robot name="robot_é">
  <link name="base">
    <collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
  </link>
  <link name="bras_é">
    <collision><origin xyz="0.5 0 0"/><geometry><box size="1 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="épaule" type="revolute">
    <parent link="base"/>
    <child link="bras_é"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
