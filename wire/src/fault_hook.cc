#include "adcc/wire/fault_hook.h"

#include <atomic>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>

namespace adcc::wire {
namespace {

struct Faults {
  std::mutex mutex;
  std::map<std::string, long> at;      ///< point -> the pass that throws
  std::map<std::string, long> passes;  ///< point -> passes so far
  bool armed = false;
  Faults() {
    const char* spec = std::getenv("ADCC_TEST_FAULTS");
    if (spec == nullptr || *spec == '\0') return;
    const std::string s = spec;
    size_t start = 0;
    while (start < s.size()) {
      size_t end = s.find(',', start);
      if (end == std::string::npos) end = s.size();
      const std::string item = s.substr(start, end - start);
      const size_t colon = item.find(':');
      const std::string name = item.substr(0, colon);
      const long n = colon == std::string::npos ? 1 : std::strtol(item.c_str() + colon + 1, nullptr, 10);
      if (!name.empty() && n > 0) at[name] = n;
      start = end + 1;
    }
    armed = !at.empty();
  }
};

Faults& Get() {
  static Faults f;
  return f;
}

}  // namespace

bool FaultsArmed() { return Get().armed; }

void FaultPoint(const char* point) {
  Faults& f = Get();
  if (!f.armed) return;
  std::lock_guard<std::mutex> lock(f.mutex);
  auto it = f.at.find(point);
  if (it == f.at.end()) return;
  if (++f.passes[point] == it->second) throw FaultInjected(std::string("injected fault at ") + point);
}

}  // namespace adcc::wire
