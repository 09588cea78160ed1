robots:
  - urdf: ../urdf/arm3r.urdf
    bse: {xyz: [0, 0, 0]}
