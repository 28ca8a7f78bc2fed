#pragma once
// Error messages without fmt (mixlab_dem does not link it): message("a ", 1.5, " mm") -> "a 1.5
// mm".
#include <sstream>
#include <string>

namespace mixlab::dem::specimen::detail {

template <class... Parts>
std::string message(const Parts&... parts) {
  std::ostringstream out;
  out.precision(6);
  (out << ... << parts);
  return out.str();
}

}  // namespace mixlab::dem::specimen::detail
