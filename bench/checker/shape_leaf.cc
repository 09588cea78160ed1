// The leaf test against an exact primitive (issue 32 item 2): adcc's triangle-shape lower bound
// (shape_distance.h: alternating projections, certified by the support gap, GJK when they stall)
// against, in the same run, FCL's triangle-triangle distance (the leaf test of a tessellated
// obstacle) and FCL's own GJK triangle-shape distance (gjk_solver_indep). Triangles of a robot's
// size (5 cm) at random poses around the shape: far (up to 0.3 m), near (within 1 mm) and
// touching or overlapping. Writes bench/results/shape_leaf.md.
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/gjk_solver_indep.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>

#include <array>
#include <cstdio>
#include <random>
#include <sstream>

#include "adcc/geometry/primitive_shape.h"
#include "adcc/proximity/detail/shape_distance.h"
#include "support/bench_util.h"
#include "support/checker_bench.h"

namespace adcc {
namespace {

using Tri = std::array<Vec3, 3>;

std::string Fmt(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

flat::ShapeRecord Shape(ShapeKind kind) {
  flat::ShapeRecord s{};
  s.axis[0] = s.axis[4] = s.axis[8] = 1.0;
  s.kind = static_cast<int32_t>(kind);
  s.radius = 0.1;
  s.half_length = 0.15;
  switch (kind) {
    case ShapeKind::kBox: s.half[0] = 0.2, s.half[1] = 0.15, s.half[2] = 0.02; s.radius = s.half_length = 0; break;
    case ShapeKind::kSphere: s.half[0] = s.half[1] = s.half[2] = 0.1; s.half_length = 0; break;
    case ShapeKind::kCylinder: s.half[0] = s.half[1] = 0.1, s.half[2] = 0.15; break;
    case ShapeKind::kCapsule: s.half[0] = s.half[1] = 0.1, s.half[2] = 0.25; break;
  }
  return s;
}

// Triangles whose closest point to the shape is about `gap` away (their centroid pushed out of
// the shape's tight box along a random direction by gap; negative: overlapping).
std::vector<Tri> Triangles(const flat::ShapeRecord& s, double gap_lo, double gap_hi, size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1), g(gap_lo, gap_hi);
  std::vector<Tri> out(n);
  for (Tri& t : out) {
    Vec3 dir(u(rng), u(rng), u(rng));
    dir.normalize();
    // Scale onto the tight box's surface, then out by the gap.
    const Vec3 h(s.half[0], s.half[1], s.half[2]);
    const double k = 1.0 / (dir.cwiseAbs().cwiseQuotient(h)).maxCoeff();
    const Vec3 c = k * dir + g(rng) * dir;
    for (Vec3& v : t) v = c + 0.025 * Vec3(u(rng), u(rng), u(rng));
  }
  return out;
}

template <typename Fn>
double NsPer(const std::vector<Tri>& tris, Fn fn, int rounds) {
  double best = 1e300;
  volatile double sink = 0;
  for (int r = 0; r < rounds; ++r) {
    const double t0 = bench::Seconds();
    double acc = 0;
    for (const Tri& t : tris) acc += fn(t);
    sink = sink + acc;
    best = std::min(best, 1e9 * (bench::Seconds() - t0) / double(tris.size()));
  }
  return best;
}

template <typename FclShape>
double FclGjk(const FclShape& shape, const Tri& t) {
  static const fcl::detail::GJKSolver_indep<double> solver;
  double d = 0;
  solver.shapeTriangleDistance(shape, fcl::Transform3d::Identity(), t[0], t[1], t[2], &d, nullptr, nullptr);
  return d;
}

double FclGjkOf(const flat::ShapeRecord& s, const Tri& t) {
  switch (static_cast<ShapeKind>(s.kind)) {
    case ShapeKind::kBox: return FclGjk(fcl::Boxd(2 * s.half[0], 2 * s.half[1], 2 * s.half[2]), t);
    case ShapeKind::kSphere: return FclGjk(fcl::Sphered(s.radius), t);
    case ShapeKind::kCylinder: return FclGjk(fcl::Cylinderd(s.radius, 2 * s.half_length), t);
    case ShapeKind::kCapsule: return FclGjk(fcl::Capsuled(s.radius, 2 * s.half_length), t);
  }
  return 0;
}

}  // namespace
}  // namespace adcc

