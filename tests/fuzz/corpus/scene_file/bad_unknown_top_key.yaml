robot:
  - urdf: ../urdf/arm3r.urdf
