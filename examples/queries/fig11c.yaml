# Random-walk query (docs/query-format.md): Fig. 11c, one 20-DOF arm through an obstacle lattice.
# Table VII (Section V-E): "starting at a configuration where both linkages stand straight up
# through the three rings, we performed a random walk of collision-free steps until both
# linkages lie entirely below the rings, hence were retracted from the rings", then smoothed the
# walk. The builtin linkages hang from a mount above the obstacles, so q = 0 (every joint
# straight) threads them through, and the walk retracts them upward. No goal: the walk has none.
scene: builtin:fig11c
queries:
  - name: threaded_walk
    description: >
      Table VII, environment 11c with one linkage (Fig. 11c: a 20-DOF arm, 320 triangles, in an
      obstacle lattice, 384 triangles). Start: the arm straight, threaded through the centre hole
      of all four grids of the lattice. Random walk until the arm is out of the lattice, then
      smoothing (paper: 4,208 segments in 5.9 s; N = 500 shortcuts leave 0.11 of the length).
    start: [
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
