// Numbers in messages: the shortest text that reads back as the same double ("1e+308", not
// std::to_string's 309 digits; "0.1", not "0.100000").
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace adcc {

/// Shortest round-trip form of `v` ("nan", "inf" and "-inf" for the non-finite ones).
std::string FormatNumber(double v);

/// "a,b,,c" -> {"a", "b", "", "c"}; "" -> {""}. Comma-separated command-line lists.
std::vector<std::string> SplitCommas(std::string_view s);

}  // namespace adcc
