# A MoveIt MotionPlanRequest (moveit_msgs/MotionPlanRequest) for scene.yaml, group "upper".
group_name: upper
planner_id: RRTConnect
allowed_planning_time: 5
num_planning_attempts: 1
max_velocity_scaling_factor: 0
max_acceleration_scaling_factor: 0
workspace_parameters:
  header: {frame_id: ""}
  min_corner: [-1, -1, -1]
  max_corner: [1, 1, 1]
start_state:
  joint_state:
    name: [shoulder, elbow, wrist]
    position: [-1.2, 0.3, 0.25]
goal_constraints:
  - joint_constraints:
      - {joint_name: shoulder, position: 1.2, tolerance_above: 0.001, tolerance_below: 0.001, weight: 1}
      - {joint_name: elbow, position: -0.3}
