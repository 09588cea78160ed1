// UTF-8 at the root: every string taken from a file (names, messages quoting file content) is
// made valid UTF-8 where it enters, so JSON writers and DDS strings downstream never see
// invalid bytes (nlohmann::json throws type_error.316 on them).
#pragma once

#include <string>
#include <string_view>

namespace adcc {

/// True when `text` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing
/// above U+10FFFF).
bool IsValidUtf8(std::string_view text) noexcept;

/// `text` with every maximal invalid subsequence replaced by U+FFFD (the W3C/Unicode
/// "substitution of maximal subparts" practice); valid input comes back unchanged, so a Latin-1
/// name stays recognisable and distinct bytes stay distinct where they can.
std::string ValidUtf8(std::string_view text);

/// ValidUtf8(text) with every NUL replaced by U+FFFD too: for text read through a `const char*`
/// (an exception's what(), a DDS string), which a NUL would silently cut short.
std::string ValidUtf8WithoutNul(std::string_view text);

/// The longest prefix of `text` of at most `max_bytes` bytes that does not cut a UTF-8
/// sequence in half (it backs up over continuation bytes): for text cut to a fixed size.
std::string_view Utf8Prefix(std::string_view text, size_t max_bytes) noexcept;

}  // namespace adcc
