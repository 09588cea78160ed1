<?xml version="1.0"?>
<!-- FCL's classic rob.obj as a free-flying rigid body: three prismatic and three revolute
     joints (x, y, z, roll, pitch, yaw) stand in for the floating joint adcc does not support.
     Units are the mesh's own (about 6000 across the environment). The mesh stays in ../shared. -->
<robot name="rob">
  <link name="world_anchor"/>
  <link name="slide_x"/>
  <link name="slide_y"/>
  <link name="slide_z"/>
  <link name="turn_roll"/>
  <link name="turn_pitch"/>
  <link name="rob"><collision><geometry><mesh filename="../../../shared/models/fcl_env_rob/rob.obj"/></geometry></collision></link>
  <joint name="x" type="prismatic"><parent link="world_anchor"/><child link="slide_x"/><axis xyz="1 0 0"/><limit lower="-3000" upper="3000" effort="1" velocity="1"/></joint>
  <joint name="y" type="prismatic"><parent link="slide_x"/><child link="slide_y"/><axis xyz="0 1 0"/><limit lower="-3000" upper="3000" effort="1" velocity="1"/></joint>
  <joint name="z" type="prismatic"><parent link="slide_y"/><child link="slide_z"/><axis xyz="0 0 1"/><limit lower="-1500" upper="1500" effort="1" velocity="1"/></joint>
  <joint name="roll" type="revolute"><parent link="slide_z"/><child link="turn_roll"/><axis xyz="1 0 0"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
  <joint name="pitch" type="revolute"><parent link="turn_roll"/><child link="turn_pitch"/><axis xyz="0 1 0"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
  <joint name="yaw" type="revolute"><parent link="turn_pitch"/><child link="rob"/><axis xyz="0 0 1"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
</robot>
