// The tail of a batch on the checker pool (issue 20, "measure and keep what pays"): how much of
// a batch's wall time one worker of two spends idle while the other finishes the batch's last
// segment, and what splitting that segment as DynamicChecker::CheckSegmentOnThreads does could
// win back. Decides whether the pool should split a batch's tail segment; it builds nothing.
//
// Per cell and batch size B: the seeded segments of `adcc_bench_peer_ompl` in batches of B
// paths, each batch one CheckerPool job on 2 workers (default checker, no cache), wall clock.
// tail = batch done - second-to-last path done (for B = 1: the whole batch): the stretch with
// one worker idle. The tail's last segment is then timed alone on one thread and through
// CheckSegmentOnThreads on two (best of --rounds, alternating), which gives the split's ratio r
// on exactly the segments that end batches. Bound on the split's gain: the split can only start
// when the other worker goes idle, so at most tail x (1 - r) per batch (less when the segment
// was already part done), summed over the batches and divided by the summed batch walls.
//
//   build/bench/adcc_bench_pool_tail [--cells a,b] [--segments 256] [--batches 1,4,16,64] [--rounds 3]
//
// Writes bench/results/pool_tail.{md,csv}.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <future>
#include <map>
#include <mutex>
#include <sstream>

#include "adcc/checker/checker_pool.h"
#include "adcc/scene/scene_compiler.h"
#include "support/bench_util.h"
#include "cells/cells.h"
#include "support/planner_bench.h"
#include "support/checker_bench.h"

using namespace adcc;

namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t0, Clock::time_point t) { return std::chrono::duration<double>(t - t0).count(); }

struct BatchRun {
  double wall = 0, tail = 0;
  size_t last = 0;  ///< the path that finished last
};

