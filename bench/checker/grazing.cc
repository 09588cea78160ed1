// Grazing contacts (issue 9): segments that end just short of a first contact, and just past
// it, at epsilon = 0. On seeded colliding segments with free endpoints (bench/cells), the first
// contact t* is found by dense static sampling then bisection with static checks (plain
// overlap, StaticCheck) to 1e-12 in t; from each, q_a -> q(t* - d) grazes but is free and
// q_a -> q(t* + d) collides, for d in {1e-3, 1e-5, 1e-7}. Adaptive, refined and the default
// checker (what a user gets without --method) check them with a time budget per segment;
// undecided counts as not free. A past-contact segment called free is a soundness bug: the run
// prints a reproducer, writes it to grazing_soundness.txt and exits 1.
//
//   build/bench/adcc_bench_grazing [--segments 10] [--cells a,b,...] [--builtins fig1a,fig11a,fig12d]
//                                  [--budget 2] [--samples 2000] [--seed 1]
// writes bench/results/grazing.{md,csv} and grazing.png (plot_grazing.py).
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <tuple>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/proximity/static_check.h"
#include "adcc/scene/scene_compiler.h"
#include "support/bench_util.h"
#include "cells/cells.h"
#include "support/checker_bench.h"

namespace {

using namespace adcc;

// The checkers' own interpolation (dynamic_checker.cc): linear in c-space.
Config At(const Config& q_a, const Config& q_b, double t) { return q_a + t * (q_b - q_a); }

bool Collides(const CompiledScene& s, const Config& q) { return StaticCheck(s, q, false).collides; }

// First contact of a segment by static checks (BracketFirstContact, static_check.h).
bool FirstContact(const CompiledScene& s, const Config& q_a, const Config& q_b, size_t samples, double tol, double* lo,
                  double* hi) {
  const auto c = BracketFirstContact(s, q_a, q_b, int(samples), tol);
  if (c) std::tie(*lo, *hi) = *c;
  return c.has_value();
}

struct Case {
  size_t segment = 0;    // index among the cell's seeded segments
  double d = 0, hi = 0;  // hi: q(hi) of the original segment collides (t* within 1e-12 below)
  bool past = false;     // ends at t* + d (colliding) rather than t* - d (free)
  Config q_a, q_b;
};

struct Method {
  std::string name;
  CheckOptions o;
};

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * (v.size() - 1) + 0.5))];
}

std::string Fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string Vec(const Config& q) {
  std::string s;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (i) s += " ";
    s += Fmt("%.17g", q[i]);
  }
  return s;
}

}  // namespace

