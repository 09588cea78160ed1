// Table VII (Section V-E): a random walk of collision-free steps that pulls the linkages out of
// the rings (1a) or the lattice (11c, 1 and 9 linkages), each attempted step checked by the
// certified checker, then N iterations of shortcut smoothing of the walk.
//
// The builtin linkages hang from a mount above their obstacles, threaded through them at q = 0
// (bench/queries/fig1a.yaml, fig11c.yaml, fig11c_9.yaml): the walk ends when every robot vertex
// is above every obstacle vertex. Its potential is minus the mean height of the links' enclosing
// spheres, so it rises (a step that lowers it by dU is tried with probability exp(-dU/T)).
//
//   build/bench/adcc_bench_table7 [--envs fig1a,fig11c,fig11c_9] [--smooth 1000,500,6000]
//       [--step 0.003,0.02,0.01] [--temperature 0.02] [--max-steps 200000] [--time 1800] [--seed 1]
// writes bench/results/table7.{md,csv}.
#include <map>
#include <sstream>

#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/planner/path_smoothing.h"
#include "planner_bench.h"

namespace {

using namespace adcc;

struct Heights {
  const CompiledScene& scene;
  double obstacle_top = -std::numeric_limits<double>::infinity();
  mutable std::vector<Pose> X_WF;

