// Fig. 9: how tight Lemma 2's motion bounds are. For random straight segments, the ratio of
// lambda_i to the longest sampled curve traced by a point of link i (world frame, polyline
// through 100 configurations: a lower bound of the true length, so the ratio is an upper
// bound of the true ratio). Shared robot models when present, and a 20-DOF linkage.
//
//   build/bench/adcc_bench_fig9 [--segments N]
// writes bench/results/fig9.csv, fig9.md and fig9.png (plot via bench/paper/plot_fig9.py).
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/motion/motion_bounds.h"
#include "adcc/motion/sampled_motion.h"
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"
#include "adcc/scene/scene_file.h"
#include "support/bench_util.h"

namespace {
using namespace adcc;

constexpr int kBins = 30;  // ratio bins [1,2), [2,3), ..., [30, inf)

struct Result {
  std::string model;
  std::vector<uint64_t> hist = std::vector<uint64_t>(kBins, 0);
  uint64_t n = 0;
  double within5 = 0, within15 = 0;
};

Result Measure(const std::string& model, const CompiledScene& s, int segments) {
  Result r;
  r.model = model;
  std::mt19937 rng(9);
  std::vector<std::vector<Vec3>> pts(s.objects().size());
  for (size_t i = 0; i < s.objects().size(); ++i) {
    const auto v = s.vertices(s.objects()[i]);
    const size_t stride = std::max<size_t>(1, v.size() / 300);  // every vertex of coarse meshes
    for (size_t k = 0; k < v.size(); k += stride) pts[i].emplace_back(v[k].p[0], v[k].p[1], v[k].p[2]);
  }
  const int steps = 100;
  SampledPoses X(steps + 1);
  std::vector<double> travel(s.dof());
  for (int seg = 0; seg < segments; ++seg) {
    Config q_a(s.dof()), q_b(s.dof());
    for (size_t i = 0; i < s.dof(); ++i) {
      std::uniform_real_distribution<double> u(s.dofs()[i].lower, s.dofs()[i].upper);
      q_a[i] = u(rng);
      q_b[i] = u(rng);
    }
    StraightTravel(q_a, q_b, travel.data());
    SamplePoses(s, q_a, q_b, X);
    for (size_t i = 0; i < s.objects().size(); ++i) {
      const auto& o = s.objects()[i];
      if (o.motion_count == 0) continue;
      const double lambda = Lambda(s, static_cast<uint32_t>(i), 0, travel.data());
      const double longest = LongestSampledCurve(X, o.frame, 0, pts[i]);
      if (longest < 1e-9) continue;
      const double ratio = lambda / longest;
      r.hist[std::min(kBins - 1, std::max(0, static_cast<int>(ratio) - 1))]++;
      ++r.n;
      r.within5 += ratio < 5;
      r.within15 += ratio < 15;
    }
    bench::Progress(model, seg + 1, segments);
  }
  r.within5 /= std::max<uint64_t>(1, r.n);
  r.within15 /= std::max<uint64_t>(1, r.n);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int segments = 2000;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--segments")) segments = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: %s [--segments N]\n", argv[0]);
      return 2;
    }
  }
  std::vector<Result> results;
  const std::string shared = bench::ModelsDir();
  for (const char* m : {"abb_irb2400", "ur5", "franka_fer_arm", "kuka_iiwa14"}) {
    if (shared.empty()) break;
    results.push_back(Measure(m, CompileScene(LoadSceneArgument(shared + "/" + m + "/robot.urdf")), segments));
  }
  {
    // The 20-DOF linkage of Fig. 11c, alone (its lattice plays no part in motion bounds).
    SceneDescription d = MakeBuiltinScene("fig11c");
    d.obstacles.clear();
    results.push_back(Measure("linkage_20dof", CompileScene(d), segments));
  }
  const std::string dir = bench::ResultsDir();
  std::ofstream csv(dir + "/fig9.csv");
  csv << "model,ratio_bin_low,count,fraction\n";
  std::ostringstream md;
  md << "# Fig. 9: lambda / sampled curve length\n\n" << segments << " random segments per model, every moving link; "
     << "machine: " << bench::CpuName() << ". Command: `build/bench/adcc_bench_fig9 --segments " << segments
     << "`.\nThe paper: for the IRB 2400 and F 200 more than 80% of the bounds are within a factor 5; for a "
        "hyper-redundant arm mostly within 15.\n\n| model | samples | ratio < 5 | ratio < 15 |\n|---|---|---|---|\n";
  for (const Result& r : results) {
    for (int b = 0; b < kBins; ++b)
      csv << r.model << "," << b + 1 << "," << r.hist[b] << "," << double(r.hist[b]) / std::max<uint64_t>(1, r.n) << "\n";
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %llu | %.1f%% | %.1f%% |\n", r.model.c_str(),
                  static_cast<unsigned long long>(r.n), 100 * r.within5, 100 * r.within15);
    md << line;
  }
  csv.close();
  std::ofstream(dir + "/fig9.md") << md.str();
  std::printf("%s\n", md.str().c_str());
  const std::string plot = std::string("/usr/bin/python3 ") + ADCC_BENCH_SOURCE_DIR + "/plot_fig9.py " + dir +
                           "/fig9.csv " + dir + "/fig9.png";
  if (std::system(plot.c_str()) != 0) std::fprintf(stderr, "plot skipped (needs python3-matplotlib)\n");
  std::printf("wrote %s/fig9.csv, fig9.md, fig9.png\n", dir.c_str());
  return 0;
}
