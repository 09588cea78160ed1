robots:
  - name: arm
    urdf: ../urdf/arm3r.urdf
obstacles:
  - {name: box1, box: [1, 1, 1]}
  - {name: arm, sphere: {radius: 1}}
