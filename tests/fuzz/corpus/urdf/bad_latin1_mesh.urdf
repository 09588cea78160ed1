<?xml version="1.0" encoding="ISO-8859-1"?>
<!-- Latin-1 again; the mesh it names (with an 0xE9 byte) does not exist, so the error message
     quotes invalid UTF-8 from the file. -->
<robot name="r">
  <link name="pièce">
    <collision><geometry><mesh filename="modèle.stl"/></geometry></collision>
  </link>
</robot>
