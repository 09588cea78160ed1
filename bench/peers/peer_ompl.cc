// Peer benchmark, segment level (issue 9): adcc's certified checkers against what planners use
// today, OMPL 1.5's DiscreteMotionValidator with a state validity checker running FCL 0.7
// (fcl::collide on BVHModel<OBBRSS> of the same triangles, over the compiled scene's candidate
// pairs), on the same seeded segments with free endpoints (bench/cells/README.md).
//
//   build/bench/adcc_bench_peer_ompl [--segments 150] [--cells a,b,...] [--quick 1] [--seed 1]
//
// Ground truth: OMPL's own bisection at a fraction of 1e-4 of the space extent over the same FCL
// checker (dense static sampling), united with the collisions adcc's epsilon-0 checkers
// witness when FCL confirms the witness configuration collides. A checker "misses" a segment
// it calls free that the ground truth finds colliding. Writes bench/results/peer_ompl.{md,csv}
// and plots peer_ompl.png through plot_peer_ompl.py.
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <memory>
#include <ompl/base/DiscreteMotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/Console.h>
#include <sstream>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/kinematics/forward_kinematics.h"
#include "adcc/scene/scene_compiler.h"
#include "support/bench_util.h"
#include "support/fcl_checker.h"
#include "cells/cells.h"
#include "support/checker_bench.h"

namespace {

using namespace adcc;
namespace ob = ompl::base;
using adcc::bench::FclChecker;

// OMPL at one longest-valid-segment fraction, over the FCL checker.
struct OmplPeer {
  ob::SpaceInformationPtr si;
  ob::MotionValidatorPtr mv;
  ob::State *a, *b;
  OmplPeer(const CompiledScene& s, FclChecker& fcl, double fraction) {
    const size_t n = s.dof();
    auto space = std::make_shared<ob::RealVectorStateSpace>(n);
    ob::RealVectorBounds bounds(n);
    for (size_t i = 0; i < n; ++i) {
      bounds.setLow(i, s.dofs()[i].lower);
      bounds.setHigh(i, s.dofs()[i].upper);
    }
    space->setBounds(bounds);
    si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(
        [&fcl](const ob::State* st) { return !fcl.Collides(st->as<ob::RealVectorStateSpace::StateType>()->values); });
    si->setStateValidityCheckingResolution(fraction);
    mv = std::make_shared<ob::DiscreteMotionValidator>(si);
    si->setMotionValidator(mv);
    si->setup();
    a = si->allocState();
    b = si->allocState();
  }
  ~OmplPeer() {
    si->freeState(a);
    si->freeState(b);
  }
  bool Free(const Config& q_a, const Config& q_b) {
    for (Eigen::Index i = 0; i < q_a.size(); ++i) {
      a->as<ob::RealVectorStateSpace::StateType>()->values[i] = q_a[i];
      b->as<ob::RealVectorStateSpace::StateType>()->values[i] = q_b[i];
    }
    return mv->checkMotion(a, b);
  }
};

struct Row {
  std::string checker;
  double fraction = 0;  // OMPL only
  double ms = 0;
  size_t colliding = 0, missed = 0, undecided = 0, extra = 0;  // extra: colliding by it, free by ground truth
};

std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  auto args =
      bench::Args(argc, argv, {{"segments", "150"}, {"cells", ""}, {"quick", "0"}, {"seed", "1"}, {"reach", "1"},
                                {"out", "peer_ompl"}},
                  "[--segments N] [--cells a,b,...] [--quick 1] [--seed S] [--reach R] [--out NAME]");
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const bool quick = args["quick"] == "1";
  const size_t n = quick ? 4 : std::stoul(args["segments"]);
  const uint64_t seed = std::stoull(args["seed"]);
  const std::string models = bench::ModelsDir();
  if (models.empty()) std::fprintf(stderr, "shared models not found: builtin cells only\n");
  std::vector<std::string> names =
      args["cells"].empty() ? bench::cells::CellNames(models) : bench::Split(args["cells"]);
  if (quick && args["cells"].empty()) names = {names.front(), "fig11a"};
  const std::vector<double> fractions = {0.01, 0.005, 0.001, 0.0005};
  const double gt_fraction = 1e-4;

