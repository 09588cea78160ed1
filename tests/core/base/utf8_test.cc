// Text that enters from files: ValidUtf8 / IsValidUtf8 known answers, InputError sanitising its
// parts, and the shortest number form used in messages.
#include "adcc/base/utf8.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "adcc/base/errors.h"
#include "adcc/base/format.h"

namespace adcc {
namespace {

const std::string kFffd = "\xEF\xBF\xBD";

TEST(Utf8, ValidTextIsUnchanged) {
  for (const std::string& s : {std::string(""), std::string("ascii"), std::string("\xC3\xA9paule"),  // e-acute
                              std::string("\xE2\x82\xAC"),                                          // euro sign
                              std::string("\xF0\x9F\x98\x80"),                                      // U+1F600
                              std::string("nul\0inside", 10)}) {
    EXPECT_TRUE(IsValidUtf8(s)) << s;
    EXPECT_EQ(ValidUtf8(s), s);
  }
}

TEST(Utf8, InvalidSequencesBecomeReplacementCharacters) {
  // (input, expected): Latin-1 bytes, truncation, overlong forms, surrogates, > U+10FFFF,
  // stray continuation bytes; one U+FFFD per maximal subpart (Unicode 15, section 3.9).
  const std::pair<std::string, std::string> cases[] = {
      {"bras_\xE9", "bras_" + kFffd},
      {"\xE9paule", kFffd + "paule"},
      {"\xE2\x82", kFffd},  // truncated 3-byte sequence: one maximal subpart
      {"\xE2\x82x", kFffd + "x"},
      {"\xC0\xAF", kFffd + kFffd},                          // overlong '/'
      {"\xE0\x80\xAF", kFffd + kFffd + kFffd},              // overlong, second byte out of range
      {"\xED\xA0\x80", kFffd + kFffd + kFffd},              // UTF-16 surrogate
      {"\xF4\x90\x80\x80", kFffd + kFffd + kFffd + kFffd},  // above U+10FFFF
      {"\x80\xBF", kFffd + kFffd},
      {"\xFF", kFffd},
  };
  for (const auto& [in, want] : cases) {
    EXPECT_FALSE(IsValidUtf8(in)) << in;
    const std::string out = ValidUtf8(in);
    EXPECT_EQ(out, want) << in;
    EXPECT_TRUE(IsValidUtf8(out));
  }
}

TEST(Utf8, EveryByteStringComesOutValid) {
  // All two-byte strings: the output is always valid and valid inputs are kept.
  for (int a = 0; a < 256; ++a)
    for (int b = 0; b < 256; ++b) {
      const std::string s{static_cast<char>(a), static_cast<char>(b)};
      const std::string out = ValidUtf8(s);
      ASSERT_TRUE(IsValidUtf8(out)) << a << " " << b;
      if (IsValidUtf8(s)) {
        ASSERT_EQ(out, s);
      }
    }
}

TEST(Utf8, InputErrorHoldsValidUtf8) {
  const InputError e("file_\xE9.urdf", "link 'bras_\xE9'", "mesh 'mod\xE8le.stl' not found");
  EXPECT_TRUE(IsValidUtf8(e.what()));
  EXPECT_EQ(e.source(), "file_" + kFffd + ".urdf");
  EXPECT_EQ(e.element(), "link 'bras_" + kFffd + "'");
  EXPECT_EQ(std::string(e.what()),
            "file_" + kFffd + ".urdf: link 'bras_" + kFffd + "': mesh 'mod" + kFffd + "le.stl' not found");
  const MeshError derived("a\xFF", "", "b");
  EXPECT_TRUE(IsValidUtf8(derived.what()));
}

// what() is a C string: a NUL in any part would cut the message short, and one at the start
// left it empty (the bundle fuzz target, 2026-12-22: a bundle whose source label was
// "\0\x9b..."; regression seed tests/fuzz/corpus/bundle/nul-source-empty-message).
TEST(Utf8, InputErrorHasNoNulToCutItsMessageShort) {
  const InputError e(std::string("\0\x9bo_arm3", 8), std::string("na\0me", 5), std::string("bad\0", 4));
  EXPECT_EQ(std::string(e.what()), kFffd + kFffd + "o_arm3: na" + kFffd + "me: bad" + kFffd);
  EXPECT_EQ(std::strlen(e.what()), std::string(e.what()).size());
  EXPECT_EQ(e.source(), kFffd + kFffd + "o_arm3");
  EXPECT_EQ(ValidUtf8WithoutNul(std::string("\0\0", 2)), kFffd + kFffd);
  EXPECT_EQ(ValidUtf8WithoutNul("plain"), "plain");
}

TEST(Utf8, APrefixNeverCutsASequenceInHalf) {
  const std::string text = "ab\xC3\xA9\xE2\x82\xAC";  // "ab", U+00E9 (2 bytes), U+20AC (3 bytes)
  EXPECT_EQ(Utf8Prefix(text, 100), text);
  EXPECT_EQ(Utf8Prefix(text, 7), text);
  EXPECT_EQ(Utf8Prefix(text, 6), "ab\xC3\xA9");
  EXPECT_EQ(Utf8Prefix(text, 5), "ab\xC3\xA9");
  EXPECT_EQ(Utf8Prefix(text, 4), "ab\xC3\xA9");
  EXPECT_EQ(Utf8Prefix(text, 3), "ab");
  EXPECT_EQ(Utf8Prefix(text, 0), "");
  for (size_t n = 0; n <= text.size(); ++n) EXPECT_TRUE(IsValidUtf8(Utf8Prefix(text, n))) << n;
}

TEST(FormatNumber, ShortestRoundTrip) {
  EXPECT_EQ(FormatNumber(1e308), "1e+308");
  EXPECT_EQ(FormatNumber(-1e308), "-1e+308");
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(1.0), "1");
  EXPECT_EQ(FormatNumber(-2.5), "-2.5");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatNumber(NAN), "nan");
  const double v = 0.1 + 0.2;
  EXPECT_EQ(std::stod(FormatNumber(v)), v);
}

}  // namespace
}  // namespace adcc
