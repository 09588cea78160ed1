// The MotionBenchMaker Panda set (../shared/datasets/mbm/panda, its SOURCE.md): the robot's
// URDF + SRDF and the problems, unpacked into a temporary folder for the run (removed with it).
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace adcc::bench {

class MbmSet {
 public:
  /// Unpacks the problems; nullopt (with a line on stderr) when the set is absent or unreadable.
  static std::optional<MbmSet> Unpack() {
    namespace fs = std::filesystem;
    const fs::path panda = fs::path(ADCC_SHARED_DIR) / "datasets" / "mbm" / "panda";
    if (!fs::exists(panda / "problems.tar.bz2")) {
      std::fprintf(stderr, "no MotionBenchMaker set at %s: nothing to do\n", panda.c_str());
      return std::nullopt;
    }
    MbmSet set;
    set.panda_ = panda;
    set.tmp_ = fs::temp_directory_path() / ("adcc_mbm." + std::to_string(getpid()));
    fs::create_directories(set.tmp_);
    if (std::system(("tar xjf " + (panda / "problems.tar.bz2").string() + " -C " + set.tmp_.string()).c_str()) != 0) {
      std::fprintf(stderr, "cannot unpack %s\n", (panda / "problems.tar.bz2").c_str());
      return std::nullopt;
    }
    return set;
  }
  MbmSet(MbmSet&& o) noexcept : panda_(std::move(o.panda_)), tmp_(std::move(o.tmp_)) { o.tmp_.clear(); }
  MbmSet(const MbmSet&) = delete;
  ~MbmSet() {
    std::error_code ec;
    if (!tmp_.empty()) std::filesystem::remove_all(tmp_, ec);
  }

  static const std::vector<std::string>& Scenarios() {
    static const std::vector<std::string> all = {"bookshelf_small", "bookshelf_tall", "bookshelf_thin", "box",
                                                 "cage",            "table_pick",     "table_under_pick"};
    return all;
  }
  std::string urdf() const { return (panda_ / "panda.urdf").string(); }
  std::string srdf() const { return (panda_ / "panda.srdf").string(); }
  /// Problem k (1-based) of a scenario: its PlanningScene and MotionPlanRequest files.
  std::string scene(const std::string& scenario, int k) const { return File(scenario, "scene", k); }
  std::string request(const std::string& scenario, int k) const { return File(scenario, "request", k); }

 private:
  MbmSet() = default;
  std::string File(const std::string& scenario, const char* kind, int k) const {
    char name[32];
    std::snprintf(name, sizeof name, "%s%04d.yaml", kind, k);
    return (tmp_ / "problems" / (scenario + "_panda") / name).string();
  }
  std::filesystem::path panda_, tmp_;
};

}  // namespace adcc::bench
