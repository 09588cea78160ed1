name: broken
robots:
  - urdf: ../urdf/arm3r.urdf
    base: {xyz: [0, 0, 0]
obstacles: []
