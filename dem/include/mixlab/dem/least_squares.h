#pragma once
// The least-squares slope of a straight line through points (x_k, y_k), in the unit of y per unit
// of x: with the sums Sx, Sy, Sxx, Sxy accumulated in the order of the points,
//   slope = (Sxy - Sx Sy / n) / (Sxx - Sx^2 / n).
// The lab protocol's stiffness (N/m, load on displacement, lab/protocol.h), from which `mixlab lab
// ucs` and `mixlab dem ucs` both report the modulus.
#include <cstddef>
#include <limits>
#include <span>
#include <string>

#include "mixlab/dem/errors.h"

namespace mixlab::dem {

/// The least-squares slope of y on x (see above). NaN when there are fewer than 2 points or the
/// x values do not spread (Sxx - Sx^2 / n is not > 0). Throws DemInputError when x and y differ
/// in length.
inline double least_squares_slope(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size())
    throw DemInputError("least_squares_slope: " + std::to_string(x.size()) + " x values but " +
                        std::to_string(y.size()) + " y values");
  if (x.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k], sy += y[k], sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  const double dn = static_cast<double>(x.size());
  const double den = sxx - sx * sx / dn;
  return den > 0.0 ? (sxy - sx * sy / dn) / den : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace mixlab::dem
