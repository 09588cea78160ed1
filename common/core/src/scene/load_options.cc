#include "adcc/scene/load_options.h"

#include <cstdlib>
#include <filesystem>
#include <sstream>

namespace adcc {

std::string ModelsDirFromEnvironment(const std::string& fallback) {
  // The environment wins so tests and users can point elsewhere (or at nothing).
  const char* env = std::getenv("ADCC_SHARED_MODELS");
  const std::string dir = env != nullptr && *env != '\0' ? std::string(env) : fallback;
  std::error_code ec;
  return !dir.empty() && std::filesystem::is_directory(dir, ec) ? dir : "";
}

std::vector<std::string> PackagePathsFromEnvironment() {
  std::vector<std::string> out;
  if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
    std::stringstream ss(env);
    std::string entry;
    while (std::getline(ss, entry, ':'))
      if (!entry.empty()) out.push_back(entry);
  }
  return out;
}

}  // namespace adcc
