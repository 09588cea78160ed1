// SBL and A-SBL (METHOD.md 6, "PRM planning (V-D)"; Sanchez and Latombe's single-query,
// bi-directional, lazy planner): two trees of milestones rooted at the query configurations;
// each iteration (1) samples a milestone around an existing one and installs it without
// checking the edge, (2) links the new milestone to a nearby milestone of the other tree, and
// (3) checks the whole candidate path at once. A colliding segment is removed: the tree is cut
// there and the part beyond it joins the other tree through the bridge, while the work done on
// every other segment stays in the checker's partial-queue cache for later candidates.
//
// SBL is this planner over FIXED-RES-BISECTION (CheckMethod::kFixed at a resolution delta):
// it can return colliding paths. A-SBL is the same planner over ADAPTIVE-BISECTION or the
// refined checker (the default) at a clearance threshold epsilon: every path it returns is
// certified free.
//
//   LocalPathChecker checker(scene);
//   SblPlanner planner(checker, {.seed = 7});
//   PlanResult r = planner.Solve(q_start, q_goal, {.max_seconds = 10});
#pragma once

#include <cstdint>

#include "adcc/checker/check_types.h"
#include "adcc/planner/path_checker.h"
#include "adcc/planner/plan_types.h"

namespace adcc {

struct SblOptions {
  CheckOptions check;  ///< method, epsilon (A-SBL) or delta (SBL), budgets per candidate path
  uint64_t seed = 1;
  uint64_t max_milestones = 0;  ///< 0 = no limit
  /// Sampling neighbourhood: half-width per joint as a fraction of the joint's range. Each
  /// failed sample halves it, up to `tries` samples per iteration (SBL's shrinking radius).
  double rho = 0.25;
  int tries = 6;
  /// A bridge is tried between milestones of the two trees no farther apart than this
  /// fraction of the c-space box's diagonal.
  double connect_fraction = 0.25;
  /// Milestones are picked with probability inverse to the density of a 2-D grid over two
  /// joints, re-drawn at random every `regrid_every` iterations (SBL's density estimate).
  int grid_cells = 8;
  int regrid_every = 500;
};

class SblPlanner {
 public:
  /// `checker` is borrowed and used from the calling thread only.
  SblPlanner(PathChecker& checker, SblOptions options = {});

  /// Plans from `start` to `goal`. Never throws for bad input: a malformed, out-of-limits or
  /// colliding query is kInvalidQuery naming "start" or "goal" and why.
  PlanResult Solve(const Config& start, const Config& goal, const PlanControl& control = {});

 private:
  PathChecker& checker_;
  SblOptions options_;
};

}  // namespace adcc
