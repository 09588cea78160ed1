// Table III: random colliding segments per environment. FIXED-RES-BISECTION with delta = 0
// (bisect until a midpoint collides) against ADAPTIVE-BISECTION with epsilon = 0 and 0.001:
// mean time per segment as a ratio to fixed-res in the same run, BV and triangle pairs.
//
//   build/bench/adcc_bench_table3 [--segments 1000] [--scenes fig11a,...]
// writes bench/results/table3.csv and table3.md.
#include <sstream>

#include "support/checker_bench.h"

namespace {
struct Paper {
  const char* fixed;
  const char* adaptive0;
  const char* adaptive_eps;
};
const std::map<std::string, Paper> kPaper = {
    {"fig11a", {"0.44 ms / 375 / 3.1", "0.33 / 197 / 3.0", "0.29 / 169 / 2.6"}},
    {"fig12a", {"0.67 ms / 522 / 18.7", "0.40 / 501 / 18.0", "0.37 / 420 / 21.8"}},
    {"fig12c", {"3.11 ms / 2,866 / 13.1", "2.44 / 686 / 12.1", "2.23 / 610 / 12.7"}},
    {"fig12d", {"1.14 ms / 999 / 16.3", "1.93 / 609 / 19.5", "1.71 / 528 / 21.6"}},
};
}  // namespace

int main(int argc, char** argv) {
  using namespace adcc;
  auto args = bench::Args(
      argc, argv,
      {{"segments", "1000"}, {"fixed_cap", "5000000"}, {"scenes", "fig1a,fig11a,fig11c,fig12a,fig12c,fig12d"}},
      "[--segments N] [--fixed_cap BV] [--scenes a,b,...]");
  const size_t n = std::stoul(args["segments"]);
  std::ostringstream md, csv;
  md << "# Table III: " << n << " random colliding segments per environment\n\n"
     << "Machine: " << bench::CpuName() << ". Command: `build/bench/adcc_bench_table3 --segments " << n << "`.\n"
     << "T = mean time per segment (fixed-res in ms; adaptive as a ratio to fixed-res, same run), BV / Tri = pairs "
        "tested per segment. Paper (PQP, 1 GHz PIII) in italics, times in ms.\n\n"
     << "Times are the thread's CPU time (the machine is shared with other jobs).\n\n"
     << "Fixed-res runs until a midpoint collides, capped at " << args["fixed_cap"]
     << " BV tests per segment; 'capped' counts the segments where it had not found the collision by then.\n\n"
     << "'skipped' counts sampled candidates that adaptive (epsilon 0) could not classify within 2e6 BV tests "
        "(grazing contacts, thin slivers): they are left out, which favours fixed-res.\n\n"
     << "Refined (Section VI) is the default method (`CheckOptions::method`); refined e=0.001 is what a user gets "
        "without options, but with the free prefix off as for the others.\n\n"
     << "| env | fixed d=0: T (ms) | BV | Tri | capped | adaptive e=0: T/fixed | BV | Tri | adaptive e=0.001: T/fixed "
        "| BV | "
        "Tri | refined e=0: T/fixed | BV | Tri | refined e=0.001: T/fixed | BV | Tri | skipped |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  csv << "scene,segments,fixed_ms,fixed_bv,fixed_tri,fixed_capped,adaptive0_ratio,adaptive0_bv,adaptive0_tri,adaptive_"
         "eps_ratio,"
         "adaptive_eps_bv,adaptive_eps_tri,refined0_ratio,refined0_bv,refined0_tri,refined_eps_ratio,refined_eps_bv,"
         "refined_eps_tri,adaptive0_colliding,refined0_colliding\n";
  for (const std::string& name : bench::Split(args["scenes"])) {
    const auto scene = bench::Builtin(name);
    DynamicChecker checker(scene);
    std::fprintf(stderr, "  %s: sampling %zu colliding segments\n", name.c_str(), n);
    size_t skipped = 0;
    const auto segs = bench::Sample(checker, n, SegmentKind::kColliding, 303, &skipped);
    CheckOptions fixed, a0, ae, r0, re;
    fixed.method = CheckMethod::kFixed;
    fixed.delta = 0.0;
    // delta = 0 has no stopping rule but the hit: a collision that is a thin sliver along the
    // segment takes ~1/width midpoints. Capped; capped segments are counted, and their cost
    // enters the means at the cap (so fixed-res figures are lower bounds).
    fixed.max_bv_tests = std::stoull(args["fixed_cap"]);
    fixed.max_seconds = 0;
    // The method is explicit: the default of CheckOptions is refined.
    a0.method = ae.method = CheckMethod::kAdaptive;
    r0.method = re.method = CheckMethod::kRefined;
    a0.epsilon = r0.epsilon = 0.0;
    ae.epsilon = re.epsilon = 0.001;
    for (CheckOptions* o : {&fixed, &a0, &ae, &r0, &re})
      o->free_prefix = false;  // the paper's checkers stop at the hit
    // Two rounds, summed, to even out noise on a shared machine.
    const std::vector<const CheckOptions*> opts = {&fixed, &a0, &ae, &r0, &re};
    std::vector<bench::Aggregate> agg(opts.size());
    for (int round = 0; round < 2; ++round)
      for (size_t k = 0; k < opts.size(); ++k) {
        bench::Aggregate x = bench::Run(checker, segs, *opts[k]);
        if (round == 0) {
          const double s = agg[k].seconds;
          agg[k] = x;
          agg[k].seconds += s;
        } else {
          agg[k].seconds += x.seconds;
        }
      }
    for (auto& x : agg) x.seconds /= 2;
    const bench::Aggregate &F = agg[0], &A0 = agg[1], &AE = agg[2], &R0 = agg[3], &RE = agg[4];
    char line[768];
    std::snprintf(
        line, sizeof line,
        "| %s | %.3f | %.0f | %.1f | %zu | %.2f | %.0f | %.1f | %.2f | %.0f | %.1f | %.2f | %.0f | %.1f | %.2f | %.0f "
        "| %.1f | %zu |\n",
        name.c_str(), F.ms_per(), F.bv_per(), F.tri_per(), F.undecided, A0.seconds / F.seconds, A0.bv_per(),
        A0.tri_per(), AE.seconds / F.seconds, AE.bv_per(), AE.tri_per(), R0.seconds / F.seconds, R0.bv_per(),
        R0.tri_per(), RE.seconds / F.seconds, RE.bv_per(), RE.tri_per(), skipped);
    md << line;
    auto it = kPaper.find(name);
    if (it != kPaper.end())
      md << "| *paper " << name << "* | *" << it->second.fixed << "* | | | | *" << it->second.adaptive0 << "* | | | *"
         << it->second.adaptive_eps << "* | | | | | | | | | |\n";
    csv << name << "," << n << "," << F.ms_per() << "," << F.bv_per() << "," << F.tri_per() << "," << F.undecided << ","
        << A0.seconds / F.seconds << "," << A0.bv_per() << "," << A0.tri_per() << "," << AE.seconds / F.seconds << ","
        << AE.bv_per() << "," << AE.tri_per() << "," << R0.seconds / F.seconds << "," << R0.bv_per() << ","
        << R0.tri_per() << "," << RE.seconds / F.seconds << "," << RE.bv_per() << "," << RE.tri_per() << ","
        << A0.colliding << "," << R0.colliding << "\n";
    std::fprintf(stderr, "  %s", line);
  }
  bench::Write("table3.md", md.str());
  bench::Write("table3.csv", csv.str());
  std::printf("%s", md.str().c_str());
  return 0;
}
