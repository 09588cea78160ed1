# Planning query (docs/query-format.md): Fig. 12c, six IRB 2400 around a car body (36 joints).
# Tables IV and V (Section V-D): the paper gives no configurations, only "a pair of query
# configurations in a given environment", so these were picked by a seeded search: start and
# goal collision-free at epsilon 1e-3 with both the procedural arm and the shared IRB 2400 URDF,
# the straight segment between them colliding, and the pair joined by a bidirectional RRT with
# certified segments.
scene: builtin:fig12c
queries:
  - name: home_to_underbody
    description: >
      Tables IV and V, environment 12c (Fig. 12c: six IRB 2400, 6 x 3,594 triangles, around a car
      body, 19,668 triangles). Start: all six arms at home, q = 0, outside the car body (forearms
      pointing at it and stopping short). Goal: every wrist is below the body's underside along
      its sills (z < 0.25, |y| < 0.8 IRB metres), as for welding the underbody. The straight
      segment drives the wrists through the body's sides; a path lowers each arm beside the body
      and reaches in below it, neighbours keeping clear of each other. Six arms: joints robot
      after robot, six per row.
    start: [
      0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0]
    goal: [
      -0.5551, 1.5457, -0.8078, 2.6491, 0.3922, 2.4869,
      -0.1119, 1.8831, -0.7886, -0.2362, 0.1146, -3.1096,
      0.4747, 1.6738, -0.9503, -2.1488, 0.1627, 2.3991,
      -0.5508, 1.5850, -0.6854, -0.1423, -1.1792, -0.0893,
      0.4450, 1.7390, -0.9362, 2.5582, -1.1785, -0.4300,
      -0.3971, 1.5624, -0.9154, -0.4666, 1.2183, 2.9277]
