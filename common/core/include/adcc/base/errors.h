// Error types. Bad input from users (files, configurations, requests) throws one of these,
// always naming the file and the element or index at fault; broken internal invariants abort
// (ADCC_DEMAND). Inner loops throw nothing.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "adcc/base/utf8.h"

namespace adcc {

/// Base of every error caused by user input. `source()` is the file (or "<config>",
/// "<request>", "builtin:NAME"), `element()` the XML element, YAML field or index. All three
/// parts are made valid UTF-8 without NUL (invalid bytes and NULs become U+FFFD): they often
/// quote the input file, they end up in JSON replies, and what() is a C string, which a NUL
/// would cut short (a bundle whose source label began with one gave an empty message).
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& source, const std::string& element, const std::string& message)
      : InputError(ValidUtf8WithoutNul(source), ValidUtf8WithoutNul(element), ValidUtf8WithoutNul(message),
                   Valid{}) {}
  const std::string& source() const noexcept { return source_; }
  const std::string& element() const noexcept { return element_; }

 private:
  struct Valid {};
  InputError(std::string source, std::string element, const std::string& message, Valid)
      : std::runtime_error(Compose(source, element, message)),
        source_(std::move(source)),
        element_(std::move(element)) {}
  static std::string Compose(const std::string& source, const std::string& element,
                             const std::string& message) {
    std::string s = source;
    if (!element.empty()) s += (s.empty() ? "" : ": ") + element;
    return s.empty() ? message : s + ": " + message;
  }
  std::string source_, element_;
};

/// A robot description (URDF/SRDF) that cannot be used.
class RobotModelError : public InputError {
  using InputError::InputError;
};
/// A mesh file that is missing, unreadable or has no triangles.
class MeshError : public InputError {
  using InputError::InputError;
};
/// A scene file that is malformed.
class SceneFileError : public InputError {
  using InputError::InputError;
};
/// A configuration of the wrong length, with a non-finite value or outside joint limits.
class ConfigurationError : public InputError {
  using InputError::InputError;
};
/// A compiled scene blob that is truncated, of another version or corrupt.
class BlobError : public InputError {
  using InputError::InputError;
};

}  // namespace adcc

/// Broken invariant: print and abort, in every build type.
#define ADCC_DEMAND(cond)                                                                  \
  do {                                                                                     \
    if (!(cond)) {                                                                         \
      std::fprintf(stderr, "adcc: invariant failed at %s:%d: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                        \
    }                                                                                      \
  } while (0)

/// Expensive internal check, debug builds only.
#ifndef NDEBUG
#define ADCC_ASSERT(cond) ADCC_DEMAND(cond)
#else
#define ADCC_ASSERT(cond) ((void)0)
#endif
