robots:
  - urdf: ../urdf/arm3r.urdf
    base: {xyz: [1e308, 0, -1e308]}
obstacles:
  - name: big
    sphere: {radius: 1e308}
