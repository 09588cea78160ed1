// Checks one motion of the builtin demo scene through the installed package.
#include <cstdio>
#include <memory>

#include "adcc/checker/dynamic_checker.h"
#include "adcc/core/types.h"  // a pre-0.2 path: forwards to adcc/base/types.h
#include "adcc/scene/builtin_scenes.h"
#include "adcc/scene/scene_compiler.h"

int main() {
  auto scene = std::make_shared<const adcc::CompiledScene>(adcc::CompileScene(adcc::MakeBuiltinScene("demo")));
  adcc::DynamicChecker checker(scene);
  adcc::CheckerWorkspace ws;
  adcc::Config q_a = adcc::Config::Zero(scene->dof()), q_b = q_a;
  q_b[0] = 0.5;
  const adcc::CheckResult r = checker.CheckSegment(q_a, q_b, adcc::CheckOptions{}, ws);
  std::printf("%s\n", adcc::VerdictName(r.verdict));
  return r.verdict == adcc::Verdict::kFree ? 0 : 1;
}
