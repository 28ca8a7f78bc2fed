#pragma once
// Private part of mixlab::stats: the solvers the families' estimators (families.cpp) are built
// from, and the sample summaries they share. Contracts of the estimators are in family.h and
// fit.h; the numerical methods are described at each solver in estimation.cpp.
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mixlab/stats/family.h"
#include "mixlab/stats/fit.h"

namespace mixlab::stats::detail {

inline constexpr double inf = std::numeric_limits<double>::infinity();
inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();
inline constexpr double euler_gamma = 0.57721566490153286061;
inline constexpr double log_2pi = 1.8378770664093454836;  // log(2 pi)

// ---------------------------------------------------------------------------------------------
// Sample summaries

struct Moments {
  double n = 0.0;
  double mean = 0.0;
  double var = 0.0;   // divides by n (the MLE / moment convention, not n - 1)
  double skew = 0.0;  // m3 / m2^(3/2), moments dividing by n
  double min = 0.0;
  double max = 0.0;
};

Moments moments_of(std::span<const double> x);
std::vector<double> logs_of(std::span<const double> x);

// ---------------------------------------------------------------------------------------------
// Reporting

ParameterEstimate closed_form(std::vector<double> parameters);
std::string converged_message(int iterations, double step, double tol);
[[noreturn]] void not_converged(std::string_view family, const std::string& what, int iterations);

// ---------------------------------------------------------------------------------------------
// One-dimensional solvers

struct RootOutcome {
  double x = 0.0;
  int iterations = 0;
  bool converged = false;
  double last_step = 0.0;
};

/// Safeguarded Newton iteration for a strictly monotone f(u) given as (value, derivative).
RootOutcome monotone_newton(const std::function<std::pair<double, double>(double)>& f, double u0,
                            double tol, int max_iterations);

/// Weibull shape and log scale from the profile equation, on the logs of the data; k_start NaN:
/// the start from the spread of log x.
struct WeibullShape {
  double shape;
  double log_scale;
  RootOutcome root;
};
WeibullShape weibull_shape(std::span<const double> log_x, double tol, int max_iterations,
                           double k_start = nan);

/// s = log(mean y) - mean(log y) >= 0, the gamma shape equation's statistic, without
/// cancellation for nearly constant data.
double gamma_log_ratio(std::span<const double> y);
/// Gamma shape from log k - digamma(k) = s; shape NaN (not converged) for s <= 0 or non-finite.
struct GammaShape {
  double shape;
  RootOutcome root;
};
GammaShape gamma_shape(double s, double tol, int max_iterations);

/// The root of f in [lo, hi] (TOMS 748 to 52 bits); ComputationError "fit: FAMILY method of
/// moments: WHAT" when f does not change sign there.
double solve_bracketed(const std::function<double(double)>& f, double lo, double hi,
                       std::string_view family, const std::string& what);

// ---------------------------------------------------------------------------------------------
// Location-scale families with a log-concave standard density f0

struct LogConcave {
  double (*log_f)(double);  // log f0(w)
  double (*psi1)(double);   // d/dw log f0
  double (*psi2)(double);   // d2/dw2 log f0 (< 0)
  double start_scale;       // standardised-units start: sd of the standard member
  double start_location;
};

struct LocationScale {
  double location;
  double scale;
  int iterations;
  double last_change;
};

/// The MLE of (location, scale) by Newton's method; `family` names it in a failure.
LocationScale fit_location_scale(std::span<const double> x, const LogConcave& fam,
                                 std::string_view family, const FitOptions& o);
/// (location, scale), or with on_log_scale (shape, scale) = (1/scale, exp(location)) of the
/// log-logistic, with the solver's summary.
ParameterEstimate location_scale_estimate(const LocationScale& r, const FitOptions& o,
                                          bool on_log_scale);

// ---------------------------------------------------------------------------------------------
// Shifted families: profile likelihood over the location tau < min(x)

/// y = x - tau, log y and the sums every profile uses.
struct ShiftedSample {
  std::vector<double> y, ly;
  double sum_y = 0.0, sum_ly = 0.0, sum_inv = 0.0;
};
ShiftedSample shifted_sample(std::span<const double> x, double tau);

struct Profile {
  double loglik;             // P(tau)
  double slope;              // dP/dtau
  std::vector<double> base;  // inner estimate (two parameters)
  bool ok;
};

/// A shifted family's inner fit: the profile at tau. k_hint is the previous inner shape (NaN at
/// first), for the families that warm-start.
struct ShiftedProfile {
  std::string_view family;
  Profile (*at)(std::span<const double> x, double tau, double inner_tol, int max_iterations,
                double k_hint);
  bool warm_start;     // pass the shape of one grid point as the start of the next
  bool shape_warning;  // a shape <= 2 makes the MLE non-regular (Smith 1985); say so
};

/// (base parameters..., location) maximising the profile likelihood; ComputationError when there
/// is no interior maximum or the search does not converge.
ParameterEstimate fit_shifted(const ShiftedProfile& family, std::span<const double> x,
                              const FitOptions& o);

}  // namespace mixlab::stats::detail
