// Table XI: REFINED-ADAPTIVE-BISECTION against ADAPTIVE-BISECTION on random segments (free and
// colliding, as they come) per environment: time as a ratio to adaptive in the same run, BV
// and triangle pairs per segment.
//
//   build/bench/adcc_bench_table11 [--segments 1000] [--scenes ...] [--epsilon 0.001]
// writes bench/results/table11.{csv,md}.
#include <sstream>

#include "support/checker_bench.h"

int main(int argc, char** argv) {
  using namespace adcc;
  auto args = bench::Args(
      argc, argv, {{"segments", "1000"}, {"epsilon", "0.001"}, {"scenes", "fig1a,fig11a,fig11c,fig12a,fig12c,fig12d"}},
      "[--segments N] [--epsilon E] [--scenes a,b,...]");
  const size_t n = std::stoul(args["segments"]);
  const std::map<std::string, std::string> paper = {{"fig11a", "0.066 / 17,491 / 45 vs 0.037 / 1,510 / 10"},
                                                    {"fig12a", "0.020 / 5,038 / 222 vs 0.010 / 546 / 15"},
                                                    {"fig12c", "0.155 / 15,978 / 367 vs 0.142 / 2,914 / 30"},
                                                    {"fig12d", "0.507 / 73,579 / 4,623 vs 0.373 / 8,523 / 169"}};
  std::ostringstream md, csv;
  md << "# Table XI: refined vs adaptive bisection (" << n << " random segments per environment, epsilon "
     << args["epsilon"] << ")\n\nMachine: " << bench::CpuName()
     << ". Command: `build/bench/adcc_bench_table11 --segments " << n
     << "`. Times are the thread's CPU time (the machine is shared with other jobs).\n\n| env | free / colliding | "
        "adaptive T (ms) | BV | Tri | refined T / adaptive | BV | Tri | paper: adaptive T / BV / Tri vs refined |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  csv << "scene,segments,free,adaptive_ms,adaptive_bv,adaptive_tri,refined_ratio,refined_bv,refined_tri,"
         "disagreements\n";
  for (const std::string& name : bench::Split(args["scenes"])) {
    const auto scene = bench::Builtin(name);
    DynamicChecker checker(scene);
    const auto segs = bench::Sample(checker, n, SegmentKind::kAny, 1111);
    CheckOptions a, r;
    a.epsilon = r.epsilon = std::stod(args["epsilon"]);
    a.free_prefix = r.free_prefix = false;
    a.method = CheckMethod::kAdaptive;  // explicit: the default of CheckOptions is refined
    r.method = CheckMethod::kRefined;
    const auto A = bench::Run(checker, segs, a);
    const auto R = bench::Run(checker, segs, r);
    size_t disagree = 0;
    for (size_t i = 0; i < segs.size(); ++i) disagree += A.verdicts[i] != R.verdicts[i];
    char line[512];
    std::snprintf(line, sizeof line, "| %s | %zu / %zu | %.3f | %.0f | %.1f | %.2f | %.0f | %.1f | %s |\n",
                  name.c_str(), A.free, A.colliding, A.ms_per(), A.bv_per(), A.tri_per(), R.seconds / A.seconds,
                  R.bv_per(), R.tri_per(), paper.count(name) ? paper.at(name).c_str() : "");
    md << line;
    std::fprintf(stderr, "  %s", line);
    csv << name << "," << n << "," << A.free << "," << A.ms_per() << "," << A.bv_per() << "," << A.tri_per() << ","
        << R.seconds / A.seconds << "," << R.bv_per() << "," << R.tri_per() << "," << disagree << "\n";
  }
  bench::Write("table11.md", md.str());
  bench::Write("table11.csv", csv.str());
  std::printf("%s", md.str().c_str());
  return 0;
}
