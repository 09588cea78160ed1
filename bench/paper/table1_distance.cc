// Table I: distance queries over 1,000 random configurations per environment, all robot
// links vs fixed obstacles (METHOD.md section 4). Prints mean BV / triangle pairs tested per
// query for the OBB collision query, GREEDY-DIST, exact distance (triangle cache perfectly
// initialised) and approximate distance (relative error 0.2); their mean time per query as a
// ratio to the collision query measured in the same run; and rho, rho' over free pairs.
// Each method's time is the fastest of --rounds interleaved rounds (the machine is shared).
//
// A second table times single BV-pair tests on the pairs these queries actually visit: our
// RSS distance and its cheap lower bounds (internal::PairView) against FCL's RSS distance and
// FCL's OBB overlap test, all in the same run, and the mean lower bound / exact ratio.
//
//   build/bench/adcc_bench_table1 [--samples N] [--rounds R] [--lookahead K] [--scenes fig1a,...]
// writes bench/results/table1.csv, table1.md, table1_bv.csv and table1_bv.md.
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include <fcl/math/bv/OBB.h>
#include <fcl/math/bv/RSS.h>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/distance_queries.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "support/bench_util.h"
#include "adcc/proximity/detail/pair_view.h"

namespace {

using namespace adcc;

struct PaperRow {
  const char* coll;
  const char* greedy;
  const char* exact;
  const char* approx;
  double rho, rho_prime;
};
const std::map<std::string, PaperRow> kPaper = {
    {"fig1a", {"1.7 / 0.1", "2.1 / 0.1", "859 / 141", "3.7 / 0.1", 0.99, 0.53}},
    {"fig11a", {"47 / 0.6", "54 / 0.8", "946 / 78", "105 / 2.0", 0.82, 0.64}},
    {"fig12a", {"14 / 0.4", "14 / 0.3", "1,444 / 268", "70 / 2.2", 0.64, 0.60}},
    {"fig12c", {"25 / 1.3", "26 / 1.4", "1,248 / 128", "111 / 3.2", 0.57, 0.62}},
    {"fig12d", {"2.6 / 0.1", "3.9 / 0.2", "703 / 170", "74 / 16", 0.58, 0.58}},
};

struct Query {
  uint32_t a, b;
  Pose X_AB;
  int pair_index;
};

struct MethodStats {
  CheckStats counters;
  double seconds = 0;
};

// Single BV-pair tests over the pairs the queries visit: ns per test.
struct BvRow {
  size_t rss_pairs = 0, obb_pairs = 0;
  double ours_ns = 0, sphere_ns = 0, axes_ns = 0, fcl_rss_ns = 0, fcl_obb_ns = 0;
  double sphere_tight = 0, axes_tight = 0;  // mean lower bound / exact over separated pairs
  // The single-precision bound (internal::PairView::BvLowerBounds, issue 32): per pair in the
  // batches GREEDY-DIST's descent forms (mean lanes per batch), and in full batches of 8 pairs
  // of one query; its mean bound / exact, and pairs where it is above FCL's exact distance.
  double float_ns = 0, float_full_ns = 0, float_lanes = 0, float_tight = 0;
  size_t float_pairs = 0, float_above = 0;
};

struct Row {
  std::string scene;
  size_t queries = 0;
  MethodStats coll, greedy, exact, approx;
  double rho = 0, rho_prime = 0;
  size_t free_pairs = 0;
  BvRow bv;
};

// Fastest of `rounds` timings of fn() over `n` tests, in ns per test; `sink` defeats dead-code
// elimination.
template <typename Fn>
double NsPerTest(int rounds, size_t n, Fn&& fn) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < rounds; ++r) {
    const double t0 = bench::Seconds();
    fn();
    best = std::min(best, bench::Seconds() - t0);
  }
  return n ? best / n * 1e9 : 0.0;
}

