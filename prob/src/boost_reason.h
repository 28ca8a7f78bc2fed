#pragma once
// Boost.Math reports a failure as "Error in function boost::math::lgamma<double>(double): numeric
// overflow"; mixlab's messages say which of its quantities failed and why, in its own words, so
// the library's signature is dropped: "numeric overflow in lgamma".
#include <exception>
#include <string>

namespace mixlab::prob::detail {

inline std::string boost_reason(const std::exception& e) {
  std::string what = e.what();
  const std::string prefix = "Error in function boost::math::";
  if (what.rfind(prefix, 0) != 0) return what;
  const std::size_t name_end = what.find_first_of("<(", prefix.size());
  const std::string function = what.substr(prefix.size(), name_end - prefix.size());
  const std::size_t colon = what.find("): ");
  const std::string reason = colon == std::string::npos ? what : what.substr(colon + 3);
  return reason + " in " + function;
}

}  // namespace mixlab::prob::detail
