# Planning query (docs/query-format.md): Fig. 11a, the IRB 2400 in a cage of thin bars. Tables
# IV and V (Section V-D): the paper gives no configurations, only "a pair of query
# configurations in a given environment", so these were picked by a seeded search: start and
# goal collision-free at epsilon 1e-3 with both the procedural arm and the shared IRB 2400 URDF,
# the straight segment between them colliding, and the pair joined by a bidirectional RRT with
# certified segments.
scene: builtin:fig11a
queries:
  - name: front_to_left
    description: >
      Tables IV and V, environment 11a (Fig. 11a: IRB 2400, 2,991 triangles, in a cage of thin
      bars, 432 triangles). Start: the wrist reaches out of the cage between the bars of the front
      wall (+x; wrist centre at about (1.21, 0.51, 1.25) IRB metres). Goal: it reaches out between
      the bars of the left wall (+y; at about (-0.76, 1.22, 1.00)). The straight segment sweeps
      the forearm through the bars; a path pulls the arm back inside the cage, turns and threads
      it out through the other wall.
    start: [0.3508, 0.5955, -0.4587, -1.2190, -0.9386, -2.6579]
    goal: [2.1445, 0.8736, -0.7093, -0.2952, 1.0431, 2.2505]
