// Tables VIII-X: the bad cases of Fig. 14. Joint 1 turns a full 2 pi while the end-effector
// grazes a floor (VIII), the top of a box (IX) or of a narrower box (X) at a constant
// clearance, over a grid of (epsilon, clearance). BV / triangle pairs tested, for all links and
// for the end-effector alone (a second scene where only the end-effector's pairs with the
// obstacle are candidates). Shows where adaptive bisection's work concentrates.
//
//   build/bench/adcc_bench_tables8_10 [--max_bv 50000000]
// writes bench/results/tables8_10.{csv,md}.
#include <cmath>
#include <sstream>

#include "support/checker_bench.h"

namespace {
using namespace adcc;

struct Cell {
  uint64_t bv = 0, tri = 0;
  Verdict verdict = Verdict::kFree;
  double ms = 0;
};

Cell RunCase(const SceneDescription& d, double epsilon, uint64_t max_bv) {
  auto scene = std::make_shared<const CompiledScene>(CompileScene(d));
  DynamicChecker checker(scene);
  CheckerWorkspace ws;
  Config q_a = Fig14StartConfiguration(), q_b = q_a;
  q_a[0] = -M_PI;  // the full turn of joint 1, within its limits
  q_b[0] = M_PI;
  CheckOptions o;
  o.epsilon = epsilon;
  o.max_bv_tests = max_bv;
  o.max_seconds = 0;
  o.use_cache = false;
  o.free_prefix = false;
  const CheckResult r = checker.CheckSegment(q_a, q_b, o, ws);
  return {r.stats.bv_tests, r.stats.tri_tests, r.verdict, r.stats.time_ns / 1e6};
}

// Only the end-effector (link_6) against the obstacles: every other robot link is disabled
// against everything.
SceneDescription EndEffectorOnly(SceneDescription d) {
  const auto& robot = d.robots[0].robot;
  std::vector<std::string> others;
  for (const auto& l : robot.links)
    if (l.name != "link_6" && !l.collision.empty()) others.push_back(l.name);
  for (const auto& o : others) {
    for (const auto& ob : d.obstacles) d.disabled_pairs.emplace_back(o, ob.name);
    for (const auto& l : robot.links)
      if (l.name != o && !l.collision.empty() && o < l.name) d.disabled_pairs.emplace_back(o, l.name);
  }
  for (const auto& l : robot.links)
    if (l.name != "link_6" && !l.collision.empty()) d.disabled_pairs.emplace_back("link_6", l.name);
  return d;
}

std::string Fmt(const Cell& c) {
  char b[96];
  if (c.bv >= 1000000)
    std::snprintf(b, sizeof b, "%.3ge6 / %llu", c.bv / 1e6, static_cast<unsigned long long>(c.tri));
  else
    std::snprintf(b, sizeof b, "%llu / %llu", static_cast<unsigned long long>(c.bv), static_cast<unsigned long long>(c.tri));
  std::string s = b;
  if (c.verdict != Verdict::kFree) s += std::string(" (") + VerdictName(c.verdict) + ")";
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  auto args = bench::Args(argc, argv, {{"max_bv", "50000000"}}, "[--max_bv N]");
  const uint64_t max_bv = std::stoull(args["max_bv"]);
  // (epsilon, clearance). The paper keeps the clearance "just above epsilon": here 1.05 x the
  // listed value (at exactly epsilon the conservative checker reports a contact at q_a). Its
  // second block is read as epsilon = 1e-4 with the clearance falling from 0.1, the only
  // reading under which its figures grow monotonically (PAPER_TABLES.md leaves it open).
  const std::vector<std::pair<double, double>> grid = {{0.1, 0.1},    {0.01, 0.01},   {0.001, 0.001}, {0.0001, 0.0001},
                                                       {0.0001, 0.1}, {0.0001, 0.01}, {0.0001, 0.001}};
  const char* paper[][6] = {
      {"11,232 / 0", "8,789 / 0", "1,421 / 105", "1,397 / 105", "653 / 5", "634 / 5"},
      {"62,866 / 0", "62,727 / 0", "5,664 / 101", "5,646 / 101", "3,059 / 51", "3,045 / 51"},
      {"990,766 / 0", "990,595 / 0", "73,018 / 122", "72,998 / 122", "27,685 / 87", "27,671 / 87"},
      {"7.91e6 / 0", "7.91e6 / 0", "578,220 / 3,358", "578,200 / 3,358", "202,870 / 2,153", "202,856 / 2,153"},
      {"258 / 0", "127 / 0", "33 / 0", "17 / 0", "27 / 0", "15 / 0"},
      {"753,939 / 0", "753,800 / 0", "23,801 / 0", "23,783 / 0", "315 / 0", "301 / 0"},
      {"1.12e6 / 0", "1.12e6 / 0", "67,165 / 0", "67,145 / 0", "15,426 / 0", "15,412 / 0"}};
  std::ostringstream md, csv;
  md << "# Tables VIII-X: the bad cases of Fig. 14 (joint 1 turns 2 pi at constant clearance)\n\nMachine: "
     << bench::CpuName() << ". Command: `build/bench/adcc_bench_tables8_10`. BV / triangle pairs tested by "
     << "ADAPTIVE-BISECTION for all links and for the end-effector alone; budget " << max_bv
     << " BV tests (undecided beyond). Paper's figures in italics (its 1 GHz PIII, PQP).\n"
     << "The clearance is 1.05 x the listed value (\"just above epsilon\"); the second block is read as "
        "epsilon = 1e-4 with a falling clearance (the paper's column labels are garbled).\n\n"
     << "| eps | clearance | VIII all | VIII e-e | IX all | IX e-e | X all | X e-e |\n|---|---|---|---|---|---|---|---|\n";
  csv << "epsilon,clearance,variant,scope,bv,tri,verdict,ms\n";
  for (size_t g = 0; g < grid.size(); ++g) {
    const auto [eps, clearance] = grid[g];
    char head[64];
    std::snprintf(head, sizeof head, "| %g | %g |", eps, clearance);
    md << head;
    for (const char* variant : {"floor", "box", "narrow_box"}) {
      const SceneDescription d = MakeFig14Scene(variant, 1.05 * clearance);
      const Cell all = RunCase(d, eps, max_bv);
      const Cell ee = RunCase(EndEffectorOnly(d), eps, max_bv);
      md << " " << Fmt(all) << " | " << Fmt(ee) << " |";
      for (const auto& [scope, c] : {std::pair{"all", all}, std::pair{"end_effector", ee}})
        csv << eps << "," << clearance << "," << variant << "," << scope << "," << c.bv << "," << c.tri << ","
            << VerdictName(c.verdict) << "," << c.ms << "\n";
      std::fprintf(stderr, "  eps %g clearance %g %s: %s | %s\n", eps, clearance, variant, Fmt(all).c_str(),
                   Fmt(ee).c_str());
    }
    md << "\n| *paper* | |";
    for (int k = 0; k < 6; ++k) md << " *" << paper[g][k] << "* |";
    md << "\n";
  }
  bench::Write("tables8_10.md", md.str());
  bench::Write("tables8_10.csv", csv.str());
  std::printf("%s", md.str().c_str());
  return 0;
}
