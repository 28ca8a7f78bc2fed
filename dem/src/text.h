#pragma once
// Message formatting for the engine's exceptions: "{}" placeholders filled in order through an
// ostringstream (the dem library does not link fmt), and double_text, the engine's one formatter of
// doubles that must read back to the same bits. Private to dem/src.
#include <array>
#include <charconv>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <string>
#include <string_view>

namespace mixlab::dem::detail {

/// How double_text writes a double. Both forms read back to the same bits.
enum class DoubleText {
  shortest,  // the shortest text that does (std::to_chars): 0.2 is "0.2"
  digits17,  // 17 significant digits (printf's %.17g): 0.2 is "0.20000000000000001"
};

/// `value` as text in `style`; "inf", "-inf" and "nan" for the non-finite. The shortest form is
/// mixlab::stats::number_text's rule, which the dem library cannot use (it does not depend on
/// stats).
inline std::string double_text(double value, DoubleText style) {
  std::array<char, 64> buffer{};
  if (style == DoubleText::digits17) {
    std::snprintf(buffer.data(), buffer.size(), "%.17g", value);
    return std::string(buffer.data());
  }
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return std::string(buffer.data(), result.ptr);
}

inline void format_into(std::ostringstream& os, std::string_view f) {
  os << f;
}

template <class T, class... Rest>
void format_into(std::ostringstream& os, std::string_view f, const T& value, const Rest&... rest) {
  const auto p = f.find("{}");
  if (p == std::string_view::npos) {
    os << f;
    return;
  }
  os << f.substr(0, p) << value;
  format_into(os, f.substr(p + 2), rest...);
}

template <class... Args>
std::string format(std::string_view f, const Args&... args) {
  std::ostringstream os;
  os << std::setprecision(10);
  format_into(os, f, args...);
  return os.str();
}

}  // namespace mixlab::dem::detail
