// Table I: distance queries over 1,000 random configurations per environment, all robot
// links vs fixed obstacles (METHOD.md section 4). Prints mean BV / triangle pairs tested per
// query for the OBB collision query, GREEDY-DIST, exact distance (triangle cache perfectly
// initialised) and approximate distance (relative error 0.2); their mean time per query as a
// ratio to the collision query measured in the same run; and rho, rho' over free pairs.
//
//   build/bench/adcc_bench_table1 [--samples N] [--scenes fig1a,fig11a,...]
// writes bench/results/table1.csv and table1.md.
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/proximity/distance_queries.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "bench_util.h"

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

struct Row {
  std::string scene;
  size_t queries = 0;
  MethodStats coll, greedy, exact, approx;
  double rho = 0, rho_prime = 0;
  size_t free_pairs = 0;
};

Row Measure(const std::string& name, int samples) {
  const CompiledScene scene = CompileScene(MakeBuiltinScene(name, bench::BuiltinOptions()));
  std::vector<int> pair_ids;
  for (size_t i = 0; i < scene.pairs().size(); ++i) {
    const auto& p = scene.pairs()[i];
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
  // Each method runs over the same queries in its own timed loop, interleaved twice to even
  // out machine noise; counters come from the first round.
  for (int round = 0; round < 2; ++round) {
    auto timed = [&](MethodStats& m, auto&& fn) {
      CheckStats c;
      const double t0 = bench::Seconds();
      for (size_t i = 0; i < queries.size(); ++i) fn(i, c);
      m.seconds += bench::Seconds() - t0;
      if (round == 0) m.counters = c;
    };
    timed(row.coll, [&](size_t i, CheckStats& c) {
      contact[i] = ObbCollide(scene, queries[i].a, queries[i].b, queries[i].X_AB, c, stack);
    });
    timed(row.greedy, [&](size_t i, CheckStats& c) {
      greedy[i] = GreedyDistance(scene, queries[i].a, queries[i].b, queries[i].X_AB, 0.0, c, ws);
    });
    timed(row.exact, [&](size_t i, CheckStats& c) {
      TrianglePairCache cache = caches[i];
      exact[i] = ExactDistance(scene, queries[i].a, queries[i].b, queries[i].X_AB, c, ws, &cache);
    });
    timed(row.approx, [&](size_t i, CheckStats& c) {
      approx[i] = ApproxDistance(scene, queries[i].a, queries[i].b, queries[i].X_AB, 0.2, c, ws);
    });
    bench::Progress(name, round + 1, 2);
  }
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
  int samples = 1000;
  std::string scenes = "fig1a,fig11a,fig11c,fig12a,fig12c,fig12d";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--samples")) samples = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--scenes")) scenes = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: %s [--samples N] [--scenes a,b,...]\n", argv[0]);
      return 2;
    }
  }
  std::vector<Row> rows;
  std::stringstream names(scenes);
  for (std::string name; std::getline(names, name, ',');) rows.push_back(Measure(name, samples));

  const std::string dir = adcc::bench::ResultsDir();
  std::ofstream csv(dir + "/table1.csv");
  csv << "scene,queries,coll_bv,coll_tri,greedy_bv,greedy_tri,exact_bv,exact_tri,approx_bv,approx_tri,"
         "coll_us,greedy_time_ratio,exact_time_ratio,approx_time_ratio,rho,rho_prime,free_pairs\n";
  std::ostringstream md;
  md << "# Table I: distance queries (" << samples << " random configurations per environment)\n\n"
     << "Machine: " << adcc::bench::CpuName() << ". Command: `build/bench/adcc_bench_table1 --samples " << samples
     << "`.\nBV / triangle pairs tested per query; time as a ratio to the OBB collision query of the same run; "
        "rho = greedy / exact, rho' = approx / exact over collision-free pairs. Paper's figures in italics.\n\n"
     << "| env | queries | COLL (OBB) | GREEDY-DIST | EXACT | APPROX 0.2 | coll time | greedy/coll | exact/coll | "
        "approx/coll | rho | rho' |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Row& r : rows) {
    const size_t n = std::max<size_t>(1, r.queries);
    const double coll_us = r.coll.seconds / 2 / n * 1e6;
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
  std::printf("%s\nwrote %s/table1.csv and table1.md\n", md.str().c_str(), dir.c_str());
  return 0;
}
