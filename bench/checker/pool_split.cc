// Long segments shared with idle workers (issue 32, item 3): CheckerPool with the split against
// the same pool without it and against one worker, in one run, alternating.
//
// Per cell, the seeded segments of `adcc_bench_peer_ompl` (default checker: refined, epsilon
// 1e-3; no cache), on three pools that live side by side: `one` (1 worker), `off` (2 workers,
// split_after < 0: a path stays on one worker, the pool before issue 32; these two sleep as soon
// as they are out of work) and `on` (2 workers, split_after and spin as given). Each timing is the best of --rounds, the pools taking turns.
//   - One-segment jobs: the --long longest segments (by their time on `one`, measured first),
//     each sent alone. ratio = wall on 2 workers / wall on 1 (median over the segments, and
//     the sum of walls over the sum). Target: <= 0.6x with the split.
//   - Batches of B segments (consecutive groups): idle loss = 1 - T_one / (2 T_pool), the share
//     of two workers' time not spent checking as one worker would; a split also does some work
//     twice (FK at piece ends, the copy of the state), which counts as loss here too. B = 64 is
//     the reference a shared 2-core machine reaches with hardly any tail. Target: <= 10 % at B = 4.
//
//   build/bench/adcc_bench_pool_split [--cells a,b] [--segments 128] [--long 16] [--batches 4,64]
//                                     [--rounds 5] [--split-after-us 200] [--spin-us 100]
//
// ADCC_BENCH_VERBOSE=1 prints each long segment's verdict, pops and ratios. `off / one` would be
// 1.00 on a quiet machine (the same single-threaded run): its spread is this run's noise floor.
//
// Writes bench/results/pool_split.{md,csv}.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <sstream>

#include "adcc/checker/checker_pool.h"
#include "adcc/scene/scene_compiler.h"
#include "cells/cells.h"
#include "support/bench_util.h"
#include "support/checker_bench.h"
#include "support/planner_bench.h"

using namespace adcc;