int Main(int argc, char** argv) {
  auto args =
      bench::Args(argc, argv,
                  {{"segments", "10"},
                   {"cells", ""},
                   {"builtins", "fig1a,fig11a,fig12d"},
                   {"budget", "2"},
                   {"samples", "2000"},
                   {"seed", "1"}},
                  "[--segments N] [--cells a,b,...] [--builtins a,b,...] [--budget S] [--samples M] [--seed S]");
  const size_t n = std::stoul(args["segments"]), samples = std::stoul(args["samples"]);
  const double budget = std::stod(args["budget"]);
  const uint64_t seed = std::stoull(args["seed"]);
  const std::vector<double> ds = {1e-3, 1e-5, 1e-7};
  const double tol = 1e-12;
  const std::string models = bench::ModelsDir();

  // Cells: every thin-obstacle robot cell (skipped without ../shared/models), plus builtins.
  std::vector<std::string> names;
  if (!args["cells"].empty()) {
    names = bench::Split(args["cells"]);
  } else {
    if (models.empty()) std::fprintf(stderr, "shared models not found: thin robot cells skipped\n");
    for (const std::string& c : bench::cells::CellNames(models))
      if (c.find("_thin") != std::string::npos) names.push_back(c);
    if (!args["builtins"].empty())
      for (const std::string& b : bench::Split(args["builtins"])) names.push_back(b);
  }

  std::vector<Method> methods(2);
  methods[0].name = "adaptive";
  methods[0].o.method = CheckMethod::kAdaptive;
  methods[1].name = "refined";
  methods[1].o.method = CheckMethod::kRefined;
  for (Method& m : methods) m.o.free_prefix = false;
  // The default is what a user gets without options, at epsilon 0. Run separately only when it
  // is not one of the two above (it would measure the same thing twice).
  const CheckOptions def;
  const bool default_is_refined = def.method == CheckMethod::kRefined;
  if (def.method != CheckMethod::kAdaptive && !default_is_refined) methods.push_back({"default", def});
  for (Method& m : methods) {
    m.o.epsilon = 0;
    m.o.max_seconds = budget;  // undecided when it runs out: counted, never free
    m.o.max_bv_tests = 0;
    m.o.use_cache = false;
  }
  auto label = [&](const Method& m) {
    return m.name + (m.name != "default" && m.o.method == def.method ? " (default)" : "");
  };

  std::ostringstream md, csv, summary, repro;
  csv << "cell,method,side,d,segments,ms_mean,ms_median,ms_p90,ms_max,free,colliding,undecided,static_ms,median_over_"
         "static,"
         "past_called_free,short_colliding_confirmed,wall_ms_mean\n";
  md << "# Grazing contacts: segments ending just short of / just past a first contact, epsilon = 0\n\n"
     << "Machine: " << bench::CpuName() << " (2 cores shared with other jobs; one thread). Command: "
     << "`build/bench/adcc_bench_grazing --segments " << n << " --budget " << args["budget"] << " --samples " << samples
     << "`.\n\n"
     << "Per cell, the first " << n << " seeded segments with free endpoints (bench/cells/README.md, seed " << seed
     << ", reach 1) that collide by dense static sampling (" << samples << " uniform samples of t, plain overlap, "
     << "`StaticCheck`); the first contact t* is bisected with static checks to " << tol
     << " in t (q(t) = q_a + t (q_b - q_a), the checkers' interpolation). Short: q_a -> q(t* - d), free but grazing. "
     << "Past: q_a -> q(t* + d), colliding (it contains q(t*), whose static collision is re-checked on the new "
        "segment). "
     << "Checkers at epsilon 0, no cache, free prefix off, time budget " << args["budget"]
     << " s of wall time per segment (undecided when it runs out: never called free). Times are the thread's CPU "
        "time (the machine is shared with other jobs; wall time, in the CSV, mostly measures their load). "
     << (default_is_refined ? "The default method is refined, so the refined rows are the default's. " : "")
     << "static = one static check (all candidate pairs, at free endpoints), measured in the same run: the ratio "
        "baseline.\n\n"
     << "Target (issue 9): the default <= 10 ms per short segment on the robot cells with thin obstacles, and 0 past "
        "segments called free.\n\n";

  size_t total_past_free = 0;
  const double t_start = bench::Seconds();
  for (const std::string& name : names) {
    const double t_cell = bench::Seconds();
    const bench::cells::Cell cell = bench::cells::MakeCell(name, models, seed);
    auto scene = std::make_shared<const CompiledScene>(CompileScene(cell.scene));
    DynamicChecker checker(scene);
    CheckerWorkspace ws;

    // Colliding segments and their first contacts.
    bench::cells::SegmentOptions so;
    so.seed = seed;
    std::vector<Case> cases;
    size_t tried = 0, found = 0, batch = 4 * n;
    std::vector<Config> free_qs;
    while (found < n && tried < 40 * n) {
      const auto segs = bench::cells::MakeSegments(*scene, batch, so);  // same seed: a prefix of a longer list
      for (; tried < segs.size() && found < n; ++tried) {
        const auto& [q_a, q_b] = segs[tried];
        free_qs.push_back(q_a);
        double lo, hi;
        if (!FirstContact(*scene, q_a, q_b, samples, tol, &lo, &hi)) continue;
        ++found;
        for (double d : ds) {
          if (lo - d > 0) cases.push_back({tried, d, hi, false, q_a, At(q_a, q_b, lo - d)});
          cases.push_back({tried, d, hi, true, q_a, At(q_a, q_b, hi + d)});
        }
      }
      batch *= 2;
    }
    // The truth of each past segment, on its own parametrisation: q(hi) collides and the
    // configurations just after it go deeper; a static check at s = t / (hi + d) on the new
    // segment for t a little past hi confirms that the segment collides.
    size_t past_unconfirmed = 0;
    for (const Case& c : cases)
      if (c.past) {
        bool hit = false;
        for (double f : {1e-3, 1e-2, 0.1, 0.5, 1.0})
          hit = hit || Collides(*scene, At(c.q_a, c.q_b, (c.hi + f * c.d) / (c.hi + c.d)));
        past_unconfirmed += !hit;
      }
    // Baseline: one static check at free configurations (every candidate pair tested).
    double static_ms = 0;
    {
      const size_t reps = std::max<size_t>(200, free_qs.size());
      const double t0 = bench::CpuSeconds();
      for (size_t i = 0; i < reps; ++i) (void)Collides(*scene, free_qs[i % free_qs.size()]);
      static_ms = 1e3 * (bench::CpuSeconds() - t0) / reps;
    }
    std::fprintf(stderr, "[%5.0f s] %s: %zu dof, %zu pairs, %zu colliding of %zu segments, static %.4f ms\n",
                 bench::Seconds() - t_start, name.c_str(), scene->dof(), scene->pairs_for(0.0).size(), found, tried,
                 static_ms);

    md << "## " << name << "\n\n"
       << cell.description << ". " << scene->dof() << " dof, " << scene->pairs_for(0.0).size() << " candidate pairs; " << found
       << " colliding among the first " << tried << " segments; one static check " << Fmt("%.4f", static_ms) << " ms.";
    if (past_unconfirmed) md << " " << past_unconfirmed << " past segments whose collision the re-check missed.";
    md << "\n\n| method | side | d | ms mean | median | p90 | max | median / static | free | colliding | undecided |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Method& m : methods) {
      for (const bool past : {false, true})
        for (double d : ds) {
          std::vector<double> ms;
          size_t fr = 0, co = 0, un = 0, confirmed = 0, past_free = 0;
          double wall = 0;  // total wall ms (the budget is wall time)
          for (const Case& c : cases) {
            if (c.past != past || c.d != d) continue;
            const double w0 = bench::Seconds(), t0 = bench::CpuSeconds();
            const CheckResult r = checker.CheckSegment(c.q_a, c.q_b, m.o, ws);
            const double t = 1e3 * (bench::CpuSeconds() - t0);
            wall += 1e3 * (bench::Seconds() - w0);
            ms.push_back(t);
            fr += r.verdict == Verdict::kFree;
            co += r.verdict == Verdict::kColliding;
            un += r.verdict != Verdict::kFree && r.verdict != Verdict::kColliding;
            // A short segment called colliding: an earlier contact the sampling stepped over
            // when a static check confirms the witness (not a fault of the checker).
            if (!past && r.verdict == Verdict::kColliding && Collides(*scene, r.witness->q)) ++confirmed;
            if (past && r.verdict == Verdict::kFree) {
              ++past_free;
              std::fprintf(stderr,
                           "SOUNDNESS: %s called a past-contact segment free: cell %s seed %lu segment %zu d %g\n",
                           m.name.c_str(), name.c_str(), (unsigned long)seed, c.segment, d);
              repro << "cell " << name << " seed " << seed << " segment " << c.segment << " d " << d << " method "
                    << m.name << " epsilon 0\nq_a " << Vec(c.q_a) << "\nq_b " << Vec(c.q_b) << "\n";
            }
          }
          total_past_free += past_free;
          double mean = 0;
          for (double x : ms) mean += x / ms.size();
          const double med = Quantile(ms, 0.5), p90 = Quantile(ms, 0.9),
                       mx = ms.empty() ? 0 : *std::max_element(ms.begin(), ms.end());
          const char* side = past ? "past" : "short";
          md << "| " << label(m) << " | " << side << " | " << Fmt("%g", d) << " | " << Fmt("%.3f", mean) << " | "
             << Fmt("%.3f", med) << " | " << Fmt("%.3f", p90) << " | " << Fmt("%.3f", mx) << " | "
             << Fmt("%.0f", med / static_ms) << " | " << fr << " | " << co;
          if (confirmed) md << " (" << confirmed << " earlier contact)";
          md << " | " << un << " |\n";
          csv << name << "," << m.name << "," << side << "," << d << "," << ms.size() << "," << Fmt("%.6f", mean) << ","
              << Fmt("%.6f", med) << "," << Fmt("%.6f", p90) << "," << Fmt("%.6f", mx) << "," << fr << "," << co << ","
              << un << "," << Fmt("%.6f", static_ms) << "," << Fmt("%.2f", med / static_ms) << "," << past_free << ","
              << confirmed << "," << Fmt("%.6f", ms.empty() ? 0 : wall / ms.size()) << "\n";
          if (!past)
            summary << "| " << name << " | " << label(m) << " | " << Fmt("%g", d) << " | " << Fmt("%.3f", mean) << " | "
                    << Fmt("%.3f", med) << " | " << Fmt("%.3f", p90) << " | " << Fmt("%.3f", mx) << " | " << fr << "/"
                    << co << "/" << un << " |\n";
          std::fprintf(
              stderr,
              "  %-20s %-5s d=%-6g mean %9.3f median %9.3f ms  p90 %9.3f  max %9.3f  free %zu coll %zu und %zu\n",
              label(m).c_str(), side, d, mean, med, p90, mx, fr, co, un);
        }
    }
    md << "\n";
    std::fprintf(stderr, "  cell done in %.0f s\n", bench::Seconds() - t_cell);
  }
  std::ostringstream head;
  head
      << "## Summary: short segments (free, grazing)\n\nms per segment; verdicts free/colliding/undecided. "
         "Past-contact "
         "segments called free, over all cells and methods: **"
      << total_past_free
      << "**.\n\n| cell | method | d | mean | median | p90 | max | free/coll/und |\n|---|---|---|---|---|---|---|---|\n"
      << summary.str() << "\n";
  const std::string text = md.str();
  const size_t cut = text.find("## ");
  bench::Write("grazing.md", text.substr(0, cut) + head.str() + text.substr(cut));
  bench::Write("grazing.csv", csv.str());
  const std::string cmd = std::string("/usr/bin/python3 ") + ADCC_BENCH_SOURCE_DIR + "/plot_grazing.py " +
                          bench::ResultsDir() + "/grazing.csv " + bench::ResultsDir() + "/grazing.png";
  if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "plot failed: %s\n", cmd.c_str());
  std::fprintf(stderr, "total %.0f s\n", bench::Seconds() - t_start);
  if (total_past_free) {
    bench::Write("grazing_soundness.txt", repro.str());
    return 1;
  }
  return 0;
}

// Bad input (an unknown cell, a missing model) ends with the error, naming what was wrong.
int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "adcc_bench_grazing: %s\n", e.what());
    return 2;
  }
}
