#pragma once
// Numbers in messages and texts, as text that reads back to the same double. The one formatter of
// stats, prob and the apps; the dem library, which does not depend on stats, has its own
// (dem/src/text.h). Two forms:
//  - shortest (std::to_chars), stats' own: "shape is -1" reads as the caller wrote it, and a
//    value that differs from a bound in the 17th digit is still shown differently from the bound;
//  - digits17 (printf's %.17g), prob's (prob/src/number_text.h): 17 significant digits, which
//    keeps an integer such as -1000000 in positional form where the shortest is "-1e+06".
// Non-finite values are "inf", "-inf" and "nan" (%.17g may write "-nan").
#include <array>
#include <charconv>
#include <cstdio>
#include <string>

namespace mixlab::stats {

enum class NumberForm { shortest, digits17 };

inline std::string number_text(double value, NumberForm form = NumberForm::shortest) {
  std::array<char, 64> buffer{};
  if (form == NumberForm::digits17) {
    std::snprintf(buffer.data(), buffer.size(), "%.17g", value);
    return std::string(buffer.data());
  }
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

}  // namespace mixlab::stats
