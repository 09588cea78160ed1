#include "adcc/ompl/thread_checkers.h"

#include "adcc/base/errors.h"

namespace adcc::ompl {

PathCheckerFactory LocalCheckers(std::shared_ptr<const CompiledScene> scene, std::shared_ptr<QueueCache> cache) {
  if (!scene) throw InputError("<ompl>", "scene", "LocalCheckers needs a compiled scene");
  return [scene = std::move(scene), cache = std::move(cache)]() -> std::unique_ptr<PathChecker> {
    return std::make_unique<LocalPathChecker>(scene, LocalPathCheckerOptions{.cache = cache});
  };
}

ThreadCheckers::ThreadCheckers(PathCheckerFactory factory) : factory_(std::move(factory)) {
  if (!factory_) throw InputError("<ompl>", "checkers", "a PathChecker factory is required");
}

PathChecker& ThreadCheckers::Get() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::unique_ptr<PathChecker>& c = checkers_[std::this_thread::get_id()];
  if (!c) {
    c = factory_();
    if (!c) throw InputError("<ompl>", "checkers", "the PathChecker factory returned null");
    if (!space_) space_ = std::make_unique<PlanningSpace>(c->space());
  }
  return *c;
}

const PlanningSpace& ThreadCheckers::space() const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (space_) return *space_;
  }
  Get();
  return *space_;
}

void ThreadCheckers::Reset() {
  std::lock_guard<std::mutex> lock(mutex_);
  checkers_.clear();
}

}  // namespace adcc::ompl
