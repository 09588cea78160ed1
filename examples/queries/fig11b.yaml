# Planning query (docs/query-format.md): Fig. 11b, the F 200 stand-in with an arc-welding gun in
# a cage. Tables IV and V (Section V-D): the paper gives no configurations, only "a pair of
# query configurations in a given environment", so these were picked by a seeded search: start
# and goal collision-free at epsilon 1e-3, the straight segment between them colliding, and the
# pair joined by a bidirectional RRT with certified segments.
scene: builtin:fig11b
queries:
  - name: front_to_right
    description: >
      Tables IV and V, environment 11b (Fig. 11b: F 200 with an arc-welding gun, 2,502 triangles,
      in a cage, 432 triangles). Start: the bent gun pokes out of the cage between the bars of the
      front wall (+x; nozzle at about (1.52, -0.48, 0.98) IRB metres). Goal: the nozzle pokes out
      of the right wall (-y; at about (0.04, -1.64, 1.38)). The straight segment swings the gun
      through the bars (the Fig. 1b difficulty: a small turn of the base passes the gun through an
      obstacle); a path pulls the gun back inside first.
    start: [-0.4151, 0.7798, -0.9410, -2.7914, -1.3823, -0.1086]
    goal: [-1.3705, 0.6524, -0.9377, 2.0063, -0.7395, -1.9122]
