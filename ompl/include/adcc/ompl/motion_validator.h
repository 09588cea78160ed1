// adcc as OMPL's motion validator: checkMotion(s1, s2) is true iff adcc certifies the straight
// motion free (Theorem 1: no sampling resolution to choose, no missed thin obstacle), through
// the planner seam, so the same validator runs in process (LocalCheckers) or against adccd
// (a RemotePathChecker factory). Safe to call from several planner threads: each thread has
// its own PathChecker (and so its own workspace).
//
//   si->setMotionValidator(std::make_shared<adcc::ompl::MotionValidator>(si, adcc::ompl::LocalCheckers(scene)));
//
// checkMotion(s1, s2, lastValid) reports the certified-free prefix (CheckResult::free_prefix:
// every state before it is certified free at clearance epsilon + mu, unlike the last sampled
// state of DiscreteMotionValidator) as OMPL's interpolated state and its fraction. Undecided
// (budget) and invalid results are not free. A state that is not finite or lies outside the
// space's bounds makes the motion invalid with lastValid = (s1, 0).
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>

#include "adcc/checker/check_types.h"
#include "adcc/ompl/state_space.h"  // MakeStateSpace, ToConfig, CopyToState
#include "adcc/ompl/thread_checkers.h"

namespace adcc::ompl {

/// The validator's defaults: the core's (refined, epsilon 1e-3, mu 0), no partial-queue cache
/// (a planner checks each edge once) and a 2 s budget per motion (an undecided motion is not
/// free: the planner moves on instead of stalling).
CheckOptions MotionValidatorDefaults();

class MotionValidator : public ::ompl::base::MotionValidator {
 public:
  MotionValidator(const ::ompl::base::SpaceInformationPtr& si, PathCheckerFactory checkers,
                  CheckOptions options = MotionValidatorDefaults());

  bool checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2) const override;
  bool checkMotion(const ::ompl::base::State* s1, const ::ompl::base::State* s2,
                   std::pair<::ompl::base::State*, double>& lastValid) const override;

  const CheckOptions& options() const { return options_; }
  /// adcc's work over every motion checked so far (all threads).
  CheckStats work() const;
  /// Motions that came back undecided (budget) or invalid (hostile states), counted as invalid.
  uint64_t undecided() const { return undecided_.load(); }

 private:
  /// The check of one motion (free_prefix as asked), after the state checks.
  CheckResult Check(const ::ompl::base::State* s1, const ::ompl::base::State* s2, bool free_prefix) const;
  void Count(bool valid, const CheckResult& r) const;

  ThreadCheckers checkers_;
  CheckOptions options_;
  mutable std::mutex mutex_;  // the base class's valid_ / invalid_ counters and work_
  mutable CheckStats work_;
  mutable std::atomic<uint64_t> undecided_{0};
};

}  // namespace adcc::ompl