BatchRun RunBatch(CheckerPool& pool, const std::shared_ptr<const CompiledScene>& scene, const bench::Segments& segs,
                  size_t from, size_t count, const CheckOptions& o) {
  bench::Segments batch(segs.begin() + static_cast<std::ptrdiff_t>(from),
                        segs.begin() + static_cast<std::ptrdiff_t>(from + count));
  std::mutex m;
  std::vector<std::pair<double, size_t>> done;  // (seconds since submit, path)
  // on_done wakes the main thread (which sleeps meanwhile: the two workers have the cores). The
  // promise is shared with the callback, which may still be inside set_value when wait returns.
  auto finished = std::make_shared<std::promise<void>>();
  auto all_done = finished->get_future();
  const auto t0 = Clock::now();
  pool.Submit(scene, SegmentRequest(batch, o), {},
              [&](size_t path, const CheckResult&) {
                const double t = Since(t0, Clock::now());
                std::lock_guard<std::mutex> lock(m);
                done.emplace_back(t, path);
              },
              [finished](std::vector<CheckResult>) { finished->set_value(); });
  all_done.wait();
  std::sort(done.begin(), done.end());
  BatchRun r;
  r.wall = done.back().first;
  r.tail = count >= 2 ? done.back().first - done[count - 2].first : r.wall;
  r.last = from + done.back().second;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv,
                          {{"cells", "ur10_thin,franka_fer_thin,kuka_iiwa14_thin,fig1a,fig12d"},
                           {"segments", "256"},
                           {"batches", "1,4,16,64"},
                           {"rounds", "3"}},
                          "[--cells a,b] [--segments N] [--batches B1,B2] [--rounds R]");
  const std::string models = bench::ModelsDir();
  const size_t nseg = std::stoul(args["segments"]);
  const int rounds = std::stoi(args["rounds"]);
  std::ostringstream md, csv;
  md << "# The tail of a batch on the checker pool\n\nMachine: " << bench::CpuName() << " (2 cores, shared; load "
     << bench::MachineLoad() << " at the start). Command: `build/bench/adcc_bench_pool_tail --cells " << args["cells"]
     << " --segments " << nseg << " --batches " << args["batches"] << " --rounds " << rounds
     << "`. The seeded segments of `adcc_bench_peer_ompl` in batches of B paths, each batch one CheckerPool job on 2 "
        "workers (default checker: refined, epsilon 1e-3; no cache); wall clock. `tail` = batch done - second-to-last "
        "path done (B = 1: the whole batch), the time one worker sits idle. `r` = CheckSegmentOnThreads on 2 threads / "
        "CheckSegment on 1 for the segments that ended the batches (median; best of "
     << rounds
     << " alternating runs each). `gain bound` = sum of tail x (1 - r) over sum of batch walls: what splitting the "
        "tail segment could at most win back (the split starts only once a worker is idle).\n\n"
        "| cell | B | batches | batch wall ms (mean) | tail share | r (median) | gain bound |\n|---|---|---|---|---|---|---|\n";
  csv << "cell,batch,batches,wall_ms_mean,tail_share,r_median,gain_bound\n";
  for (const std::string& name : bench::Split(args["cells"])) {
    const auto found = bench::cells::MakeCellOrSkip(name, models, 1);
    if (!found) continue;
    const bench::cells::Cell& cell = *found;
    auto scene = std::make_shared<const CompiledScene>(CompileScene(cell.scene));
    const auto segs = bench::cells::MakeSegments(*scene, nseg, bench::cells::SegmentOptions{});
    DynamicChecker checker(scene);
    CheckOptions o;
    o.use_cache = false;
    CheckerPool pool({.threads = 2});
    std::vector<CheckerWorkspace> ws(2);
    // Per segment, the split's ratio (measured once per segment that ends a batch).
    std::map<size_t, double> ratio_of;
    auto ratio = [&](size_t i) {
      if (auto it = ratio_of.find(i); it != ratio_of.end()) return it->second;
      double one = 1e30, two = 1e30;
      for (int k = 0; k < rounds; ++k) {
        auto t0 = Clock::now();
        checker.CheckSegment(segs[i].first, segs[i].second, o, ws[0]);
        one = std::min(one, Since(t0, Clock::now()));
        t0 = Clock::now();
        checker.CheckSegmentOnThreads(segs[i].first, segs[i].second, o, ws);
        two = std::min(two, Since(t0, Clock::now()));
      }
      return ratio_of[i] = two / std::max(one, 1e-9);
    };
    for (const std::string& b_text : bench::Split(args["batches"])) {
      const size_t b = std::max<size_t>(1, std::stoul(b_text));
      double wall = 0, tail = 0, win = 0;
      std::vector<double> rs;
      size_t batches = 0;
      for (size_t from = 0; from + b <= segs.size(); from += b, ++batches) {
        const BatchRun run = RunBatch(pool, scene, segs, from, b, o);
        const double r = ratio(run.last);
        wall += run.wall;
        tail += run.tail;
        win += run.tail * std::max(0.0, 1.0 - r);
        rs.push_back(r);
        bench::Progress(name + " B=" + b_text, from + b, segs.size());
      }
      std::nth_element(rs.begin(), rs.begin() + rs.size() / 2, rs.end());
      const double r_med = rs.empty() ? 1.0 : rs[rs.size() / 2];
      char line[256];
      std::snprintf(line, sizeof line, "| %s | %zu | %zu | %.3f | %.3f | %.2f | %.3f |\n", name.c_str(), b, batches,
                    1e3 * wall / std::max<size_t>(batches, 1), tail / std::max(wall, 1e-12), r_med,
                    win / std::max(wall, 1e-12));
      md << line;
      std::fprintf(stderr, "%s", line);
      csv << name << "," << b << "," << batches << "," << 1e3 * wall / std::max<size_t>(batches, 1) << ","
          << tail / std::max(wall, 1e-12) << "," << r_med << "," << win / std::max(wall, 1e-12) << "\n";
    }
  }
  md << "\nMachine load at the end: " << bench::MachineLoad() << ".\n";
  bench::Write("pool_tail.md", md.str());
  bench::Write("pool_tail.csv", csv.str());
  std::printf("%s", md.str().c_str());
  return 0;
}
