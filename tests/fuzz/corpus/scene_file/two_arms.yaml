# Two planar arms facing each other over a table, a sliding gripper as a moving obstacle.
name: two_arm_cell
reference_length: 2.5
exclude_adjacent: false
package_paths: [../pkgs]
robots:
  - name: left
    urdf: ../urdf/arm3r.urdf
    srdf: ../urdf/arm3r.srdf
    base: {xyz: [-1.0, 0, 0.5]}
  - name: right
    urdf: ../urdf/arm3r.urdf
    base: {xyz: [1.0, 0, 0.5], rpy: [0, 0, 3.141592653589793]}
moving_obstacles:
  - {name: slider, urdf: ../urdf/prismatic_mimic.urdf, base: {xyz: [0, 2, 0]}}
  - name: pkg_body
    urdf: ../urdf/package_ref.urdf    # its package:// mesh resolves through package_paths
obstacles:
  - name: table
    box: [1.0, 0.6, 0.05]
    pose: {xyz: [0, 0, 0.4], rpy: [0, 0, 0]}
  - name: post
    cylinder: {radius: 0.05, length: 1.2}
    pose: {xyz: [0, 0.5, 0.6]}
  - name: ball
    sphere: {radius: 0.1}
  - name: crate
    mesh: {file: ../meshes/cube.obj, scale: [0.5, 0.5, 1]}
    pose: {xyz: [0, -0.5, 0.25], rpy: [0, 0, 0.7853981633974483]}
disabled_pairs:
  - [left/link_1, table]
  - [right/base_link, table]
