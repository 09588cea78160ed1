name: café
robots:
  - name: röbot
    urdf: ../urdf/arm3r.urdf
obstacles:
  - name: täble
    box: [1, 1, 0.1]
