#include "appkit/number_list.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "appkit/number_text.h"
#include "appkit/text.h"

namespace mixlab::apps {
namespace {

double number_cell(const std::string& option, const std::string& cell, const std::string& text) {
  const auto v = parse_finite_number(cell);
  if (!v)
    throw std::invalid_argument(
        fmt::format("{}: '{}' is not a finite number (in '{}')", option, cell, text));
  return *v;
}

std::vector<std::string> split_colons(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (auto colon = text.find(':'); colon != std::string::npos; colon = text.find(':', start)) {
    out.push_back(text.substr(start, colon - start));
    start = colon + 1;
  }
  out.push_back(text.substr(start));
  return out;
}

}  // namespace

std::vector<double> parse_number_list(const std::string& option, const std::string& text) {
  std::vector<double> out;
  for (const std::string& cell : split_commas(text)) out.push_back(number_cell(option, cell, text));
  return out;
}

std::vector<double> parse_number_steps(const std::string& option, const std::string& text,
                                       std::size_t max_values) {
  if (text.find(':') == std::string::npos) return parse_number_list(option, text);
  const auto parts = split_colons(text);
  if (parts.size() != 3)
    throw std::invalid_argument(fmt::format("{}: '{}' is not FROM:TO:STEP", option, text));
  const double from = number_cell(option, parts[0], text), to = number_cell(option, parts[1], text),
               step = number_cell(option, parts[2], text);
  if (!(step > 0.0) || to < from)
    throw std::invalid_argument(
        fmt::format("{}: '{}' needs STEP > 0 and TO >= FROM", option, text));
  // A TO that rounding leaves just short of the last step still counts: 1e-9 of a step for small
  // counts, 1e-12 of the count for large ones.
  const double steps = (to - from) / step;
  const double count = std::floor(steps + steps * 1e-12 + 1e-9) + 1.0;
  if (!(count <= static_cast<double>(max_values)))
    throw std::invalid_argument(
        fmt::format("{}: '{}' gives {:.0f} values (limit {})", option, text, count, max_values));
  std::vector<double> out;
  const auto n = static_cast<std::size_t>(count);
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(from + static_cast<double>(i) * step);
  return out;
}

}  // namespace mixlab::apps
