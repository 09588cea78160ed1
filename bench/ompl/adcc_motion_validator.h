// adcc as an OMPL motion validator: a planner that takes it gets certified-free motions
// instead of sampled ones. Header-only so that it costs adcc no OMPL dependency; for real it
// belongs in an optional `adcc_ompl` library (include/adcc/ompl/motion_validator.h) built only
// when find_package(ompl) succeeds, next to the daemon client for remote checking.
//
//   auto mv = std::make_shared<adcc::ompl_bridge::AdccMotionValidator>(si, checker, options);
//   si->setMotionValidator(mv);
//
// The state space must be a RealVectorStateSpace whose dimensions are the compiled scene's
// configuration, in its order (CompiledScene::dof_name).
#pragma once

#include <memory>
#include <mutex>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "adcc/checker/dynamic_checker.h"

namespace adcc::ompl_bridge {

class AdccMotionValidator : public ompl::base::MotionValidator {
 public:
  AdccMotionValidator(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const DynamicChecker> checker,
                      CheckOptions options = {})
      : ompl::base::MotionValidator(si), checker_(std::move(checker)), options_(options) {}

  /// True iff adcc certifies the straight motion s1 -> s2 free (undecided counts as not free).
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    Load(s1, q_a_);
    Load(s2, q_b_);
    const bool free = checker_->CheckMotion(q_a_, q_b_, options_, ws_);
    (free ? valid_ : invalid_)++;
    return free;
  }

  /// Same; when not free, lastValid receives the end of adcc's certified-free prefix
  /// (CheckResult::free_prefix: every state before it is certified free, unlike the last
  /// sampled state of DiscreteMotionValidator) and its fraction of the way.
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& lastValid) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    Load(s1, q_a_);
    Load(s2, q_b_);
    CheckOptions o = options_;
    o.free_prefix = true;
    double fraction = 1.0;
    const bool free = checker_->CheckMotion(q_a_, q_b_, o, ws_, last_, fraction);
    if (!free) {
      lastValid.second = fraction;
      if (lastValid.first != nullptr) {
        auto* v = lastValid.first->as<ompl::base::RealVectorStateSpace::StateType>()->values;
        for (Eigen::Index i = 0; i < last_.size(); ++i) v[i] = last_[i];
      }
    }
    (free ? valid_ : invalid_)++;
    return free;
  }

 private:
  static void Load(const ompl::base::State* s, Config& q) {
    const auto* v = s->as<ompl::base::RealVectorStateSpace::StateType>()->values;
    q = Eigen::Map<const Config>(v, q.size());
  }

  std::shared_ptr<const DynamicChecker> checker_;
  CheckOptions options_;
  // One workspace, guarded: OMPL may call from several threads (parallel planners).
  mutable std::mutex mutex_;
  mutable CheckerWorkspace ws_;
  mutable Config q_a_ = Config(static_cast<Eigen::Index>(checker_->scene().dof()));
  mutable Config q_b_ = Config(static_cast<Eigen::Index>(checker_->scene().dof()));
  mutable Config last_;
};

}  // namespace adcc::ompl_bridge
