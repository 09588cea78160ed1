<?xml version="1.0"?>
<!-- A slider carrying a two-finger gripper whose right finger mimics the left one. -->
<robot name="gripper_slider">
  <link name="rail"><collision><geometry><box size="2 0.1 0.1"/></geometry></collision></link>
  <link name="carriage"><collision><geometry><box size="0.2 0.2 0.2"/></geometry></collision></link>
  <link name="finger_left"><collision><geometry><box size="0.02 0.02 0.1"/></geometry></collision></link>
  <link name="finger_right"><collision><geometry><box size="0.02 0.02 0.1"/></geometry></collision></link>
  <joint name="slide" type="prismatic">
    <parent link="rail"/>
    <child link="carriage"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="2 0 0"/>
    <limit lower="-0.9" upper="0.9" effort="1" velocity="1"/>
  </joint>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="carriage"/>
    <child link="finger_left"/>
    <origin xyz="0 0.05 0.15" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/>
  </joint>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="carriage"/>
    <child link="finger_right"/>
    <origin xyz="0 -0.05 0.15" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/>
    <mimic joint="finger_left_joint" multiplier="-1.5" offset="0.01"/>
  </joint>
</robot>
