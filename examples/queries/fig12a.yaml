# Planning query (docs/query-format.md): Fig. 12a, the F 200 stand-in with a torch by a machine
# tool. Tables IV and V (Section V-D): the paper gives no configurations, only "a pair of query
# configurations in a given environment", so these were picked by a seeded search: start and
# goal collision-free at epsilon 1e-3, the straight segment between them colliding, and the pair
# joined by a bidirectional RRT with certified segments.
scene: builtin:fig12a
queries:
  - name: outside_to_spindle
    description: >
      Tables IV and V, environment 12a (Fig. 12a: F 200 with an arc-welding gun, 2,502 triangles,
      and a machine tool, 34,171 triangles). Start: the torch is outside the machine, turned away
      to the right (torch tip at about (-1.03, -1.09, 0.69) IRB metres). Goal: the torch tip is
      inside the machine's guarded work area, over the table by the workpiece and below the
      spindle head (at about (2.08, -0.10, 1.04)). The straight segment passes the torch through
      the machine's guards; a path enters the work area through its open front.
    start: [-2.2161, 0.9104, 0.3657, -2.8550, 1.8590, -0.8265]
    goal: [-0.0153, 1.0786, -1.0008, -2.3345, 0.1597, 1.9062]