int main(int argc, char** argv) {
  using namespace adcc;
  auto args = bench::Args(argc, argv, {{"triangles", "20000"}, {"rounds", "5"}, {"seed", "1"}},
                          "[--triangles N per case] [--rounds R (best of)] [--seed S]");
  const size_t n = std::stoul(args["triangles"]);
  const int rounds = std::stoi(args["rounds"]);
  std::mt19937 rng(std::stoul(args["seed"]));
  std::string command = "build/bench/adcc_bench_shape_leaf";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  std::ostringstream md;
  md << "# The leaf test against an exact primitive\n\nMachine: " << bench::CpuName()
     << " (2 cores, shared; one thread). Command: `" << command << "`. Best of " << rounds << " rounds over " << n
     << " triangles (5 cm) per case. `adcc` = `TriangleShapeLowerBound` (alternating projections certified by "
        "the support gap, GJK when they stall); `FCL tri-tri` = `TriangleDistance::triDistance` against a second "
        "random triangle (what a tessellated obstacle's leaf costs); `FCL GJK` = `GJKSolver_indep::shapeTriangleDistance` "
        "(a distance, not a certified bound). `bound / GJK` = mean of adcc's bound over FCL's distance where FCL's is "
        "> 1e-6 (1 = as tight).\n\n"
     << "| shape | triangles | adcc ns | FCL tri-tri ns | FCL GJK ns | adcc / tri-tri | adcc / GJK | bound / GJK |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  std::printf("%-9s %-22s %9s %9s %9s %8s %8s\n", "shape", "triangles", "adcc ns", "tri-tri", "GJK", "/tri", "/GJK");
  const std::pair<const char*, std::pair<double, double>> cases[] = {
      {"far (1 mm - 0.3 m)", {1e-3, 0.3}}, {"near (0 - 1 mm)", {0.0, 1e-3}}, {"overlapping", {-0.02, 0.0}}};
  for (ShapeKind kind : {ShapeKind::kBox, ShapeKind::kSphere, ShapeKind::kCylinder, ShapeKind::kCapsule}) {
    const flat::ShapeRecord s = Shape(kind);
    for (const auto& [label, range] : cases) {
      const auto tris = Triangles(s, range.first, range.second, n, rng);
      const auto others = Triangles(s, range.first, range.second, n, rng);
      size_t i = 0;
      const double adcc = NsPer(tris, [&](const Tri& t) { return internal::TriangleShapeLowerBound(t, s); }, rounds);
      const double tri = NsPer(tris, [&](const Tri& t) {
        const Tri& o = others[i++ % others.size()];
        Vec3 P, Q;
        return fcl::detail::TriangleDistance<double>::triDistance(t[0], t[1], t[2], o[0], o[1], o[2], P, Q);
      }, rounds);
      const double gjk = NsPer(tris, [&](const Tri& t) { return FclGjkOf(s, t); }, rounds);
      double ratio = 0;
      int counted = 0;
      for (const Tri& t : tris) {
        const double f = FclGjkOf(s, t);
        if (f > 1e-6) {
          ratio += internal::TriangleShapeLowerBound(t, s) / f;
          ++counted;
        }
      }
      const std::string tight = counted ? Fmt(ratio / counted, 4) : std::string("-");
      std::printf("%-9s %-22s %9.0f %9.0f %9.0f %7.2fx %7.2fx  %s\n", ShapeKindName(kind), label, adcc, tri, gjk,
                  adcc / tri, adcc / gjk, tight.c_str());
      md << "| " << ShapeKindName(kind) << " | " << label << " | " << Fmt(adcc, 0) << " | " << Fmt(tri, 0)
         << " | " << Fmt(gjk, 0) << " | " << Fmt(adcc / tri, 2) << "x | " << Fmt(adcc / gjk, 2)
         << "x | " << tight << " |\n";
    }
  }
  bench::Write("shape_leaf.md", md.str());
  return 0;
}
