# One arm and a capsule rail (issue 32: exact primitives, a capsule kept as one).
robots:
  - urdf: ../urdf/arm3r.urdf
obstacles:
  - name: rail
    capsule: {radius: 0.05, length: 0.4}
    pose: {xyz: [0.6, 0.3, 0.2], rpy: [1.5707963, 0, 0]}
