robots:
  - urdf: ../urdf/arm3r.urdf
obstacles:
  - name: rail
    capsule: {radius: 0.05, length: -0.4}
