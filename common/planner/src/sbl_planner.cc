#include "adcc/planner/sbl_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "adcc/base/errors.h"
#include "detail/plan_clock.h"

namespace adcc {
namespace {

constexpr int kNoParent = -1;

// One milestone. The edge to its parent is lazy: `edge_checked` turns true only when the checker
// has passed that segment (certified for adaptive / refined, sampled at delta for fixed).
struct Milestone {
  Config q;
  int tree = 0;
  int parent = kNoParent;
  bool edge_checked = false;
  std::vector<int> children;
  uint64_t cell = 0;
  size_t slot = 0;  ///< index in its tree's `members`
};

struct Tree {
  std::vector<int> members;
  std::unordered_map<uint64_t, std::vector<int>> cells;  ///< the density grid
};

class Roadmap {
 public:
  Roadmap(const PlanningSpace& space, const SblOptions& o, std::mt19937_64& rng) : space_(space), o_(o), rng_(rng) {
    range_ = space.upper - space.lower;
    for (Eigen::Index j = 0; j < range_.size(); ++j)
      if (!(range_[j] > 0)) range_[j] = 0;  // a fixed joint (lower == upper): no sampling along it
    connect_distance_ = o.connect_fraction * range_.norm();
    ChooseGrid();
  }

  std::vector<Milestone> nodes;
  Tree trees[2];

  int Add(const Config& q, int tree, int parent) {
    const int id = static_cast<int>(nodes.size());
    nodes.push_back({q, tree, parent, false, {}, 0, 0});
    if (parent != kNoParent) nodes[parent].children.push_back(id);
    Insert(id);
    return id;
  }

  /// A milestone of `tree` with probability inverse to its grid cell's population (SBL).
  int Pick(int tree) {
    const std::vector<int>& members = trees[tree].members;
    int m = members[Uniform(members.size())];
    for (int attempt = 0; attempt < 32; ++attempt) {
      const size_t crowd = trees[tree].cells[nodes[m].cell].size();
      if (std::uniform_real_distribution<double>(0, 1)(rng_) * static_cast<double>(crowd) < 1.0) break;
      m = members[Uniform(members.size())];
    }
    return m;
  }

  /// A configuration around `q` at neighbourhood scale `scale` (fraction of each joint's range).
  Config Around(const Config& q, double scale) {
    Config out = q;
    for (Eigen::Index j = 0; j < q.size(); ++j) {
      out[j] += scale * range_[j] * std::uniform_real_distribution<double>(-1, 1)(rng_);
      out[j] = std::clamp(out[j], space_.lower[j], space_.upper[j]);
    }
    return out;
  }

  /// The nearest milestone of `tree` in q's grid cell within the connection distance, or -1.
  int NearestInCell(int tree, const Config& q) {
    auto it = trees[tree].cells.find(CellOf(q));
    if (it == trees[tree].cells.end()) return -1;
    int best = -1;
    double best_d = connect_distance_;
    for (int id : it->second) {
      const double d = (nodes[id].q - q).norm();
      if (d <= best_d) best = id, best_d = d;
    }
    return best;
  }

  /// Moves the subtree now hanging below `root` (by children links) into `tree`.
  void MoveSubtree(int root, int tree) {
    std::vector<int> stack{root};
    while (!stack.empty()) {
      const int id = stack.back();
      stack.pop_back();
      Erase(id);
      nodes[id].tree = tree;
      Insert(id);
      for (int c : nodes[id].children) stack.push_back(c);
    }
  }

  void Regrid() {
    ChooseGrid();
    for (Tree& t : trees) t.cells.clear();
    for (int tree = 0; tree < 2; ++tree)
      for (int id : trees[tree].members) {
        nodes[id].cell = CellOf(nodes[id].q);
        trees[tree].cells[nodes[id].cell].push_back(id);
      }
  }

 private:
  size_t Uniform(size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }

  void ChooseGrid() {
    // Two distinct joints that can move (one when the space has one).
    std::vector<int> movable;
    for (Eigen::Index j = 0; j < range_.size(); ++j)
      if (range_[j] > 0) movable.push_back(static_cast<int>(j));
    dims_.clear();
    if (movable.empty()) return;
    std::shuffle(movable.begin(), movable.end(), rng_);
    dims_.assign(movable.begin(), movable.begin() + std::min<size_t>(2, movable.size()));
  }