template <typename Queries>
BvRow MeasureBvTests(const CompiledScene& scene, const Queries& queries, int rounds) {
  // The RSS pairs GREEDY-DIST (threshold 0, without rejections) and the OBB pairs the
  // collision query visit, with the query they belong to.
  struct P {
    uint32_t q;
    int32_t i, j;
  };
  std::vector<P> rss, obb;
  std::vector<internal::PairView> views;
  for (size_t k = 0; k < queries.size(); ++k) {
    const auto& qu = queries[k];
    views.emplace_back(scene, qu.a, qu.b, qu.X_AB);
    const internal::PairView& v = views.back();
    std::vector<std::pair<int32_t, int32_t>> st = {{0, 0}};
    while (!st.empty()) {
      const auto [i, j] = st.back();
      st.pop_back();
      rss.push_back({uint32_t(k), i, j});
      const auto &n1 = v.na[i], &n2 = v.nb[j];
      if (v.BvDistance(n1, n2) > v.slack || (flat::IsLeaf(n1.child) && flat::IsLeaf(n2.child))) continue;
      if (v.SplitFirst(n1, n2)) st.insert(st.end(), {{n1.child + 1, j}, {n1.child, j}});
      else st.insert(st.end(), {{i, n2.child + 1}, {i, n2.child}});
    }
    const auto oa = scene.obb_nodes(scene.objects()[qu.a]), ob = scene.obb_nodes(scene.objects()[qu.b]);
    st = {{0, 0}};
    while (!st.empty()) {
      const auto [i, j] = st.back();
      st.pop_back();
      obb.push_back({uint32_t(k), i, j});
      const auto &n1 = oa[i], &n2 = ob[j];
      const auto R1 = internal::Axes(n1.axis);
      const Mat3 B = R1.transpose() * v.R_AB * internal::Axes(n2.axis);
      const Vec3 T = R1.transpose() * (v.R_AB * AsVec3(n2.center) + v.p_AB - AsVec3(n1.center));
      if (fcl::obbDisjoint(B, T, Vec3(AsVec3(n1.extent)), Vec3(AsVec3(n2.extent)))) continue;
      if (flat::IsLeaf(n1.child) && flat::IsLeaf(n2.child)) continue;
      if (flat::IsLeaf(n2.child) || (!flat::IsLeaf(n1.child) && n1.size > n2.size))
        st.insert(st.end(), {{n1.child + 1, j}, {n1.child, j}});
      else st.insert(st.end(), {{i, n2.child + 1}, {i, n2.child}});
    }
  }
  // FCL's own BV objects, built untimed from the same records.
  auto to_rss = [](const flat::RssNode& n) {
    fcl::RSSd b;
    b.axis = internal::Axes(n.axis);
    b.To = AsVec3(n.origin);
    b.l[0] = n.l[0];
    b.l[1] = n.l[1];
    b.r = n.r;
    return b;
  };
  auto to_obb = [](const flat::ObbNode& n) {
    fcl::OBBd b;
    b.axis = internal::Axes(n.axis);
    b.To = AsVec3(n.center);
    b.extent = AsVec3(n.extent);
    return b;
  };
  std::vector<std::pair<fcl::RSSd, fcl::RSSd>> frss;
  for (const P& p : rss) frss.emplace_back(to_rss(views[p.q].na[p.i]), to_rss(views[p.q].nb[p.j]));
  std::vector<std::pair<fcl::OBBd, fcl::OBBd>> fobb;
  for (const P& p : obb) {
    const auto& qu = queries[p.q];
    fobb.emplace_back(to_obb(scene.obb_nodes(scene.objects()[qu.a])[p.i]),
                      to_obb(scene.obb_nodes(scene.objects()[qu.b])[p.j]));
  }
  BvRow r;
  r.rss_pairs = rss.size();
  r.obb_pairs = obb.size();
  // Repeat each list so one round lasts a few ms.
  const size_t reps = std::max<size_t>(1, 200000 / std::max<size_t>(1, rss.size()));
  const size_t reps_obb = std::max<size_t>(1, 200000 / std::max<size_t>(1, obb.size()));
  volatile double sink = 0;
  auto over_rss = [&](auto&& f) {
    return NsPerTest(rounds, reps * rss.size(), [&] {
      double acc = 0;
      for (size_t k = 0; k < reps; ++k)
        for (const P& p : rss) acc += f(p);
      sink = sink + acc;
    });
  };
  r.ours_ns = over_rss([&](const P& p) { return views[p.q].BvDistance(views[p.q].na[p.i], views[p.q].nb[p.j]); });
  r.sphere_ns = over_rss([&](const P& p) { return views[p.q].SphereLower(views[p.q].na[p.i], views[p.q].nb[p.j]); });
  r.axes_ns = over_rss([&](const P& p) {
    const auto& v = views[p.q];
    return internal::PairView::AxesLower(v.na[p.i], v.nb[p.j], v.Relate(v.na[p.i], v.nb[p.j]));
  });
  size_t idx = 0;
  r.fcl_rss_ns = NsPerTest(rounds, reps * rss.size(), [&] {
    double acc = 0;
    for (size_t k = 0; k < reps; ++k)
      for (idx = 0; idx < rss.size(); ++idx) {
        const auto& v = views[rss[idx].q];
        acc += fcl::distance(v.R_AB, v.p_AB, frss[idx].first, frss[idx].second);
      }
    sink = sink + acc;
  });
  r.fcl_obb_ns = NsPerTest(rounds, reps_obb * obb.size(), [&] {
    int acc = 0;
    for (size_t k = 0; k < reps_obb; ++k)
      for (idx = 0; idx < obb.size(); ++idx) {
        const auto& v = views[obb[idx].q];
        acc += fcl::overlap(v.R_AB, v.p_AB, fobb[idx].first, fobb[idx].second);
      }
    sink = sink + acc;
  });
  // The single-precision bound: the batches the descent forms (as GreedyDistance does it, up to
  // eight pairs off the top of the stack), and the FCL-visited pairs of each query in eights.
  struct Batch {
    uint32_t q;
    int n;
    std::pair<int32_t, int32_t> ij[internal::RssLanes::kMax];
  };
  std::vector<Batch> batches, full;
  for (size_t k = 0; k < queries.size(); ++k) {
    const internal::PairView& v = views[k];
    std::vector<std::pair<int32_t, int32_t>> st = {{0, 0}};
    while (!st.empty()) {
      Batch b{uint32_t(k), static_cast<int>(std::min<size_t>(st.size(), internal::RssLanes::kMax)), {}};
      std::copy(st.end() - b.n, st.end(), b.ij);
      st.resize(st.size() - b.n);
      double d[internal::RssLanes::kMax];
      v.BvBounds(b.ij, b.n, d);
      batches.push_back(b);
      for (int l = 0; l < b.n; ++l) {
        const auto [i, j] = b.ij[l];
        const auto &n1 = v.na[i], &n2 = v.nb[j];
        if (d[l] > v.slack || (flat::IsLeaf(n1.child) && flat::IsLeaf(n2.child))) continue;
        if (v.SplitFirst(n1, n2)) st.insert(st.end(), {{n1.child + 1, j}, {n1.child, j}});
        else st.insert(st.end(), {{i, n2.child + 1}, {i, n2.child}});
      }
    }
  }
  for (size_t a = 0; a < rss.size();) {
    Batch b{rss[a].q, 0, {}};
    for (; a < rss.size() && rss[a].q == b.q && b.n < internal::RssLanes::kMax; ++a) b.ij[b.n++] = {rss[a].i, rss[a].j};
    full.push_back(b);
  }
  auto over_batches = [&](const std::vector<Batch>& list) {
    size_t pairs = 0;
    for (const Batch& b : list) pairs += b.n;
    const size_t reps_b = std::max<size_t>(1, 200000 / std::max<size_t>(1, pairs));
    return std::pair(NsPerTest(rounds, reps_b * pairs, [&] {
                       double acc = 0, d[internal::RssLanes::kMax];
                       for (size_t k = 0; k < reps_b; ++k)
                         for (const Batch& b : list) {
                           views[b.q].BvBounds(b.ij, b.n, d);
                           acc += d[0];
                         }
                       sink = sink + acc;
                     }),
                     pairs);
  };
  const auto [float_ns, float_pairs] = over_batches(batches);
  r.float_ns = float_ns;
  r.float_pairs = float_pairs;
  r.float_lanes = batches.empty() ? 0.0 : double(float_pairs) / batches.size();
  r.float_full_ns = over_batches(full).first;
  size_t sep = 0;
  for (const Batch& b : full) {
    double d[internal::RssLanes::kMax];
    views[b.q].BvLowerBounds(b.ij, b.n, d);
    for (int l = 0; l < b.n; ++l) {
      const auto& v = views[b.q];
      const double exact = v.BvDistance(v.na[b.ij[l].first], v.nb[b.ij[l].second]);
      r.float_above += d[l] > exact;
      if (exact <= 0) continue;
      ++sep;
      r.float_tight += d[l] / exact;
    }
  }
  if (sep) r.float_tight /= sep;
  sep = 0;
  for (const P& p : rss) {
    const auto& v = views[p.q];
    const auto &n1 = v.na[p.i], &n2 = v.nb[p.j];
    const double d = v.BvDistance(n1, n2);
    if (d <= 0) continue;
    ++sep;
    r.sphere_tight += std::max(0.0, v.SphereLower(n1, n2)) / d;
    r.axes_tight += std::max(0.0, internal::PairView::AxesLower(n1, n2, v.Relate(n1, n2))) / d;
  }
  if (sep) {
    r.sphere_tight /= sep;
    r.axes_tight /= sep;
  }
  return r;
}

