#include "adcc/scene/file_source.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace adcc {

namespace fs = std::filesystem;

std::string NormalizePath(const std::string& path) {
  if (path.empty()) return "";
  std::string s = fs::path(path).lexically_normal().generic_string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

std::string FileSource::Absolute(const std::string& path) const { return NormalizePath(path); }

std::optional<std::string> DiskFileSource::Read(const std::string& path) const {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return std::nullopt;
  std::string bytes = std::move(ss).str();
  if (record_) {
    const std::string key = Absolute(path);
    std::lock_guard<std::mutex> lock(mutex_);
    const auto [it, inserted] = index_.emplace(key, recorded_.size());
    if (inserted) recorded_.emplace_back(key, bytes);
  }
  return bytes;
}

bool DiskFileSource::Exists(const std::string& path) const {
  std::error_code ec;
  return !path.empty() && fs::is_regular_file(path, ec);
}

std::string DiskFileSource::Absolute(const std::string& path) const {
  std::error_code ec;
  const fs::path p = fs::absolute(path.empty() ? "." : path, ec);
  return NormalizePath(ec ? path : p.string());
}

std::vector<std::pair<std::string, std::string>> DiskFileSource::Recorded() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return recorded_;
}

namespace {

// A normalised path inside the root, or "" when there is none.
std::string InsideRoot(const std::string& path) {
  std::string p = NormalizePath(path);
  if (p.empty() || p == "." || p.front() == '/' || p == ".." || p.rfind("../", 0) == 0) return "";
  if (p.rfind("./", 0) == 0) p = p.substr(2);
  return p;
}

}  // namespace

bool MemoryFileSource::Add(const std::string& path, std::string bytes) {
  const std::string key = InsideRoot(path);
  if (key.empty()) return false;
  files_[key] = std::move(bytes);
  return true;
}

const std::string* MemoryFileSource::Find(const std::string& path) const {
  const std::string key = InsideRoot(path);
  if (key.empty()) return nullptr;
  const auto it = files_.find(key);
  return it == files_.end() ? nullptr : &it->second;
}

std::optional<std::string> MemoryFileSource::Read(const std::string& path) const {
  const std::string* bytes = Find(path);
  if (bytes == nullptr) return std::nullopt;
  return *bytes;
}

bool MemoryFileSource::Exists(const std::string& path) const { return Find(path) != nullptr; }

}  // namespace adcc
