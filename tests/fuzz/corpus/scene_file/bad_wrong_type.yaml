robots:
  - name: a
    urdf: ../urdf/arm3r.urdf
  - name: b
    urdf: ../urdf/arm3r.urdf
    base: {xyz: {x: 1, y: 0, z: 0}}
