# A MoveIt PlanningScene (moveit_msgs/PlanningScene) for tests/data/urdf/arm3r.urdf: one object of
# each primitive type, a mesh, an attached box on link_3 and an allowed-collision entry.
name: test_cell
robot_model_name: arm3r
robot_state:
  joint_state:
    name: [shoulder, elbow, wrist]
    position: [0, 0, 0.5]
  multi_dof_joint_state:
    joint_names: [virtual_joint]
    transforms: [{translation: [0, 0, 0], rotation: [0, 0, 0, 1]}]
    twist: []
    wrench: []
  attached_collision_objects:
    - link_name: link_3
      touch_links: [link_2]
      object:
        id: tool_box
        header: {frame_id: link_3}
        primitives: [{type: box, dimensions: [0.1, 0.1, 0.1]}]
        primitive_poses: [{position: [0.55, 0, 0], orientation: [0, 0, 0, 1]}]
fixed_frame_transforms:
  - child_frame_id: world
    transform: {translation: [0, 0, 0], rotation: [0, 0, 0, 1]}
allowed_collision_matrix:
  entry_names: [base_link, link_1, pillar]
  entry_values:
    - [false, true, false]
    - [true, false, true]
    - [false, true, false]
world:
  collision_objects:
    - id: pillar
      header: {frame_id: world}
      primitives: [{type: cylinder, dimensions: [1.0, 0.05]}]
      primitive_poses: [{position: [0.5, 0.5, 0], orientation: [0, 0, 0, 1]}]
    - id: ball
      primitives: [{type: sphere, dimensions: [0.1]}]
      primitive_poses: [{position: {x: -1.5, y: 0, z: 0}, orientation: {x: 0, y: 0, z: 0, w: 1}}]
    - id: cone_and_box
      pose: {position: [0, -1.5, 0], orientation: [0, 0, 0.7071068, 0.7071068]}
      primitives:
        - {type: cone, dimensions: [0.4, 0.1]}
        - {type: box, dimensions: [0.1, 0.1, 0.1]}
      primitive_poses:
        - {position: [0, 0, 0], orientation: [0, 0, 0, 1]}
        - {position: [0.3, 0, 0], orientation: [0, 0, 0, 1]}
    - id: wedge
      meshes:
        - vertices: [[0, 0, 0], [0.2, 0, 0], [0, 0.2, 0], {x: 0, y: 0, z: 0.2}]
          triangles: [{vertex_indices: [0, 2, 1]}, {vertex_indices: [0, 1, 3]}, [0, 3, 2], [1, 2, 3]]
      mesh_poses: [{position: [1.5, 1.5, 0], orientation: [0, 0, 0, 1]}]
