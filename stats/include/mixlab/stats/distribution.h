#pragma once
// Continuous probability distributions used for lab data (strengths, moduli, lives) and for the
// aggregate bond-strength PDF h of the crushing probability.
//
// A Distribution is an immutable (family, parameters) value, checked in its constructor, in the
// manner of Boost.Math's distribution objects; the density, CDF and quantile are member functions
// implemented with Boost.Math where Boost has the family. Parameters are in the data's units.
//
// The built-in families (family.h; one entry each in stats/src/families.cpp) and their parameter
// order (the names are those of `mixlab fit --json`):
//   normal            mean, sd                 sd > 0
//   lognormal         meanlog, sdlog           log X ~ normal(meanlog, sdlog)
//   weibull           shape, scale             F = 1 - exp(-(x/scale)^shape)   (NOT GSL's order)
//   gamma             shape, scale             mean = shape*scale              (scale, not rate)
//   exponential       rate                     mean = 1/rate
//   logistic          location, scale
//   gumbel            location, scale          largest extreme value, F = exp(-exp(-(x-loc)/scale))
//   loglogistic       shape, scale             F = 1 / (1 + (x/scale)^-shape)
//   rayleigh          scale                    F = 1 - exp(-x^2 / (2 scale^2))
//   inverse_gaussian  mean, shape              Wald, lambda = shape
//   uniform           min, max                 min < max
//   weibull3          shape, scale, location   weibull of (x - location)
//   lognormal3        meanlog, sdlog, location lognormal of (x - location)
//   gamma3            shape, scale, location   gamma of (x - location)
#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mixlab/stats/family.h"
#include "mixlab/stats/random.h"

namespace mixlab::stats {

class Distribution {
 public:
  /// Throws InputError naming the family, the parameter and its value when a parameter is
  /// non-finite or outside its FamilyTraits::parameter_kinds, or when the count does not match
  /// parameter_count(family).
  Distribution(Family family, std::vector<double> parameters);

  Family family() const { return family_; }
  std::span<const double> parameters() const { return parameters_; }
  double parameter(std::string_view name) const;  // throws InputError for an unknown name

  double pdf(double x) const;      // 0 outside the support
  double log_pdf(double x) const;  // -inf outside the support; accurate in the tails
  double cdf(double x) const;
  double sf(double x) const;        // 1 - cdf, accurate in the upper tail
  double quantile(double p) const;  // p in [0, 1]; throws InputError otherwise
  double mean() const;
  double sd() const;

  /// Lower and upper end of the support (may be -inf / +inf).
  double support_lower() const;
  double support_upper() const;

  /// One variate by inversion: quantile(uniform_open01(engine)). Bit-identical across platforms.
  double sample(Engine& engine) const;
  std::vector<double> sample(Engine& engine, std::size_t n) const;

 private:
  Family family_;
  std::vector<double> parameters_;
};

/// Sum of log_pdf over the data (-inf if any value is outside the support).
double log_likelihood(const Distribution& dist, std::span<const double> data);

}  // namespace mixlab::stats
