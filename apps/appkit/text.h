#pragma once
// Small text helpers of the command line: ASCII lower case (to match table 3.3's "Superpave-C"
// against the gradation file superpave-c.csv) and the cells of a comma-separated list.
#include <cctype>
#include <string>
#include <vector>

namespace mixlab::apps {

inline std::string to_lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// "a,b,,c" -> {"a", "b", "", "c"}; "" -> {""}.
inline std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    out.push_back(
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

}  // namespace mixlab::apps