Row Measure(const std::string& name, int samples, int rounds, int lookahead) {
  const CompiledScene scene = CompileScene(MakeBuiltinScene(name, bench::BuiltinOptions()));
  std::vector<int> pair_ids;
  const auto candidates = scene.pairs_for(0.0);  // what the checkers test (not culled or pruned)
  for (size_t i = 0; i < candidates.size(); ++i) {
    const auto& p = candidates[i];
    const auto ka = static_cast<flat::ObjectKind>(scene.objects()[p.a].kind);
    const auto kb = static_cast<flat::ObjectKind>(scene.objects()[p.b].kind);
    if ((ka == flat::ObjectKind::kRobotLink) != (kb == flat::ObjectKind::kRobotLink) &&
        (ka == flat::ObjectKind::kFixedObstacle || kb == flat::ObjectKind::kFixedObstacle))
      pair_ids.push_back(static_cast<int>(i));
  }
  std::mt19937 rng(2005);
  std::vector<Query> queries;
  std::vector<Pose> X_WF;
  for (int k = 0; k < samples; ++k) {
    Config q(scene.dof());
    for (size_t i = 0; i < scene.dof(); ++i)
      q[i] = std::uniform_real_distribution<double>(scene.dofs()[i].lower, scene.dofs()[i].upper)(rng);
    ForwardKinematics(scene, q.data(), X_WF);
    for (int pi : pair_ids) {
      const auto& p = scene.pairs()[pi];
      queries.push_back({p.a, p.b, ObjectPose(scene, X_WF, p.a).inverse() * ObjectPose(scene, X_WF, p.b), pi});
    }
  }
  Row row;
  row.scene = name;
  row.queries = queries.size();
  DistanceWorkspace ws;
  std::vector<std::pair<int32_t, int32_t>> stack;
  std::vector<double> greedy(queries.size()), exact(queries.size()), approx(queries.size());
  std::vector<TrianglePairCache> caches(queries.size());
  std::vector<char> contact(queries.size());
  // Perfect initialisation of the exact query's triangle cache: a first, untimed pass finds
  // each query's closest triangle pair.
  CheckStats untimed;
  for (size_t i = 0; i < queries.size(); ++i)
    ExactDistance(scene, queries[i].a, queries[i].b, queries[i].X_AB, untimed, ws, &caches[i]);
  // Each method runs over the same queries in its own timed loop, in interleaved rounds; the
  // fastest round counts (other processes only ever add time); counters come from round 0.
  for (int round = 0; round < rounds; ++round) {
    auto timed = [&](MethodStats& m, auto&& fn) {
      CheckStats c;
      const double t0 = bench::Seconds();
      for (size_t i = 0; i < queries.size(); ++i) fn(i, c);
      const double t = bench::Seconds() - t0;
      m.seconds = round == 0 ? t : std::min(m.seconds, t);
      if (round == 0) m.counters = c;
    };
    timed(row.coll, [&](size_t i, CheckStats& c) {
      contact[i] = ObbCollide(scene, queries[i].a, queries[i].b, queries[i].X_AB, c, stack);
    });
    timed(row.greedy, [&](size_t i, CheckStats& c) {
      greedy[i] = GreedyDistance(scene, queries[i].a, queries[i].b, queries[i].X_AB, 0.0, c, ws, lookahead);
    });
    timed(row.exact, [&](size_t i, CheckStats& c) {
      TrianglePairCache cache = caches[i];
      exact[i] = ExactDistance(scene, queries[i].a, queries[i].b, queries[i].X_AB, c, ws, &cache);
    });
    timed(row.approx, [&](size_t i, CheckStats& c) {
      approx[i] = ApproxDistance(scene, queries[i].a, queries[i].b, queries[i].X_AB, 0.2, c, ws);
    });
    bench::Progress(name, round + 1, rounds);
  }
  row.bv = MeasureBvTests(scene, queries, rounds);
  for (size_t i = 0; i < queries.size(); ++i) {
    if (contact[i] || exact[i] <= 0) continue;
    ++row.free_pairs;
    row.rho += greedy[i] / exact[i];
    row.rho_prime += approx[i] / exact[i];
  }
  if (row.free_pairs) {
    row.rho /= row.free_pairs;
    row.rho_prime /= row.free_pairs;
  }
  return row;
}

