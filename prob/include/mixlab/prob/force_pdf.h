#pragma once
// The internal-force PDF of Marketos & Bolton (2007), seed eq. 5.1:
//
//   g(f) = (f + a)^b * exp(-c f - d),   f >= 0,
//
// where f is a maximum contact force divided by the mean of the maximum contact forces (so f is
// dimensionless; g is a density per unit f). g is evaluated as exp(b log(f + a) - c f - d), never
// with pow, so b of order 100 neither overflows nor loses digits.
//
// Tail (closed form, substitute y = c (u + a)):
//   T(x) = int_x^inf g(u) du = exp(c a - d) c^-(b+1) Gamma(b+1, c (x + a)),   x >= 0,
// computed in log space as  c a - d - (b+1) log c + lgamma(b+1) + log Q(b+1, c (x + a))  with Q
// the regularised upper incomplete gamma function (Boost.Math gamma_q; a continued fraction in
// log form where Q underflows). For x < 0, T(x) = T(0): g is zero below f = 0.
//
// Area and mean: area = T(0); with int_x^inf (u + a) g(u) du = exp(c a - d) c^-(b+2)
// Gamma(b+2, c (x + a)),
//   mean = int_0^inf f g / area = (b+1) Q(b+2, c a) / (c Q(b+1, c a)) - a.
// The seed's Table 5.2 coefficients give areas of 0.05 to 0.21: g as published is not a
// normalised density. normalized() divides g by its area, which only shifts d by log(area).
//
// Normalised g as a distribution: f + a is a gamma variable (shape b+1, rate c) truncated below
// at a, which is what sample() draws from (by inversion) and what the MLE fit assumes.
#include <cmath>
#include <cstddef>
#include <vector>

#include "mixlab/stats/random.h"

namespace mixlab::prob {

/// Coefficients of g. Immutable; checked in the constructor.
struct ForcePdfCoefficients {
  double a = 0.0;  // shift, a >= 0 (so that f + a > 0 on f > 0)
  double b = 0.0;  // power, b > -1 (so that g is integrable at f = -a and the tail is finite)
  double c = 0.0;  // decay rate, c > 0
  double d = 0.0;  // log scale, any finite value
};

/// log g(f) = b log(f + a) - c f - d (the header comment's formula, f dimensionless, g per unit
/// f) without ForcePdf's checks, for coefficients a fit is trying. Defined for f + a > 0; at
/// f + a = 0 it is -inf (b > 0), +inf (b < 0) or NaN (b = 0), below it NaN. The one evaluation of
/// g: ForcePdf::log_pdf and the fits call it.
inline double log_g_unchecked(double f, double a, double b, double c, double d) {
  return b * std::log(f + a) - c * f - d;
}

/// g(f) = exp(log_g_unchecked(f, a, b, c, d)), with the same contract.
inline double g_unchecked(double f, double a, double b, double c, double d) {
  return std::exp(log_g_unchecked(f, a, b, c, d));
}

class ForcePdf {
 public:
  /// Throws InputError naming the coefficient and its value when a < 0, b <= -1, c <= 0, or any
  /// coefficient is not finite, and when g cannot be represented in double: lgamma(b+1) beyond
  /// the double range (b above about 2.5e305), the area of g above e^709 (for example c = 1e-300,
  /// which makes c^-(b+1) overflow), g's largest value above e^709, or a mean that is not finite.
  /// The coefficient named is the one whose term dominates. Throws ComputationError naming the
  /// quantity (area, mean, Q(b+1, c a)) if evaluating them fails anyway.
  explicit ForcePdf(ForcePdfCoefficients coefficients);
  ForcePdf(double a, double b, double c, double d) : ForcePdf(ForcePdfCoefficients{a, b, c, d}) {}

  const ForcePdfCoefficients& coefficients() const { return k_; }
  double a() const { return k_.a; }
  double b() const { return k_.b; }
  double c() const { return k_.c; }
  double d() const { return k_.d; }

  /// log g(f); -inf for f < 0 (and at f = 0 when a = 0 and b > 0).
  double log_pdf(double f) const;
  /// g(f); 0 for f < 0.
  double pdf(double f) const;
  /// log T(x) = log int_x^inf g (closed form above); log T(x) = log T(0) for x < 0.
  double log_tail(double x) const;
  /// T(x); underflows to 0 only when log_tail(x) < about -745.
  double tail(double x) const;

  /// int_0^inf g = T(0).
  double area() const { return area_; }
  /// int_0^inf f g / area (the mean of the normalised density).
  double mean() const { return mean_; }
  bool is_normalized() const;  // |area - 1| < 1e-12

  /// The same shape divided by its area: d' = d + log(area). Its area is 1 to rounding.
  ForcePdf normalized() const;

  /// One draw from the normalised density: with s = b + 1, y = Q^-1(s, u Q(s, c a)) / c and
  /// f = y - a, u uniform on (0, 1) (Boost gamma_q_inv), i.e. inversion of a gamma truncated
  /// below at a. Same engine state -> same bits.
  double sample(stats::Engine& engine) const;
  std::vector<double> sample(stats::Engine& engine, std::size_t n) const;

 private:
  ForcePdfCoefficients k_;
  double log_scale_ = 0.0;  // c a - d - (b+1) log c + lgamma(b+1)
  double log_area_ = 0.0;
  double area_ = 0.0;
  double mean_ = 0.0;
};

/// log Q(s, x), the log of the regularised upper incomplete gamma function, for s > 0, x >= 0:
/// log(gamma_q) while Q is representable, otherwise the Legendre continued fraction
/// Gamma(s, x) = e^-x x^s / (x + 1 - s - 1(1 - s) / (x + 3 - s - 2(2 - s) / ...)) in log form.
/// Throws InputError for s <= 0 or x < 0 or non-finite arguments.
double log_gamma_q(double s, double x);

}  // namespace mixlab::prob