  explicit Heights(const CompiledScene& s) : scene(s) {
    const Config zero = Config::Zero(static_cast<Eigen::Index>(scene.dof()));
    ForwardKinematics(scene, zero.data(), X_WF);
    for (size_t i = 0; i < scene.objects().size(); ++i) {
      const auto& o = scene.objects()[i];
      if (o.kind == static_cast<int32_t>(flat::ObjectKind::kRobotLink)) continue;
      for (const auto& v : scene.vertices(o))
        obstacle_top = std::max(obstacle_top, (ObjectPose(scene, X_WF, i) * Vec3(v.p[0], v.p[1], v.p[2])).z());
    }
  }
  /// Minus the mean height of the robot links' enclosing spheres.
  double Potential(const Config& q) const {
    ForwardKinematics(scene, q.data(), X_WF);
    double sum = 0;
    int n = 0;
    for (size_t i = 0; i < scene.objects().size(); ++i) {
      const auto& o = scene.objects()[i];
      if (o.kind != static_cast<int32_t>(flat::ObjectKind::kRobotLink)) continue;
      sum += (ObjectPose(scene, X_WF, i) * Vec3(o.sphere_center[0], o.sphere_center[1], o.sphere_center[2])).z();
      ++n;
    }
    return n ? -sum / n : 0.0;
  }
  /// Every robot vertex above every obstacle vertex: out of the rings / lattice.
  bool Out(const Config& q) const {
    ForwardKinematics(scene, q.data(), X_WF);
    for (size_t i = 0; i < scene.objects().size(); ++i) {
      const auto& o = scene.objects()[i];
      if (o.kind != static_cast<int32_t>(flat::ObjectKind::kRobotLink)) continue;
      // The sphere first: most links are far above or far below.
      const Pose& X = ObjectPose(scene, X_WF, i);
      if ((X * Vec3(o.sphere_center[0], o.sphere_center[1], o.sphere_center[2])).z() - o.sphere_radius > obstacle_top)
        continue;
      for (const auto& v : scene.vertices(o))
        if ((X * Vec3(v.p[0], v.p[1], v.p[2])).z() <= obstacle_top) return false;
    }
    return true;
  }
};

// The paper's Table VII: random-walk segments, time (s), N, smoothing time (s), final / initial.
const std::map<std::string, std::vector<double>> kPaper = {{"fig1a", {40439, 82, 1000, 152, 0.06}},
                                                           {"fig11c", {4208, 5.9, 500, 16, 0.11}},
                                                           {"fig11c_9", {47744, 823, 6000, 5952, 0.25}}};

}  // namespace

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv,
                          {{"envs", "fig1a,fig11c,fig11c_9"}, {"smooth", "1000,500,6000"}, {"step", "0.003,0.02,0.01"},
                           {"temperature", "0.02"}, {"max-steps", "200000"}, {"time", "1800"}, {"seed", "1"}},
                          "[--envs a,b] [--smooth N1,N2] [--step S1,S2] [--temperature T] [--max-steps M] [--time T]");
  const auto envs = bench::Split(args["envs"]);
  const auto smooth = bench::Split(args["smooth"]);
  const auto steps = bench::Split(args["step"]);  // one per environment (the last one repeats)
  std::ostringstream md, csv;
  md << "# Table VII: random walk and path smoothing\n\nMachine: " << bench::CpuName()
     << " (2 shared cores; CPU time of the planner thread). Command: `build/bench/adcc_bench_table7 --envs "
     << args["envs"] << " --smooth " << args["smooth"] << " --step " << args["step"] << " --temperature "
     << args["temperature"] << "`. Refined checker at epsilon 1e-3; the paper used ADAPTIVE-BISECTION on a 1 GHz "
        "Pentium III. Each cell: ours / the paper's.\n\n"
        "| env | walk: segments tested | walk time (s) | segments / s | out? | N | smoothing time (s) | shortcuts | "
        "final / initial length |\n|---|---|---|---|---|---|---|---|---|\n";
  csv << "env,segments,walk_s,segments_per_s,reached,steps_accepted,n,smooth_s,shortcuts,final_over_initial\n";
  for (size_t e = 0; e < envs.size(); ++e) {
    const bench::PlanningEnv env = bench::LoadPlanningEnv(envs[e]);
    const Heights heights(*env.scene);
    LocalPathChecker checker(env.scene);
    RandomWalkOptions w;
    w.seed = std::stoull(args["seed"]);
    w.step = std::stod(steps[std::min(e, steps.size() - 1)]);
    w.temperature = std::stod(args["temperature"]);
    w.max_steps = std::stoull(args["max-steps"]);
    w.potential = [&](const Config& q) { return heights.Potential(q); };
    w.done = [&](const Config& q) { return heights.Out(q); };
    PlanControl control;
    control.max_seconds = std::stod(args["time"]);
    control.progress_period_s = 5;
    control.on_progress = [&](const PlanProgress& p) {
      std::fprintf(stderr, "  %s walk: %.0f s, %llu steps tried, %llu accepted\n", envs[e].c_str(), p.seconds,
                   static_cast<unsigned long long>(p.iterations), static_cast<unsigned long long>(p.milestones));
    };
    double c0 = bench::CpuSeconds();
    const RandomWalkResult walk = RandomWalk(checker, env.queries.queries.front().start, w, control);
    const double walk_s = bench::CpuSeconds() - c0;
    const int n = e < smooth.size() ? std::stoi(smooth[e]) : 1000;
    SmoothingOptions so;
    so.iterations = n;
    so.seed = w.seed;
    PlanControl smooth_control;
    smooth_control.max_seconds = std::stod(args["time"]);
    smooth_control.progress_period_s = 5;
    smooth_control.on_progress = [&](const PlanProgress& p) {
      std::fprintf(stderr, "  %s smoothing: %.0f s, %llu of %d iterations\n", envs[e].c_str(), p.seconds,
                   static_cast<unsigned long long>(p.iterations), n);
    };
    c0 = bench::CpuSeconds();
    const SmoothingResult s = ShortcutSmoothing(checker, walk.path, so, smooth_control);
    const double smooth_s = bench::CpuSeconds() - c0;
    const bool reached = walk.status == PlanStatus::kSolved;
    const double ratio = s.initial_length > 0 ? s.final_length / s.initial_length : 1.0;
    const auto& p = kPaper.count(envs[e]) ? kPaper.at(envs[e]) : std::vector<double>{0, 0, 0, 0, 0};
    char line[512];
    std::snprintf(line, sizeof line,
                  "| %s | %llu / %.0f | %.3g / %.3g | %.0f / %.0f | %s | %d / %.0f | %.3g / %.3g | %llu | %.3f / %.2f%s |\n",
                  envs[e].c_str(), static_cast<unsigned long long>(walk.segments_tested), p[0], walk_s, p[1],
                  walk.segments_tested / std::max(walk_s, 1e-9), p[1] > 0 ? p[0] / p[1] : 0.0,
                  reached ? "yes" : ("no: " + walk.message).c_str(), n, p[2], smooth_s, p[3],
                  static_cast<unsigned long long>(s.shortcuts), ratio, p[4],
                  s.status == PlanStatus::kSolved ? "" : (" (" + s.message + ")").c_str());
    md << line;
    std::fprintf(stderr, "%s", line);
    csv << envs[e] << "," << walk.segments_tested << "," << walk_s << "," << walk.segments_tested / std::max(walk_s, 1e-9)
        << "," << reached << "," << walk.path.size() - 1 << "," << n << "," << smooth_s << "," << s.shortcuts << ","
        << ratio << "\n";
  }
  bench::Write("table7.md", md.str());
  bench::Write("table7.csv", csv.str());
  std::printf("%s", md.str().c_str());
  return 0;
}