  std::ostringstream md, csv, summary, verdict_split;
  csv << "cell,checker,fraction,ms_per_segment,colliding,missed,undecided,extra,gt_colliding,segments\n";
  md << "# Peer benchmark, segment level: adcc vs OMPL DiscreteMotionValidator + FCL\n\n"
     << "Machine: " << bench::CpuName() << " (2 cores shared with other jobs; every figure of a cell is "
     << "measured in the same run, ratios are what count). Command: `build/bench/adcc_bench_peer_ompl --segments " << n
     << " --reach " << args["reach"] << (args["cells"].empty() ? "" : " --cells " + args["cells"])
     << (args["out"] == "peer_ompl" ? "" : " --out " + args["out"]) << "`. " << n
     << " seeded segments per cell with free endpoints (bench/cells/README.md; "
     << "q_b = q_a + f (q_c - q_a), f uniform in (0, " << args["reach"]
     << "]: at reach 1 they average 0.2 of the extent, "
     << "RRTConnect's default range), single thread, "
     << "no cache.\n\n"
     << "- OMPL 1.5 `DiscreteMotionValidator` at longest-valid-segment fraction f of the space extent, state "
        "validity by `fcl::collide` (FCL 0.7, `BVHModel<OBBRSS>` of the same triangles) over the compiled scene's "
        "candidate pairs, plain overlap.\n"
     << "- adcc `adaptive e=0` / `refined e=0`: certified, epsilon 0 (same semantics as plain overlap), time budget 1 "
        "s "
        "per segment (undecided when it runs out: never called free); `default` "
        "is what a user gets without `--method`: "
     << CheckMethodName(CheckOptions{}.method) << ", epsilon " << CheckOptions{}.epsilon
     << " (pairs closer than that count as colliding), free prefix "
     << (CheckOptions{}.free_prefix ? "on" : "off (opt-in)")
     << ", cell certificates on; `default without cells` is the same without them (CheckOptions::use_cells).\n"
     << "- Ground truth: OMPL's bisection at f = 1e-4 over the same FCL checker, united with the adcc e=0 witnesses "
        "that FCL confirms. missed = called free but colliding; extra = called colliding, ground truth free.\n"
     << "- x@zero-miss: adcc time / OMPL time at the coarsest f from which on OMPL misses nothing (there and at every "
        "finer f measured; `-` when none does); "
        "x@0.01: / OMPL at f = 0.01.\n\n";
  const double t_start = bench::Seconds();
  for (const std::string& name : names) {
    const double t_cell = bench::Seconds();
    const bench::cells::Cell cell = bench::cells::MakeCell(name, models, seed);
    auto scene = std::make_shared<const CompiledScene>(CompileScene(cell.scene));
    bench::cells::SegmentOptions so;
    so.seed = seed;
    so.reach = std::stod(args["reach"]);
    const auto segs = bench::cells::MakeSegments(*scene, n, so);
    FclChecker fcl(*scene);
    DynamicChecker checker(scene);
    CheckerWorkspace ws;
    std::fprintf(stderr, "[%5.0f s] %s: %zu dof, %zu pairs, %zu segments\n", bench::Seconds() - t_start, name.c_str(),
                 scene->dof(), scene->pairs_for(0.0).size(), segs.size());

    // Ground truth by dense sampling (OMPL's bisection order, early exit).
    std::vector<bool> gt(segs.size());
    {
      OmplPeer dense(*scene, fcl, gt_fraction);
      for (size_t i = 0; i < segs.size(); ++i) {
        gt[i] = !dense.Free(segs[i].first, segs[i].second);
        bench::Progress(name + " ground truth", i + 1, segs.size());
      }
    }
    size_t endpoint_disagree = 0;
    for (const auto& [q_a, q_b] : segs) endpoint_disagree += fcl.Collides(q_a.data()) || fcl.Collides(q_b.data());

    // adcc.
    struct AdccRun {
      std::string name;
      CheckOptions o;
    };
    std::vector<AdccRun> runs(4);
    runs[0].name = "adaptive e=0";
    runs[0].o.method = CheckMethod::kAdaptive;
    runs[1].name = "refined e=0";
    runs[1].o.method = CheckMethod::kRefined;
    for (int k = 0; k < 2; ++k) {
      runs[k].o.epsilon = 0;
      runs[k].o.free_prefix = false;
      runs[k].o.max_seconds = 1;  // bounds the run near grazing contacts; undecided ones are counted
    }
    runs[2].name = "default";
    runs[3].name = "default without cells";  // the same without the cell certificates (issue 20)
    runs[3].o.use_cells = false;
    for (auto& r : runs) r.o.use_cache = false;
    std::vector<std::vector<CheckResult>> results(runs.size());
    std::vector<Row> rows;
    std::vector<double> default_ms(segs.size()), ompl01_ms(segs.size());  // per segment: the split by verdict
    for (size_t k = 0; k < runs.size(); ++k) {
      Row row{"adcc " + runs[k].name};
      const double t0 = bench::Seconds();
      for (size_t i = 0; i < segs.size(); ++i) {
        const double ts = bench::Seconds();
        results[k].push_back(checker.CheckSegment(segs[i].first, segs[i].second, runs[k].o, ws));
        if (k == 2) default_ms[i] = 1e3 * (bench::Seconds() - ts);
      }
      row.ms = 1e3 * (bench::Seconds() - t0) / segs.size();
      rows.push_back(row);
      std::fprintf(stderr, "  %-18s %9.3f ms/segment\n", runs[k].name.c_str(), row.ms);
    }
    // Witnesses at epsilon 0 that FCL confirms join the ground truth (grazing contacts the
    // dense sampling stepped over).
    size_t from_witness = 0, unconfirmed = 0;
    for (size_t k = 0; k < 2; ++k)
      for (size_t i = 0; i < segs.size(); ++i) {
        const CheckResult& r = results[k][i];
        if (r.verdict != Verdict::kColliding || gt[i]) continue;
        if (fcl.Collides(r.witness->q.data())) {
          gt[i] = true;
          ++from_witness;
        } else {
          ++unconfirmed;
        }
      }
    const size_t gt_colliding = std::count(gt.begin(), gt.end(), true);
    for (size_t k = 0; k < runs.size(); ++k)
      for (size_t i = 0; i < segs.size(); ++i) {
        const Verdict v = results[k][i].verdict;
        rows[k].colliding += v == Verdict::kColliding;
        rows[k].undecided += v == Verdict::kUndecided;
        rows[k].missed += v == Verdict::kFree && gt[i];
        rows[k].extra += v == Verdict::kColliding && !gt[i];
        if (v == Verdict::kFree && gt[i])
          std::fprintf(stderr, "  SOUNDNESS: adcc %s called segment %zu of %s free; FCL finds a collision\n",
                       runs[k].name.c_str(), i, name.c_str());
      }

    // OMPL at each fraction.
    std::vector<Row> peer;
    for (double f : fractions) {
      OmplPeer p(*scene, fcl, f);
      Row row{"OMPL+FCL", f};
      std::vector<bool> freev;
      const double t0 = bench::Seconds();
      for (size_t i = 0; i < segs.size(); ++i) {
        const double ts = bench::Seconds();
        freev.push_back(p.Free(segs[i].first, segs[i].second));
        if (f == fractions[0]) ompl01_ms[i] = 1e3 * (bench::Seconds() - ts);
      }
      row.ms = 1e3 * (bench::Seconds() - t0) / segs.size();
      for (size_t i = 0; i < segs.size(); ++i) {
        row.colliding += !freev[i];
        row.missed += freev[i] && gt[i];
        row.extra += !freev[i] && !gt[i];
      }
      peer.push_back(row);
      std::fprintf(stderr, "  OMPL f=%-11g %9.3f ms/segment, %zu missed\n", f, row.ms, row.missed);
    }
    // The coarsest fraction from which on OMPL misses nothing: zero misses there and at every
    // finer fraction measured (peer rows run from coarse to fine).
    const Row* zero = nullptr;
    for (auto it = peer.rbegin(); it != peer.rend() && it->missed == 0; ++it) zero = &*it;

    md << "## " << name << "\n\n"
       << cell.description << ". " << scene->dof() << " dof, " << scene->pairs_for(0.0).size() << " candidate pairs, "
       << segs.size() << " segments, " << gt_colliding << " colliding by ground truth (" << from_witness
       << " of them found only by adcc's witnesses";
    if (unconfirmed) md << "; " << unconfirmed << " e=0 witnesses FCL does not confirm (touching)";
    if (endpoint_disagree) md << "; " << endpoint_disagree << " endpoints FCL calls colliding";
    md << ").\n\n| checker | ms / segment | colliding | missed | extra | undecided | x@zero-miss | x@0.01 |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const Row& r : peer)
      md << "| OMPL+FCL f=" << r.fraction << " | " << Fmt("%.3f", r.ms) << " | " << r.colliding << " | " << r.missed
         << " | " << r.extra << " | - | - | - |\n";
    for (const Row& r : rows) {
      md << "| " << r.checker << " | " << Fmt("%.3f", r.ms) << " | " << r.colliding << " | " << r.missed << " | "
         << r.extra << " | " << r.undecided << " | " << (zero ? Fmt("%.3f", r.ms / zero->ms) : "-") << " | "
         << Fmt("%.3f", r.ms / peer[0].ms) << " |\n";
    }
    md << "\n";
    // Where adcc's time goes: the segments free by ground truth against the colliding ones
    // (mean ms each; OMPL stops at its first colliding sample, adcc at its first witness).
    {
      double sum[2][2] = {{0, 0}, {0, 0}};  // [free, colliding][OMPL f=0.01, adcc default]
      size_t count[2] = {0, 0};
      for (size_t i = 0; i < segs.size(); ++i) {
        sum[gt[i]][0] += ompl01_ms[i], sum[gt[i]][1] += default_ms[i];
        ++count[gt[i]];
      }
      md << "By ground truth, mean ms per segment:";
      verdict_split << "| " << name << " | ";
      for (int c = 0; c < 2; ++c) {
        if (count[c] == 0) {
          verdict_split << "0 | - | - | - | ";
          continue;
        }
        const double o = sum[c][0] / double(count[c]), a = sum[c][1] / double(count[c]);
        md << (c ? "; " : " ") << count[c] << (c ? " colliding" : " free") << ": OMPL f=0.01 " << Fmt("%.3f", o)
           << ", adcc default " << Fmt("%.3f", a) << " (" << Fmt("%.2f", a / o) << "x)";
        verdict_split << count[c] << " | " << Fmt("%.3f", o) << " | " << Fmt("%.3f", a) << " | " << Fmt("%.2f", a / o)
                      << "x | ";
      }
      md << ". Share of adcc default's time on the colliding ones: "
         << Fmt("%.0f", 100.0 * sum[1][1] / std::max(1e-12, sum[0][1] + sum[1][1])) << " %.\n\n";
      verdict_split << Fmt("%.0f", 100.0 * sum[1][1] / std::max(1e-12, sum[0][1] + sum[1][1])) << " % |\n";
    }
    const Row& def = rows[2];
    summary << "| " << name << " | " << gt_colliding << "/" << segs.size() << " | " << Fmt("%.3f", peer[0].ms) << " ("
            << peer[0].missed << ") | " << (zero ? Fmt("%g", zero->fraction) + ": " + Fmt("%.3f", zero->ms) : "none")
            << " | " << Fmt("%.3f", rows[0].ms) << " | " << Fmt("%.3f", rows[1].ms) << " | " << Fmt("%.3f", def.ms)
            << " (" << def.missed << ") | " << Fmt("%.3f", rows[3].ms) << " | "
            << (zero ? Fmt("%.3f", rows[1].ms / zero->ms) : "-") << " | "
            << (zero ? Fmt("%.3f", def.ms / zero->ms) : "-") << " | " << Fmt("%.3f", def.ms / peer[0].ms) << " | "
            << Fmt("%.3f", rows[3].ms / peer[0].ms) << " |\n";
    for (const Row& r : peer)
      csv << name << ",OMPL+FCL," << r.fraction << "," << Fmt("%.6f", r.ms) << "," << r.colliding << "," << r.missed
          << ",0," << r.extra << "," << gt_colliding << "," << segs.size() << "\n";
    for (const Row& r : rows)
      csv << name << "," << r.checker << ",," << Fmt("%.6f", r.ms) << "," << r.colliding << "," << r.missed << ","
          << r.undecided << "," << r.extra << "," << gt_colliding << "," << segs.size() << "\n";
    std::fprintf(stderr, "  cell done in %.0f s\n", bench::Seconds() - t_cell);
  }
  std::ostringstream head;
  head << "## Summary\n\nms per segment; OMPL misses in parentheses.\n\n"
       << "| cell | colliding (truth) | OMPL f=0.01 | OMPL coarsest zero-miss f: ms | adaptive e=0 | refined e=0 | "
          "default | default without cells | refined / zero-miss | default / zero-miss | default / f=0.01 | "
          "no cells / f=0.01 |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|\n"
       << summary.str() << "\n"
       << "Split by ground truth (mean ms per segment, OMPL at f=0.01 against adcc default, the same segments):\n\n"
       << "| cell | free | OMPL | adcc | ratio | colliding | OMPL | adcc | ratio | adcc's time on colliding |\n"
       << "|---|---|---|---|---|---|---|---|---|---|\n"
       << verdict_split.str() << "\n";
  const std::string text = md.str();
  const size_t cut = text.find("## ");
  const std::string out = text.substr(0, cut) + head.str() + text.substr(cut);
  const std::string base = args["out"] + (quick ? "_quick" : "");
  bench::Write(base + ".md", out);
  bench::Write(base + ".csv", csv.str());
  if (!quick) {
    const std::string py = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3 " : "python3 ";
    const std::string cmd = py + std::string(ADCC_BENCH_SOURCE_DIR) + "/plot_peer_ompl.py " + bench::ResultsDir() +
                            "/" + base + ".csv " + bench::ResultsDir() + "/" + base + ".png";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "plot failed: %s\n", cmd.c_str());
  }
  std::fprintf(stderr, "total %.0f s\n", bench::Seconds() - t_start);
  return 0;
}
