# Planning query (docs/query-format.md): Fig. 12d, six F 200 stand-ins with torches around a
# coarse car body (36 joints). Tables IV and V (Section V-D): the paper gives no configurations,
# only "a pair of query configurations in a given environment", so these were picked by a seeded
# search: start and goal collision-free at epsilon 1e-3, the straight segment between them
# colliding, and the pair joined by a bidirectional RRT with certified segments.
scene: builtin:fig12d
queries:
  - name: home_to_underbody
    description: >
      Tables IV and V, environment 12d (Fig. 12d: six F 200, 6 x 2,502 triangles, around a car
      body, 4,016 triangles). Start: all six arms at home, q = 0, outside the car body (forearms
      pointing at it and stopping short). Goal: every torch tip is below the body's underside
      along its sills (z < 0.25, |y| < 0.8 IRB metres), as for welding the underbody. The straight
      segment drives the torches through the body's sides; a path lowers each arm beside the body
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
      -0.2875, 1.7077, -0.6166, -0.2608, -0.9171, 0.2507,
      0.4160, 1.4635, -0.6884, 2.3190, 0.3359, 2.2216,
      0.4625, 1.4426, -0.3044, 0.5296, -1.0850, 1.1929,
      -0.2818, 1.9081, -0.9802, 2.4097, 0.9345, 1.4289,
      -0.3380, 1.0414, -0.1558, 2.9059, 0.4858, 1.8062,
      -0.3235, 1.4801, -0.7921, -1.8431, 0.5900, -0.6142]