  uint64_t CellOf(const Config& q) const {
    uint64_t key = 0;
    for (int d : dims_) {
      const double u = (q[d] - space_.lower[d]) / range_[d];
      const auto c = static_cast<uint64_t>(std::clamp(static_cast<int>(u * o_.grid_cells), 0, o_.grid_cells - 1));
      key = key * static_cast<uint64_t>(o_.grid_cells) + c;
    }
    return key;
  }

  void Insert(int id) {
    Milestone& m = nodes[id];
    Tree& t = trees[m.tree];
    m.cell = CellOf(m.q);
    m.slot = t.members.size();
    t.members.push_back(id);
    t.cells[m.cell].push_back(id);
  }

  void Erase(int id) {
    Milestone& m = nodes[id];
    Tree& t = trees[m.tree];
    const int last = t.members.back();
    t.members[m.slot] = last;
    nodes[last].slot = m.slot;
    t.members.pop_back();
    std::vector<int>& cell = t.cells[m.cell];
    cell.erase(std::find(cell.begin(), cell.end(), id));
    if (cell.empty()) t.cells.erase(m.cell);
  }

  const PlanningSpace& space_;
  const SblOptions& o_;
  std::mt19937_64& rng_;
  VecX range_;
  double connect_distance_ = 0;
  std::vector<int> dims_;
};

// The candidate path through the bridge a (tree 0) -- b (tree 1): milestone ids from the start
// root to the goal root; edge i joins ids[i] and ids[i + 1], `bridge` is the index of a -- b.
struct Candidate {
  std::vector<int> ids;
  size_t bridge = 0;
};

Candidate Through(const Roadmap& map, int a, int b) {
  Candidate c;
  for (int id = a; id != kNoParent; id = map.nodes[id].parent) c.ids.push_back(id);
  std::reverse(c.ids.begin(), c.ids.end());
  c.bridge = c.ids.size() - 1;
  for (int id = b; id != kNoParent; id = map.nodes[id].parent) c.ids.push_back(id);
  return c;
}

// Whether edge i of the candidate is known to pass (the bridge carries its own flag).
bool EdgeChecked(const Roadmap& map, const Candidate& c, size_t i, bool bridge_checked) {
  if (i < c.bridge) return map.nodes[c.ids[i + 1]].edge_checked;  // child is the later one in tree 0
  if (i > c.bridge) return map.nodes[c.ids[i]].edge_checked;      // child is the earlier one in tree 1
  return bridge_checked;
}

// Removes the candidate's edge `bad` (SBL): the bridge is dropped; an edge inside a tree is cut
// and the milestones it separated from their root are re-hung, through the bridge, below the
// other tree's end of it (parents reversed along the chain, each edge keeping its flag).
void Cut(Roadmap& map, const Candidate& c, size_t bad, bool bridge_checked) {
  if (bad == c.bridge) return;
  const size_t n = c.ids.size();
  // Walk from the cut towards the bridge in tree `from`; `to` is the other tree.
  const bool in_start_tree = bad < c.bridge;
  std::vector<int> chain;  // from the node just past the cut to the bridge end in this tree
  if (in_start_tree)
    for (size_t i = bad + 1; i <= c.bridge; ++i) chain.push_back(c.ids[i]);
  else
    for (size_t i = bad; i > c.bridge; --i) chain.push_back(c.ids[i]);
  const int anchor = in_start_tree ? c.ids[c.bridge + 1] : c.ids[c.bridge];  // the other tree's end
  (void)n;
  // Old flags of the chain's edges: chain[k]'s new parent is chain[k + 1] (the anchor for the
  // last), and that edge is the one chain[k + 1] used to hang from chain[k] by.
  std::vector<bool> new_flag(chain.size());
  for (size_t k = 0; k + 1 < chain.size(); ++k) new_flag[k] = map.nodes[chain[k + 1]].edge_checked;
  new_flag.back() = bridge_checked;
  // Detach the chain's first node from the cut edge.
  {
    const int first = chain.front();
    std::vector<int>& siblings = map.nodes[map.nodes[first].parent].children;
    siblings.erase(std::find(siblings.begin(), siblings.end(), first));
  }
  for (size_t k = 0; k < chain.size(); ++k) {
    const int id = chain[k];
    const int new_parent = k + 1 < chain.size() ? chain[k + 1] : anchor;
    if (k + 1 < chain.size()) {  // id was chain[k + 1]'s parent: reverse that link
      std::vector<int>& kids = map.nodes[id].children;
      kids.erase(std::find(kids.begin(), kids.end(), chain[k + 1]));
    }
    map.nodes[id].parent = new_parent;
    map.nodes[id].edge_checked = new_flag[k];
    map.nodes[new_parent].children.push_back(id);
  }
  map.MoveSubtree(chain.back(), map.nodes[anchor].tree);
}

std::string Describe(const PlanningSpace& space, const CheckResult& r) {
  if (r.verdict == Verdict::kColliding && r.witness) {
    auto name = [&](uint32_t i) { return i < space.object_names.size() ? space.object_names[i] : std::to_string(i); };
    return "collides (" + name(r.witness->a) + " with " + name(r.witness->b) + ", within epsilon + clearance)";
  }
  return std::string(VerdictName(r.verdict)) + (r.message.empty() ? "" : ": " + r.message);
}

}  // namespace

SblPlanner::SblPlanner(PathChecker& checker, SblOptions options) : checker_(checker), options_(std::move(options)) {}

PlanResult SblPlanner::Solve(const Config& start, const Config& goal, const PlanControl& control) {
  internal::PlanClock clock(control);
  PlanResult result;
  result.certified = options_.check.method != CheckMethod::kFixed;
  PlanProgress& progress = result.progress;
  const PlanningSpace& space = checker_.space();
  auto finish = [&](PlanStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    clock.Report(progress, true);
    return result;
  };

  // The query: well-formed, inside the limits, and free (a colliding start has no path).
  try {
    space.Validate(start, "start");
    space.Validate(goal, "goal");
  } catch (const InputError& e) {
    return finish(PlanStatus::kInvalidQuery, e.what());
  }
  {
    std::vector<CheckResult> ends = checker_.CheckConfigs({start, goal}, options_.check, clock.check_control());
    progress.configs_checked += ends.size();
    for (const CheckResult& r : ends) result.check_stats += r.stats;
    for (size_t i = 0; i < ends.size() && i < 2; ++i) {
      if (ends[i].verdict == Verdict::kFree) continue;
      const char* which = i == 0 ? "start" : "goal";
      if (ends[i].verdict == Verdict::kColliding)
        return finish(PlanStatus::kInvalidQuery, std::string(which) + " " + Describe(space, ends[i]));
      if (auto stop = clock.Stopped()) return finish(*stop, clock.StopMessage());
      return finish(PlanStatus::kCheckerFailed, std::string(which) + " could not be checked: " + Describe(space, ends[i]));
    }
    if (ends.size() != 2) return finish(PlanStatus::kCheckerFailed, "the checker lost the query's configurations");
  }

  std::mt19937_64 rng(options_.seed);
  Roadmap map(space, options_, rng);
  map.Add(start, 0, kNoParent);
  map.Add(goal, 1, kNoParent);
  progress.milestones = 2;
  // The straight segment first: an easy query needs no roadmap.
  int bridge_from = 0, bridge_to = 1;

  for (uint64_t iteration = 0;; ++iteration) {
    if (auto stop = clock.Stopped()) return finish(*stop, clock.StopMessage());
    if (options_.max_milestones != 0 && progress.milestones >= options_.max_milestones)
      return finish(PlanStatus::kIterationLimit,
                    "no path within " + std::to_string(options_.max_milestones) + " milestones");
    clock.Report(progress, false);

    if (bridge_from < 0) {
      // (1) Expand one tree, alternately: a new milestone around a picked one, edge unchecked.
      ++progress.iterations;
      if (options_.regrid_every > 0 && iteration % static_cast<uint64_t>(options_.regrid_every) == 0) map.Regrid();
      const int tree = static_cast<int>(iteration % 2);
      const int from = map.Pick(tree);
      int added = -1;
      double scale = options_.rho;
      for (int attempt = 0; attempt < std::max(1, options_.tries); ++attempt, scale *= 0.5) {
        const Config q = map.Around(map.nodes[from].q, scale);
        std::vector<CheckResult> r = checker_.CheckConfigs({q}, options_.check, clock.check_control());
        ++progress.configs_checked;
        if (!r.empty()) result.check_stats += r.front().stats;
        if (!r.empty() && r.front().verdict == Verdict::kFree) {
          added = map.Add(q, tree, from);
          ++progress.milestones;
          break;
        }
        if (!r.empty() && r.front().verdict == Verdict::kColliding) continue;
        if (auto stop = clock.Stopped()) return finish(*stop, clock.StopMessage());
        return finish(PlanStatus::kCheckerFailed,
                      "a milestone could not be checked: " + (r.empty() ? std::string("no answer") : Describe(space, r.front())));
      }
      if (added < 0) continue;
      // (2) Link it to the nearest milestone of the other tree in its grid cell, if close.
      const int other = map.NearestInCell(1 - tree, map.nodes[added].q);
      if (other < 0) continue;
      bridge_from = tree == 0 ? added : other;
      bridge_to = tree == 0 ? other : added;
    }

    // (3) Check the whole candidate path at once: the runs of edges not yet checked, each run
    // one multi-segment path (its segments' queues interleaved), in one call that stops at
    // the first collision. Edges checked before, and the queues of edges left open, are the
    // checker's cache's business.
    const Candidate c = Through(map, bridge_from, bridge_to);
    bridge_from = bridge_to = -1;
    bool bridge_checked = false;
    std::vector<std::vector<Config>> runs;
    std::vector<size_t> run_first;  // the candidate edge index of each run's first segment
    for (size_t i = 0; i + 1 < c.ids.size(); ++i) {
      if (EdgeChecked(map, c, i, bridge_checked)) continue;
      if (run_first.empty() || run_first.back() + runs.back().size() - 1 != i) {
        run_first.push_back(i);
        runs.push_back({map.nodes[c.ids[i]].q});
      }
      runs.back().push_back(map.nodes[c.ids[i + 1]].q);
      ++progress.segments_checked;
    }
    ++progress.candidates;
    PathCheckControl check_control = clock.check_control();
    check_control.stop_at_first_collision = true;
    std::vector<CheckResult> verdicts = runs.empty() ? std::vector<CheckResult>{}
                                                     : checker_.Check(runs, options_.check, check_control);
    if (verdicts.size() != runs.size()) return finish(PlanStatus::kCheckerFailed, "the checker lost a candidate path");
    bool all_free = true;
    std::vector<size_t> rejected;
    for (size_t r = 0; r < runs.size(); ++r) {
      const CheckResult& v = verdicts[r];
      result.check_stats += v.stats;
      const size_t segments = runs[r].size() - 1;
      if (v.verdict == Verdict::kFree) {
        for (size_t s = 0; s < segments; ++s) {
          const size_t i = run_first[r] + s;
          if (i == c.bridge) bridge_checked = true;
          else map.nodes[i < c.bridge ? c.ids[i + 1] : c.ids[i]].edge_checked = true;
        }
        continue;
      }
      all_free = false;
      if (v.verdict == Verdict::kColliding && v.witness) {
        rejected.push_back(run_first[r] + static_cast<size_t>(std::clamp<int32_t>(v.witness->segment, 0, static_cast<int32_t>(segments) - 1)));
      } else if (v.verdict == Verdict::kUndecided && v.error == ErrorCode::kCancelled) {
        if (control.cancel != nullptr && control.cancel->load()) return finish(PlanStatus::kCancelled, "cancelled");
        // stopped by another run's collision: its queues stay cached for the next candidate
      } else if (v.verdict == Verdict::kUndecided &&
                 (v.error == ErrorCode::kBudgetExhausted || v.error == ErrorCode::kResolutionLimit)) {
        // Not provably free within the budget: reject it like a collision (never returned),
        // at its bridge when the run holds it, else at the run's first edge.
        const size_t last = run_first[r] + segments - 1;
        rejected.push_back(run_first[r] <= c.bridge && c.bridge <= last ? c.bridge : run_first[r]);
      } else if (auto stop = clock.Stopped()) {
        return finish(*stop, clock.StopMessage());
      } else {
        return finish(PlanStatus::kCheckerFailed, "a candidate path could not be checked: " + Describe(space, v));
      }
    }
    if (all_free) {
      for (int id : c.ids) result.path.push_back(map.nodes[id].q);
      return finish(PlanStatus::kSolved, "");
    }
    // One cut per call: the first rejected edge (a later cut could refer to edges the first moved).
    if (!rejected.empty()) {
      ++progress.segments_rejected;
      Cut(map, c, rejected.front(), bridge_checked);
    }
  }
}

}  // namespace adcc
