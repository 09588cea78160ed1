# Random-walk query (docs/query-format.md): Fig. 11c with nine 20-DOF arms, one per lattice hole.
# Table VII (Section V-E): "starting at a configuration where both linkages stand straight up
# through the three rings, we performed a random walk of collision-free steps until both
# linkages lie entirely below the rings, hence were retracted from the rings", then smoothed the
# walk. The builtin linkages hang from a mount above the obstacles, so q = 0 (every joint
# straight) threads them through, and the walk retracts them upward. No goal: the walk has none.
scene: builtin:fig11c_9
queries:
  - name: threaded_walk
    description: >
      Table VII, environment 11c with 9 linkages ("9 identical linkages, each threaded through a
      different set of grid holes in their initial configuration"). Start: all nine arms straight,
      arm k through hole k of every grid (180 joints, arm after arm, 20 per arm: two rows here per
      arm). Random walk until every arm is out of the lattice, then smoothing (paper: 47,744
      segments in 823 s; N = 6,000 shortcuts leave 0.25 of the length).
    start: [
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
      0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
