#include "mixlab/workflows/compare.h"

#include <cmath>
#include <stdexcept>

#include <fmt/core.h>

namespace mixlab::workflows {

CurveComparison compare_curves(std::span<const double> fbar, std::span<const double> dem,
                               std::span<const double> analytic, double tolerance) {
  if (fbar.empty() || fbar.size() != dem.size() || fbar.size() != analytic.size())
    throw std::invalid_argument(fmt::format(
        "compare_curves: fbar, dem and analytic have {}, {}, {} points, but must be equal and > 0",
        fbar.size(), dem.size(), analytic.size()));
  if (!(tolerance > 0.0))
    throw std::invalid_argument(
        fmt::format("compare_curves: tolerance is {}, but must be > 0", tolerance));
  for (std::size_t i = 1; i < fbar.size(); ++i)
    if (!(fbar[i] > fbar[i - 1]))
      throw std::invalid_argument(
          fmt::format("compare_curves: fbar[{}] = {} is not above fbar[{}] = {}", i, fbar[i], i - 1,
                      fbar[i - 1]));
  CurveComparison c;
  c.points = fbar.size();
  c.tolerance = tolerance;
  for (std::size_t i = 0; i < fbar.size(); ++i) {
    const double d = dem[i] - analytic[i];
    if (std::abs(d) > c.largest_difference) {
      c.largest_difference = std::abs(d);
      c.largest_difference_signed = d;
      c.largest_difference_fbar = fbar[i];
    }
    if (!c.parting_index) {
      if (std::abs(d) > tolerance) {
        c.parting_index = i;
        c.parting_fbar = fbar[i];
      } else {
        if (std::abs(d) >= c.largest_agreement_difference) {
          c.largest_agreement_difference = std::abs(d);
          c.largest_agreement_signed = d;
        }
        c.agreement_upto_fbar = fbar[i];
      }
    }
  }
  return c;
}

std::optional<double> first_crossing(std::span<const double> x, std::span<const double> y,
                                     double level) {
  if (x.empty() || x.size() != y.size())
    throw std::invalid_argument(
        fmt::format("first_crossing: x and y have {} and {} points, but must be equal and > 0",
                    x.size(), y.size()));
  if (y[0] >= level) return x[0];
  for (std::size_t i = 1; i < x.size(); ++i)
    if (y[i] >= level) {
      const double t = (level - y[i - 1]) / (y[i] - y[i - 1]);
      return x[i - 1] + t * (x[i] - x[i - 1]);
    }
  return std::nullopt;
}

}  // namespace mixlab::workflows
