package_paths: [../pkgs]
obstacles:
  - name: m
    mesh: {file: ../meshes/zup_mm.dae}
  - name: s
    mesh: {file: package://adcc_test_pkg/meshes/square.stl, scale: [2, 2, 2]}
