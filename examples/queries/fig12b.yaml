# Planning query (docs/query-format.md): Fig. 12b, the IRB 2400 in a workshop. Tables IV and V
# (Section V-D): the paper gives no configurations, only "a pair of query configurations in a
# given environment", so these were picked by a seeded search: start and goal collision-free at
# epsilon 1e-3 with both the procedural arm and the shared IRB 2400 URDF, the straight segment
# between them colliding, and the pair joined by a bidirectional RRT with certified segments.
scene: builtin:fig12b
queries:
  - name: tray_to_shelf
    description: >
      Tables IV and V, environment 12b (Fig. 12b: IRB 2400, 5,450 triangles, in a workshop, 74,681
      triangles). Start: the tool hangs over the tray of small parts on the workbench ahead of the
      robot (flange at about (1.36, -0.20, 0.87) IRB metres). Goal: it reaches into the second
      compartment of the shelves on the left, between the boards at 0.75 and 1.2 (at about (0.53,
      1.51, 1.00)). The straight segment drags the arm through the bench clutter and the shelf; a
      path lifts out of the tray, turns in the open middle of the workshop and enters the
      compartment.
    start: [-0.0661, 0.7196, -0.3688, 2.3593, -1.0445, -0.4830]
    goal: [1.2306, 0.9100, -0.7219, -2.4868, -0.0689, -1.9884]
