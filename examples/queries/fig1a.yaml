# Random-walk query (docs/query-format.md): Fig. 1a, two skinny 20-DOF arms through three thin tori.
# Table VII (Section V-E): "starting at a configuration where both linkages stand straight up
# through the three rings, we performed a random walk of collision-free steps until both
# linkages lie entirely below the rings, hence were retracted from the rings", then smoothed the
# walk. The builtin linkages hang from a mount above the obstacles, so q = 0 (every joint
# straight) threads them through, and the walk retracts them upward. No goal: the walk has none.
scene: builtin:fig1a
queries:
  - name: threaded_walk
    description: >
      Table VII, environment 1a (Fig. 1a: two skinny 20-DOF arms, 320 triangles each, and three
      fixed thin tori, 6,000 triangles each). Start: both arms straight, threaded through the
      holes of all three rings (the paper's "stand straight up through the three rings"); joints
      arm after arm, 20 each. Random walk of collision-free steps until both arms are out of the
      rings, then shortcut smoothing (paper: 40,439 segments in 82 s; N = 1,000 shortcuts leave
      0.06 of the length).
    start: [
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
