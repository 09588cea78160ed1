robots:
  - urdf: ../urdf/no_such_robot.urdf