std::string PerQuery(const MethodStats& m, size_t n) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f / %.2f", double(m.counters.bv_tests) / n, double(m.counters.tri_tests) / n);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  int samples = 1000, rounds = 5, lookahead = kGreedyLookahead;
  std::string scenes = "fig1a,fig11a,fig11c,fig12a,fig12c,fig12d";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--samples")) samples = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--scenes")) scenes = argv[i + 1];
    else if (!std::strcmp(argv[i], "--lookahead")) lookahead = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--rounds")) rounds = std::max(1, std::atoi(argv[i + 1]));
    else {
      std::fprintf(stderr, "usage: %s [--samples N] [--rounds R] [--lookahead K] [--scenes a,b,...]\n", argv[0]);
      return 2;
    }
  }
  std::vector<Row> rows;
  std::stringstream names(scenes);
  for (std::string name; std::getline(names, name, ',');) rows.push_back(Measure(name, samples, rounds, lookahead));

  const std::string dir = adcc::bench::ResultsDir();
  std::ofstream csv(dir + "/table1.csv");
  csv << "scene,queries,coll_bv,coll_tri,greedy_bv,greedy_tri,exact_bv,exact_tri,approx_bv,approx_tri,"
         "coll_us,greedy_time_ratio,exact_time_ratio,approx_time_ratio,rho,rho_prime,free_pairs\n";
  std::ostringstream md;
  md << "# Table I: distance queries (" << samples << " random configurations per environment, fastest of " << rounds << " rounds)\n\n"
     << "Machine: " << adcc::bench::CpuName() << ". Command: `build/bench/adcc_bench_table1 --samples " << samples
     << " --rounds " << rounds << "`.\nBV / triangle pairs tested per query; time as a ratio to the OBB collision query of the same run; "
        "rho = greedy / exact, rho' = approx / exact over collision-free pairs. Queries: every robot link - fixed "
        "obstacle pair the checkers test at epsilon 0 (pairs certified never within the pruning threshold excluded). "
        "Paper's figures in italics.\n\n"
     << "| env | queries | COLL (OBB) | GREEDY-DIST | EXACT | APPROX 0.2 | coll time | greedy/coll | exact/coll | "
        "approx/coll | rho | rho' |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    const size_t n = std::max<size_t>(1, r.queries);
    const double coll_us = r.coll.seconds / n * 1e6;
    csv << r.scene << "," << r.queries;
    for (const auto* m : {&r.coll, &r.greedy, &r.exact, &r.approx})
      csv << "," << double(m->counters.bv_tests) / n << "," << double(m->counters.tri_tests) / n;
    csv << "," << coll_us << "," << r.greedy.seconds / r.coll.seconds << "," << r.exact.seconds / r.coll.seconds << ","
        << r.approx.seconds / r.coll.seconds << "," << r.rho << "," << r.rho_prime << "," << r.free_pairs << "\n";
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %zu | %s | %s | %s | %s | %.2f us | %.2f | %.1f | %.1f | %.2f | %.2f |\n",
                  r.scene.c_str(), r.queries, PerQuery(r.coll, n).c_str(), PerQuery(r.greedy, n).c_str(),
                  PerQuery(r.exact, n).c_str(), PerQuery(r.approx, n).c_str(), coll_us,
                  r.greedy.seconds / r.coll.seconds, r.exact.seconds / r.coll.seconds,
                  r.approx.seconds / r.coll.seconds, r.rho, r.rho_prime);
    md << line;
    auto it = kPaper.find(r.scene);
    if (it != kPaper.end()) {
      std::snprintf(line, sizeof line, "| *paper %s* | | *%s* | *%s* | *%s* | *%s* | | | | | *%.2f* | *%.2f* |\n",
                    r.scene.c_str(), it->second.coll, it->second.greedy, it->second.exact, it->second.approx,
                    it->second.rho, it->second.rho_prime);
      md << line;
    }
  }
  std::ofstream(dir + "/table1.md") << md.str();

  std::ofstream bcsv(dir + "/table1_bv.csv");
  bcsv << "scene,rss_pairs,obb_pairs,ours_ns,sphere_ns,axes_ns,fcl_rss_ns,fcl_obb_ns,sphere_tightness,axes_tightness,"
          "float_ns,float_lanes,float_full_ns,float_tightness,float_above_exact\n";
  std::ostringstream bmd;
  bmd << "# Table I, single BV-pair tests (" << samples << " configurations, fastest of " << rounds << " rounds)\n\n"
      << "Machine: " << adcc::bench::CpuName() << ". Command: `build/bench/adcc_bench_table1 --samples " << samples
      << " --rounds " << rounds << "`.\n"
      << "Over the RSS pairs GREEDY-DIST visits (threshold 0) and the OBB pairs the collision query visits: ns per "
         "test and as a ratio to FCL's OBB overlap test. ours = PairView::BvDistance (exact RSS distance, FCL's "
         "rectangle distance on our flat nodes); sphere, axes = its cheap lower bounds (enclosing spheres; six "
         "separating axes), with their mean bound / exact over separated pairs.\n\n"
      << "| env | RSS pairs | OBB pairs | FCL OBB overlap | FCL RSS distance | ours exact | ours sphere | ours axes | "
         "sphere / exact | axes / exact |\n|---|---|---|---|---|---|---|---|---|---|\n";
  std::ostringstream fmd;
  fmd << "\n## The single-precision bound (issue 32)\n\n"
      << "`PairView::BvBounds` with the " << internal::RssKernelName()
      << " kernel (chosen at run time), per pair: in the batches GREEDY-DIST's descent forms (up to 8 pairs off its "
         "stack; mean lanes per batch given; a batch of one pair takes the exact double distance, as the product "
         "does), and in full batches of 8 of one query's pairs (the lane kernel; a query of one pair is one batch of one, which takes the double distance). Ratios against FCL's RSS "
         "distance in the same run. tightness = mean bound / exact over separated pairs; above = pairs where the "
         "bound exceeds FCL's exact distance (must be 0).\n\n"
      << "| env | FCL RSS distance | float, descent's batches | lanes / batch | float, batches of 8 | tightness | above |\n"
         "|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    const BvRow& b = r.bv;
    bcsv << r.scene << "," << b.rss_pairs << "," << b.obb_pairs << "," << b.ours_ns << "," << b.sphere_ns << ","
         << b.axes_ns << "," << b.fcl_rss_ns << "," << b.fcl_obb_ns << "," << b.sphere_tight << "," << b.axes_tight
         << "," << b.float_ns << "," << b.float_lanes << "," << b.float_full_ns << "," << b.float_tight << ","
         << b.float_above << "\n";
    char line[512];
    auto cell = [&](double ns) {
      static char buf[4][64];
      static int k = 0;
      k = (k + 1) % 4;
      std::snprintf(buf[k], sizeof buf[k], "%.1f ns (%.2fx)", ns, ns / b.fcl_obb_ns);
      return buf[k];
    };
    std::snprintf(line, sizeof line, "| %s | %zu | %zu | %.1f ns (1.00x) | %s | %s |", r.scene.c_str(), b.rss_pairs,
                  b.obb_pairs, b.fcl_obb_ns, cell(b.fcl_rss_ns), cell(b.ours_ns));
    bmd << line;
    std::snprintf(line, sizeof line, " %s | %s | %.2f | %.2f |\n", cell(b.sphere_ns), cell(b.axes_ns), b.sphere_tight,
                  b.axes_tight);
    bmd << line;
    std::snprintf(line, sizeof line, "| %s | %.1f ns | %.1f ns (%.2fx) | %.2f | %.1f ns (%.2fx) | %.4f | %zu |\n",
                  r.scene.c_str(), b.fcl_rss_ns, b.float_ns, b.float_ns / b.fcl_rss_ns, b.float_lanes, b.float_full_ns,
                  b.float_full_ns / b.fcl_rss_ns, b.float_tight, b.float_above);
    fmd << line;
  }
  bmd << fmd.str();
  std::ofstream(dir + "/table1_bv.md") << bmd.str();
  std::printf("%s\n%s\nwrote %s/table1{,_bv}.csv and .md\n", md.str().c_str(), bmd.str().c_str(), dir.c_str());
  return 0;
}