namespace {

using Clock = std::chrono::steady_clock;

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Wall seconds of one job of `segs` on `pool`; the verdicts go to `verdicts`.
double Time(CheckerPool& pool, const std::shared_ptr<const CompiledScene>& scene, const bench::Segments& segs,
            const CheckOptions& o, std::vector<Verdict>* verdicts) {
  const auto t0 = Clock::now();
  const std::vector<CheckResult> r = pool.Check(scene, SegmentRequest(segs, o));
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (verdicts != nullptr)
    for (const CheckResult& x : r) verdicts->push_back(x.verdict);
  return s;
}

// Best wall seconds of `job` on each of `pools` over `rounds` turns (the pools alternate);
// `same` is cleared when their verdicts differ.
std::vector<double> BestOf(const std::vector<CheckerPool*>& pools, const std::shared_ptr<const CompiledScene>& scene,
                           const bench::Segments& job, const CheckOptions& o, int rounds, bool& same) {
  std::vector<double> best(pools.size(), 1e30);
  for (int r = 0; r < rounds; ++r) {
    std::vector<std::vector<Verdict>> v(pools.size());
    for (size_t p = 0; p < pools.size(); ++p) best[p] = std::min(best[p], Time(*pools[p], scene, job, o, &v[p]));
    for (size_t p = 1; p < pools.size(); ++p) same = same && v[p] == v[0];
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv,
                          {{"cells", "ur10_thin,franka_fer_thin,kuka_iiwa14_thin,fig1a,fig12d"},
                           {"segments", "128"},
                           {"long", "16"},
                           {"batches", "4,64"},
                           {"rounds", "5"},
                           {"split-after-us", "200"},
                           {"spin-us", "100"}},
                          "[--cells a,b] [--segments N] [--long K] [--batches B1,B2] [--rounds R] "
                          "[--split-after-us U] [--spin-us S]");
  const std::string models = bench::ModelsDir();
  const size_t nseg = std::stoul(args["segments"]);
  const size_t nlong = std::stoul(args["long"]);
  const int rounds = std::max(1, std::stoi(args["rounds"]));
  const auto split_after = std::chrono::nanoseconds(static_cast<int64_t>(1e3 * std::stod(args["split-after-us"])));
  const auto spin = std::chrono::nanoseconds(static_cast<int64_t>(1e3 * std::stod(args["spin-us"])));
  std::ostringstream md, csv, one_md, batch_md;
  md << "# Long segments shared with idle workers\n\nMachine: " << bench::CpuName() << " (2 cores, shared; load "
     << bench::MachineLoad() << " at the start). Command: `build/bench/adcc_bench_pool_split --cells " << args["cells"]
     << " --segments " << nseg << " --long " << nlong << " --batches " << args["batches"] << " --rounds " << rounds
     << " --split-after-us " << args["split-after-us"] << " --spin-us " << args["spin-us"]
     << "`. The seeded segments of `adcc_bench_peer_ompl` (default checker: refined, epsilon 1e-3; no cache) on three "
        "CheckerPools side by side: `one` (1 worker), `off` (2 workers, no split: the pool before issue 32; both sleep as "
        "soon as they are out of work) and `on` (2 workers, a one-segment path that has run "
     << args["split-after-us"] << " us hands half its queue to an idle worker, and a worker out of work spins "
     << args["spin-us"] << " us before it sleeps). Wall clock, best of " << rounds
     << " turns per pool. Verdicts are compared across the pools (`same`).\n\n";
  one_md << "## One-segment jobs (the --long longest segments, each sent alone)\n\n`ratio` = wall on 2 workers / wall "
            "on 1 worker: median over the segments, and sum of walls / sum. Target with the split: <= 0.6x. `seeds "
            "share`: the two endpoints' seeds (one stationary check each, timed apart) / the one-worker wall: the part "
            "before the first pop, which the two workers share as two halves (one endpoint each).\n\n"
            "| cell | segments | one ms (median) | seeds share | off / one (median) | on / one (median) | on / one (sum) | "
            "tasks lent per segment | same |\n|---|---|---|---|---|---|---|---|---|\n";
  batch_md << "## Batches of B segments\n\n`idle loss` = 1 - T_one / (2 T): the share of two workers' time not spent "
              "checking as one worker would. B = 64 is about what this shared machine reaches without a tail. Target "
              "with the split: <= 10 % at B = 4.\n\n"
              "| cell | B | batches | one ms (mean) | idle loss off | idle loss on | on / off (wall) | same |\n"
              "|---|---|---|---|---|---|---|---|\n";
  csv << "cell,kind,B,count,one_ms,off_ratio,on_ratio,on_ratio_sum,idle_loss_off,idle_loss_on,tasks_lent,same\n";
  for (const std::string& name : bench::Split(args["cells"])) {
    const auto found = bench::cells::MakeCellOrSkip(name, models, 1);
    if (!found) continue;
    auto scene = std::make_shared<const CompiledScene>(CompileScene(found->scene));
    const bench::Segments segs = bench::cells::MakeSegments(*scene, nseg, bench::cells::SegmentOptions{});
    CheckOptions o;
    o.use_cache = false;
    // `one` and `off` sleep at once when out of work, as the pool did before issue 32.
    CheckerPool one({.threads = 1, .spin = std::chrono::nanoseconds(0)});
    CheckerPool off({.threads = 2, .split_after = std::chrono::nanoseconds(-1), .spin = std::chrono::nanoseconds(0)});
    CheckerPool on({.threads = 2, .split_after = split_after, .spin = spin});

    // The long segments: by their one-worker time.
    std::vector<std::pair<double, size_t>> by_time;
    for (size_t i = 0; i < segs.size(); ++i) by_time.emplace_back(Time(one, scene, {segs[i]}, o, nullptr), i);
    std::sort(by_time.rbegin(), by_time.rend());
    by_time.resize(std::min(nlong, by_time.size()));
    std::vector<double> t_one, r_off, r_on, seed_share;
    const DynamicChecker checker(scene);
    CheckerWorkspace ws;
    double sum_one = 0, sum_on = 0;
    bool same = true;
    const uint64_t lent_before = on.stats().tasks_lent;
    for (size_t k = 0; k < by_time.size(); ++k) {
      const bench::Segments job{segs[by_time[k].second]};
      const std::vector<double> best = BestOf({&one, &off, &on}, scene, job, o, rounds, same);
      const double b_one = best[0], b_off = best[1], b_on = best[2];
      // The endpoints' seeds (what runs before the first pop): a stationary path checks one.
      const auto& [q_a, q_b] = job[0];
      double seeds = 1e30;
      for (int r = 0; r < rounds; ++r) {
        const auto t0 = Clock::now();
        checker.CheckPath({q_a, q_a}, o, ws);
        checker.CheckPath({q_b, q_b}, o, ws);
        seeds = std::min(seeds, std::chrono::duration<double>(Clock::now() - t0).count());
      }
      seed_share.push_back(seeds / b_one);
      if (std::getenv("ADCC_BENCH_VERBOSE") != nullptr) {
        const CheckResult r1 = checker.CheckPath({q_a, q_b}, o, ws);
        std::fprintf(stderr, "  segment %zu: %s, %lu pops, one %.3f ms, on/one %.2f, off/one %.2f\n", by_time[k].second,
                     VerdictName(r1.verdict), static_cast<unsigned long>(r1.stats.queue_pops), 1e3 * b_one,
                     b_on / b_one, b_off / b_one);
      }
      t_one.push_back(b_one);
      r_off.push_back(b_off / b_one);
      r_on.push_back(b_on / b_one);
      sum_one += b_one;
      sum_on += b_on;
      bench::Progress(name + " one-segment jobs", k + 1, by_time.size());
    }
    const double lent = double(on.stats().tasks_lent - lent_before) / std::max<size_t>(1, by_time.size() * rounds);
    char line[320];
    std::snprintf(line, sizeof line, "| %s | %zu | %.3f | %.2f | %.2f | %.2f | %.2f | %.1f | %s |\n", name.c_str(),
                  by_time.size(), 1e3 * Median(t_one), Median(seed_share), Median(r_off), Median(r_on), sum_on / std::max(sum_one, 1e-12),
                  lent, same ? "yes" : "NO");
    one_md << line;
    std::fprintf(stderr, "%s", line);
    csv << name << ",one_segment,1," << by_time.size() << "," << 1e3 * Median(t_one) << "," << Median(r_off) << ","
        << Median(r_on) << "," << sum_on / std::max(sum_one, 1e-12) << ",,," << lent << "," << same << "\n";

    for (const std::string& b_text : bench::Split(args["batches"])) {
      const size_t b = std::max<size_t>(1, std::stoul(b_text));
      double w_one = 0, w_off = 0, w_on = 0;
      size_t batches = 0;
      bool same_b = true;
      for (size_t from = 0; from + b <= segs.size(); from += b, ++batches) {
        const bench::Segments job(segs.begin() + static_cast<std::ptrdiff_t>(from),
                                  segs.begin() + static_cast<std::ptrdiff_t>(from + b));
        const std::vector<double> best = BestOf({&one, &off, &on}, scene, job, o, rounds, same_b);
        w_one += best[0];
        w_off += best[1];
        w_on += best[2];
        bench::Progress(name + " B=" + b_text, from + b, segs.size());
      }
      if (batches == 0) continue;  // fewer segments than B
      const double loss_off = 1.0 - w_one / (2.0 * std::max(w_off, 1e-12));
      const double loss_on = 1.0 - w_one / (2.0 * std::max(w_on, 1e-12));
      std::snprintf(line, sizeof line, "| %s | %zu | %zu | %.3f | %.1f %% | %.1f %% | %.2f | %s |\n", name.c_str(), b,
                    batches, 1e3 * w_one / std::max<size_t>(1, batches), 100 * loss_off, 100 * loss_on,
                    w_on / std::max(w_off, 1e-12), same_b ? "yes" : "NO");
      batch_md << line;
      std::fprintf(stderr, "%s", line);
      csv << name << ",batch," << b << "," << batches << "," << 1e3 * w_one / std::max<size_t>(1, batches) << ",,,,"
          << loss_off << "," << loss_on << ",," << same_b << "\n";
    }
  }
  md << one_md.str() << "\n" << batch_md.str() << "\nMachine load at the end: " << bench::MachineLoad() << ".\n";
  bench::Write("pool_split.md", md.str());
  bench::Write("pool_split.csv", csv.str());
  std::printf("%s", md.str().c_str());
  return 0;
}
