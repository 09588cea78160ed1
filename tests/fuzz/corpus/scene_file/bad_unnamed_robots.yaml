robots:
  - urdf: ../urdf/arm3r.urdf
  - urdf: ../urdf/arm3r.urdf
