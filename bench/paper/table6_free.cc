// Table VI and Fig. 13: random collision-free segments. Fixed-res over a ladder of deltas
// against adaptive and refined (the default method), each at epsilon 0.005 as in the paper's
// Fig. 13 text and at 0: time as a ratio to
// adaptive in the same run, BV / triangle pairs, and the *miss rate* of fixed-res on random
// colliding segments (called free although adaptive with epsilon = 0 found a colliding
// configuration, which an independent static check confirms). Adaptive's miss rate is zero by
// construction; the run shows it by checking adaptive's free verdicts against fixed-res at
// the finest delta of the ladder.
//
//   build/bench/adcc_bench_table6 [--segments 1000] [--scenes fig11c,fig12a]
// writes bench/results/table6.{csv,md} and fig13.png.
#include <sstream>

#include "adcc/proximity/static_check.h"
#include "support/checker_bench.h"

int main(int argc, char** argv) {
  using namespace adcc;
  auto args = bench::Args(argc, argv,
                          {{"segments", "1000"},
                           {"scenes", "fig11c,fig12a,fig11a,fig12d"},
                           {"deltas", "0.4,0.2,0.1,0.05,0.02,0.01,0.005,0.002,0.001"}},
                          "[--segments N] [--scenes a,b] [--deltas d1,d2,...]");
  const size_t n = std::stoul(args["segments"]);
  std::vector<double> deltas;
  for (const auto& d : bench::Split(args["deltas"])) deltas.push_back(std::stod(d));
  std::ostringstream md, csv;
  md << "# Table VI and Fig. 13: " << n << " random free segments (and " << n
     << " colliding ones for miss rates)\n\nMachine: " << bench::CpuName()
     << ". Command: `build/bench/adcc_bench_table6 --segments " << n << "`.\n"
     << "Times are the thread's CPU time (the machine is shared with other jobs).\n\n"
     << "Fixed-res time is a ratio to adaptive (epsilon 0.005) on the same free segments, same run. Miss rate: "
        "fraction of colliding segments that fixed-res calls free.\n"
     << "Paper, Table VI: 11c fixed 14.6 ms / 15,060 BV / 19.8 tri vs adaptive 11.3 ms / 9,239 / 200.8; 12a fixed "
        "5.1 ms / 4,032 / 17.9 vs adaptive 3.9 ms / 3,834 / 158.6.\n\n";
  csv << "scene,method,delta,epsilon,ms_per_segment,time_ratio_to_adaptive,bv,tri,miss_rate\n";
  for (const std::string& name : bench::Split(args["scenes"])) {
    const auto scene = bench::Builtin(name);
    DynamicChecker checker(scene);
    std::fprintf(stderr, "  %s: sampling segments\n", name.c_str());
    const auto free_segs = bench::Sample(checker, n, SegmentKind::kFree, 606);
    // Colliding segments whose witness really penetrates (static OBB check), so that a miss
    // is a real collision and not a sub-epsilon graze.
    bench::Segments coll_segs;
    {
      CheckerWorkspace ws;
      CheckOptions exact;
      exact.epsilon = 0.0;
      for (const auto& seg : bench::Sample(checker, 2 * n, SegmentKind::kColliding, 607)) {
        const CheckResult r = checker.CheckSegment(seg.first, seg.second, exact, ws);
        if (coll_segs.size() < n && r.verdict == Verdict::kColliding &&
            StaticCheck(*scene, r.witness->q, false).collides)
          coll_segs.push_back(seg);
      }
    }
    CheckOptions ad, ad0, rf, rf0;
    ad.method = ad0.method = CheckMethod::kAdaptive;  // explicit: the default of CheckOptions is refined
    rf.method = rf0.method = CheckMethod::kRefined;
    ad.epsilon = rf.epsilon = 0.005;
    ad0.epsilon = rf0.epsilon = 0.0;
    const auto A = bench::Run(checker, free_segs, ad);
    const auto A0 = bench::Run(checker, free_segs, ad0);
    const auto R = bench::Run(checker, free_segs, rf);
    const auto R0 = bench::Run(checker, free_segs, rf0);
    const auto D = bench::Run(checker, free_segs, CheckOptions{});  // what a user gets without options
    md << "## " << name
       << "\n\n| checker | T (ms) | T / adaptive | BV | Tri | miss rate |\n|---|---|---|---|---|---|\n";
    char line[256];
    std::snprintf(line, sizeof line, "| adaptive eps=0.005 | %.3f | 1.00 | %.0f | %.1f | 0 (by construction) |\n",
                  A.ms_per(), A.bv_per(), A.tri_per());
    md << line;
    std::snprintf(line, sizeof line, "| adaptive eps=0 | %.3f | %.2f | %.0f | %.1f | 0 (by construction) |\n",
                  A0.ms_per(), A0.seconds / A.seconds, A0.bv_per(), A0.tri_per());
    md << line;
    std::snprintf(line, sizeof line, "| refined eps=0.005 | %.3f | %.2f | %.0f | %.1f | 0 (by construction) |\n",
                  R.ms_per(), R.seconds / A.seconds, R.bv_per(), R.tri_per());
    md << line;
    std::snprintf(line, sizeof line, "| refined eps=0 | %.3f | %.2f | %.0f | %.1f | 0 (by construction) |\n",
                  R0.ms_per(), R0.seconds / A.seconds, R0.bv_per(), R0.tri_per());
    md << line;
    std::snprintf(line, sizeof line, "| default (%s eps=%g) | %.3f | %.2f | %.0f | %.1f | 0 (by construction) |\n",
                  CheckMethodName(CheckOptions{}.method), CheckOptions{}.epsilon, D.ms_per(), D.seconds / A.seconds,
                  D.bv_per(), D.tri_per());
    md << line;
    csv << name << ",default,," << CheckOptions{}.epsilon << "," << D.ms_per() << "," << D.seconds / A.seconds << ","
        << D.bv_per() << "," << D.tri_per() << ",0\n";
    csv << name << ",adaptive,," << 0.005 << "," << A.ms_per() << ",1," << A.bv_per() << "," << A.tri_per() << ",0\n";
    csv << name << ",adaptive,,0," << A0.ms_per() << "," << A0.seconds / A.seconds << "," << A0.bv_per() << ","
        << A0.tri_per() << ",0\n";
    csv << name << ",refined,," << 0.005 << "," << R.ms_per() << "," << R.seconds / A.seconds << "," << R.bv_per()
        << "," << R.tri_per() << ",0\n";
    csv << name << ",refined,,0," << R0.ms_per() << "," << R0.seconds / A.seconds << "," << R0.bv_per() << ","
        << R0.tri_per() << ",0\n";
    // The claim: at every delta where fixed-res still misses, is the certified checker
    // faster? Listed per checker (eps 0.005).
    std::string missing, ad_slower, rf_slower, df_slower;
    double matched_delta = -1, matched_miss = 0;
    bench::Aggregate finest;
    for (double delta : deltas) {
      CheckOptions f;
      f.method = CheckMethod::kFixed;
      f.delta = delta;
      const auto F = bench::Run(checker, free_segs, f);
      const auto M = bench::Run(checker, coll_segs, f);
      const double miss = double(M.free) / std::max<size_t>(1, M.n);  // all of them truly collide
      std::snprintf(line, sizeof line, "| fixed delta=%g | %.3f | %.2f | %.0f | %.1f | %.3f |\n", delta, F.ms_per(),
                    F.seconds / A.seconds, F.bv_per(), F.tri_per(), miss);
      md << line;
      csv << name << ",fixed," << delta << ",," << F.ms_per() << "," << F.seconds / A.seconds << "," << F.bv_per()
          << "," << F.tri_per() << "," << miss << "\n";
      if (matched_delta < 0 && F.seconds >= A.seconds) matched_delta = delta, matched_miss = miss;
      if (M.free > 0) {
        char d[32];
        std::snprintf(d, sizeof d, "%g", delta);
        const auto add = [&d](std::string& list) { list += (list.empty() ? "" : ", ") + std::string(d); };
        add(missing);
        if (A.seconds >= F.seconds) add(ad_slower);
        if (R.seconds >= F.seconds) add(rf_slower);
        if (D.seconds >= F.seconds) add(df_slower);
      }
      finest = F;
      std::fprintf(stderr, "  %s", line);
    }
    // Adaptive's zero misses, shown: none of its free verdicts is contradicted by fixed-res at
    // the finest delta (whose colliding verdicts are real collisions).
    size_t contradicted = 0;
    for (size_t i = 0; i < free_segs.size(); ++i) contradicted += finest.verdicts[i] == Verdict::kColliding;
    md << "\nFixed-res first costs as much as adaptive (eps 0.005) at delta = " << matched_delta
       << ", where it still misses " << std::to_string(int(matched_miss * coll_segs.size() + 0.5)) << " of "
       << coll_segs.size() << " colliding segments. Adaptive free verdicts "
       << "contradicted by fixed-res at delta = " << deltas.back() << ": " << contradicted << " of " << n << ".\n\n"
       << "Deltas where fixed-res still misses: " << (missing.empty() ? "none" : missing)
       << ". Of those, fixed-res is faster than adaptive eps=0.005 at: " << (ad_slower.empty() ? "none" : ad_slower)
       << "; faster than refined eps=0.005 at: " << (rf_slower.empty() ? "none" : rf_slower)
       << "; faster than the default at: " << (df_slower.empty() ? "none" : df_slower) << ".\n\n";
  }
  bench::Write("table6.md", md.str());
  bench::Write("table6.csv", csv.str());
  const std::string plot = std::string("/usr/bin/python3 ") + ADCC_BENCH_SOURCE_DIR + "/plot_fig13.py " +
                           bench::ResultsDir() + "/table6.csv " + bench::ResultsDir() + "/fig13.png";
  if (std::system(plot.c_str()) != 0) std::fprintf(stderr, "plot skipped (needs python3-matplotlib)\n");
  std::printf("%s", md.str().c_str());
  return 0;
}
