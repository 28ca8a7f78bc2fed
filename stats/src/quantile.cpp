#include "mixlab/stats/quantile.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "mixlab/stats/errors.h"
#include "number_text.h"

namespace mixlab::stats {

double quantile_type7_sorted(std::span<const double> sorted, double p) {
  if (sorted.empty()) throw InputError("quantile_type7: no values");
  if (!(p >= 0.0 && p <= 1.0))
    throw InputError("quantile_type7: p is " + detail::number_text(p) + ", but must be in [0, 1]");
  const double h = static_cast<double>(sorted.size() - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

double quantile_type7(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  return quantile_type7_sorted(values, p);
}

}  // namespace mixlab::stats
