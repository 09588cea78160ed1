#include "adcc/ompl/motion_validator.h"

#include <algorithm>
#include <ompl/base/StateSpace.h>

#include "adcc/ompl/state_space.h"

namespace adcc::ompl {

namespace ob = ::ompl::base;

CheckOptions MotionValidatorDefaults() {
  CheckOptions o;
  o.use_cache = false;
  o.max_seconds = 2;
  return o;
}

MotionValidator::MotionValidator(const ob::SpaceInformationPtr& si, PathCheckerFactory checkers, CheckOptions options)
    : ob::MotionValidator(si), checkers_(std::move(checkers)), options_(options) {}

CheckResult MotionValidator::Check(const ob::State* s1, const ob::State* s2, bool free_prefix) const {
  CheckResult r;
  r.verdict = Verdict::kInvalid;
  r.error = ErrorCode::kInvalidArgument;
  r.free_prefix = 0;
  if (s1 == nullptr || s2 == nullptr) {
    r.message = "null state";
    return r;
  }
  PathChecker& checker = checkers_.Get();
  const size_t n = checker.space().dof();
  Config q_a = ToConfig(s1, n), q_b = ToConfig(s2, n);
  for (const Config* q : {&q_a, &q_b}) {
    r.message = StateProblem(checker.space(), *q);
    if (!r.message.empty()) return r;
  }
  CheckOptions o = options_;
  o.free_prefix = free_prefix;
  return checker.CheckPath({std::move(q_a), std::move(q_b)}, o);
}

void MotionValidator::Count(bool valid, const CheckResult& r) const {
  if (r.verdict == Verdict::kUndecided || r.verdict == Verdict::kInvalid) undecided_.fetch_add(1);
  std::lock_guard<std::mutex> lock(mutex_);
  (valid ? valid_ : invalid_)++;
  work_ += r.stats;
}

CheckStats MotionValidator::work() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return work_;
}

bool MotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const CheckResult r = Check(s1, s2, false);
  const bool free = r.verdict == Verdict::kFree;
  Count(free, r);
  return free;
}

bool MotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                  std::pair<ob::State*, double>& lastValid) const {
  const CheckResult r = Check(s1, s2, true);
  const bool free = r.verdict == Verdict::kFree;
  if (!free) {
    // free_prefix is in segment units, [0, 1] for one segment; 0 for undecided or invalid.
    const double f = std::clamp(r.verdict == Verdict::kColliding ? r.free_prefix : 0.0, 0.0, 1.0);
    lastValid.second = f;
    if (lastValid.first != nullptr && s1 != nullptr && s2 != nullptr) {
      // OMPL's interpolation of a RealVectorStateSpace is adcc's q_a + t (q_b - q_a).
      if (f <= 0)
        si_->copyState(lastValid.first, s1);
      else
        si_->getStateSpace()->interpolate(s1, s2, f, lastValid.first);
    }
  }
  Count(free, r);
  return free;
}

}  // namespace adcc::ompl
