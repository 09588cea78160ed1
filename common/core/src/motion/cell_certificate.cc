#include "adcc/motion/cell_certificate.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <vector>

#include "motion/detail/pair_box_proof.h"

namespace adcc {
namespace {

struct PendingBox {
  int32_t node;
  uint32_t depth;
  std::vector<double> lo, hi;
};

}  // namespace

CellTree BuildCellTree(const CompiledScene& scene, uint32_t p, const CellCertificateOptions& options) {
  CellTree tree;
  internal::PairBoxProof proof(scene, p);
  const auto& dims = proof.dims();
  if (dims.empty() || dims.size() > options.max_dims || options.max_boxes == 0) return tree;
  const auto dofs = scene.dofs();
  // Distinct ascending levels (a scene whose coarse threshold equals the fine one has one).
  std::vector<double> levels = {options.thresholds[0]};
  if (options.thresholds[1] > options.thresholds[0]) levels.push_back(options.thresholds[1]);
  PendingBox root{0, 0, {}, {}};
  for (int32_t k : dims) {
    tree.dims.push_back({k, 0, dofs[k].lower, dofs[k].upper});
    root.lo.push_back(dofs[k].lower);
    root.hi.push_back(dofs[k].upper);
  }
  tree.nodes.push_back({0.0, -1, 0, -1.0});
  std::deque<PendingBox> queue;  // breadth first: the largest uncertified boxes are split first
  queue.push_back(std::move(root));
  while (!queue.empty()) {
    PendingBox box = std::move(queue.front());
    queue.pop_front();
    ++tree.boxes;
    flat::CellNode& node = tree.nodes[box.node];
#ifdef ADCC_MUTATION_CELL_LIE
    // Mutation check (issue 19/20): every box "certified" without a proof. The oracle tests
    // must catch this build.
    const int passed = static_cast<int>(levels.size()) - 1;
#else
    const int passed = proof.Prove(box.lo, box.hi, levels, options.margin, /*centre=*/false);
#endif
    if (passed >= 0) {
      node.level = levels[passed];
      const double share = std::ldexp(1.0, -static_cast<int>(box.depth));
      for (size_t i = 0; i < 2; ++i)
        if (options.thresholds[i] > 0.0 && node.level >= options.thresholds[i]) tree.certified_volume[i] += share;
      continue;
    }
    // Not certified: split while the budget allows evaluating both halves (every box already
    // queued will be evaluated too). Boxes are not split past 2^-40 of their range: the
    // lambda of such a box is below any threshold, so only real contact stays uncertified.
    if (tree.boxes + queue.size() + 2 > options.max_boxes || box.depth >= 40 * dims.size()) continue;
    const size_t d = proof.WidestDim(box.lo, box.hi);
    const double mid = 0.5 * (box.lo[d] + box.hi[d]);
    if (!(box.lo[d] < mid && mid < box.hi[d])) continue;
    const auto child = static_cast<int32_t>(tree.nodes.size());
    node.dim = static_cast<int32_t>(d);
    node.split = mid;
    node.child = child;
    node.level = -1.0;
    tree.nodes.push_back({0.0, -1, 0, -1.0});  // invalidates `node`
    tree.nodes.push_back({0.0, -1, 0, -1.0});
    PendingBox left{child, box.depth + 1, box.lo, box.hi};
    PendingBox right{child + 1, box.depth + 1, std::move(box.lo), std::move(box.hi)};
    left.hi[d] = mid;
    right.lo[d] = mid;
    queue.push_back(std::move(left));
    queue.push_back(std::move(right));
  }
  return tree;
}

bool CellsCertifySegment(const CompiledScene& scene, uint32_t p, const double* q_a, const double* q_b, double t1,
                         double t2, double threshold, uint32_t max_leaves) {
  const flat::CellTreeRecord& t = scene.cell_tree(p);
  if (t.node_count == 0 || threshold > scene.cell_threshold()) return false;
  const auto dims = scene.cell_dims(t);
  const auto nodes = scene.cell_nodes(t);
  // Both ends inside the root box, and every joint value small enough that the rounding of
  // the walk's arithmetic stays far below the margin the boxes were proven with.
  for (const flat::CellDim& d : dims) {
    const double a = q_a[d.dof], b = q_b[d.dof];
    if (!(std::abs(a) <= kMaxCellCoordinate && std::abs(b) <= kMaxCellCoordinate)) return false;
    const double x1 = a + t1 * (b - a), x2 = a + t2 * (b - a);
    if (!(std::min(x1, x2) >= d.lower && std::max(x1, x2) <= d.upper)) return false;
  }
  struct Piece {
    int32_t node;
    double u0, u1;
  };
  Piece stack[128];  // depth-first; a node pushes at most 2, and trees are at most 64 * 40 deep
  std::vector<Piece> overflow;  // only for very deep trees
  int top = 0;
  stack[top++] = {0, t1, t2};
  uint32_t leaves = 0;
  while (top > 0 || !overflow.empty()) {
    Piece pc;
    if (!overflow.empty()) {
      pc = overflow.back();
      overflow.pop_back();
    } else {
      pc = stack[--top];
    }
    const flat::CellNode& nd = nodes[pc.node];
    if (nd.dim < 0) {
      if (!(nd.level >= threshold) || ++leaves > max_leaves) return false;
      continue;
    }
    const double a = q_a[dims[nd.dim].dof];
    const double v = q_b[dims[nd.dim].dof] - a;
    const double x0 = a + pc.u0 * v, x1 = a + pc.u1 * v;
    auto push = [&](int32_t n, double u0, double u1) {
      if (top < 128) {
        stack[top++] = {n, u0, u1};
      } else {
        overflow.push_back({n, u0, u1});
      }
    };
    if (std::max(x0, x1) <= nd.split) {
      push(nd.child, pc.u0, pc.u1);
    } else if (std::min(x0, x1) >= nd.split) {
      push(nd.child + 1, pc.u0, pc.u1);
    } else {
      // The piece crosses the split (v != 0): the part below goes left, the part above right,
      // meeting at the same computed u, so the two parts cover the piece.
      const double u = std::clamp((nd.split - a) / v, pc.u0, pc.u1);
      if (v > 0) {
        push(nd.child, pc.u0, u);
        push(nd.child + 1, u, pc.u1);
      } else {
        push(nd.child, u, pc.u1);
        push(nd.child + 1, pc.u0, u);
      }
    }
  }
  return true;
}

double CellLevelAt(const CompiledScene& scene, uint32_t p, const double* q) {
  const flat::CellTreeRecord& t = scene.cell_tree(p);
  if (t.node_count == 0) return -1.0;
  const auto dims = scene.cell_dims(t);
  const auto nodes = scene.cell_nodes(t);
  for (const flat::CellDim& d : dims)
    if (!(std::abs(q[d.dof]) <= kMaxCellCoordinate && q[d.dof] >= d.lower && q[d.dof] <= d.upper)) return -1.0;
  int32_t n = 0;
  while (nodes[n].dim >= 0) n = nodes[n].child + (q[dims[nodes[n].dim].dof] <= nodes[n].split ? 0 : 1);
  return nodes[n].level;
}

std::vector<PairCellReport> ReportCells(const CompiledScene& scene) {
  std::vector<PairCellReport> out;
  for (uint32_t p = 0; p < scene.pairs().size(); ++p) {
    const flat::CellTreeRecord& t = scene.cell_tree(p);
    if (t.node_count == 0) continue;
    out.push_back({p, t.dim_count, t.node_count, t.boxes, {t.certified_volume[0], t.certified_volume[1]}});
  }
  return out;
}

}  // namespace adcc
