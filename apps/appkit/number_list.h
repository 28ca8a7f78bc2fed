#pragma once
// Lists of numbers typed on the command line: "20,40,60" (--rate-study, --levels,
// --strength-range) and, where a command sweeps a range, "FROM:TO:STEP" (--fbar, --percents,
// --ratios). Every cell is one finite number (parse_finite_number, appkit/number_text.h); the
// messages start with the option. Callers check the values' own range (> 0, in (0, 1), ...).
#include <cstddef>
#include <string>
#include <vector>

namespace mixlab::apps {

/// "a,b,c" (split at every comma, appkit/text.h split_commas) -> {a, b, c}, in order.
/// std::invalid_argument "OPTION: 'CELL' is not a finite number (in 'TEXT')" for any cell that is
/// not one, an empty one included (an empty text, a trailing comma).
std::vector<double> parse_number_list(const std::string& option, const std::string& text);

/// "FROM:TO:STEP" -> FROM, FROM + STEP, ... up to TO (a last value within 1e-9 of a step, or 1e-12
/// of the count, short of TO is kept); any other text is parse_number_list. std::invalid_argument
/// naming the option for a text with other than three ':' parts, STEP <= 0, TO < FROM or more than
/// `max_values` values (the count is refused before anything is allocated).
std::vector<double> parse_number_steps(const std::string& option, const std::string& text,
                                       std::size_t max_values);

}  // namespace mixlab::apps
