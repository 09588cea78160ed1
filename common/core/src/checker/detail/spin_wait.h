// A thread out of work looks for more for a moment before it sleeps: waking a thread asleep on
// a condition variable took ~80 us on the 2-core benchmark machines (bench/results/
// pool_split.md), as long as a split piece of a segment or a short job's next item takes. Used
// by CheckerPool's workers and CheckSegmentOnThreads' threads; the caller then takes its lock
// and checks its predicate as before, so no wake-up is lost either way.
#pragma once

#include <chrono>
#include <thread>

namespace adcc::internal {

/// Returns when `ready()` or after `spin` (<= 0: at once). `ready` reads atomics only.
template <typename Ready>
void SpinWait(std::chrono::nanoseconds spin, Ready ready) {
  if (spin.count() <= 0) return;
  const auto until = std::chrono::steady_clock::now() + spin;
  for (unsigned k = 1;; ++k) {
    if (ready()) return;
    if (k % 64 == 0 && std::chrono::steady_clock::now() > until) return;
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();  // the spin-wait hint: yields the core's pipeline to its sibling
#else
    std::this_thread::yield();
#endif
  }
}

}  // namespace adcc::internal
