// Estimation for any family (fit.h): the family's own estimators (its record's mle and moments,
// stats/src/families.cpp, built from the solvers of estimation.cpp), then, common to all,
// the log-likelihood and information criteria, standard errors from the observed information and
// parametric-bootstrap intervals.
#include "mixlab/stats/fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "mixlab/stats/errors.h"
#include "mixlab/stats/quantile.h"
#include "number_text.h"

namespace mixlab::stats {
namespace {

using detail::number_text;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// ---------------------------------------------------------------------------------------------
// Observed information

/// Step scale for differencing parameter i: its own magnitude, or for a location-like parameter
/// the family's scale (and for a shifted family's location the gap to min(x), so that the
/// perturbed location stays below the data).
double natural_scale(Family family, const std::vector<double>& p, std::size_t i, double min_x) {
  switch (family.traits().parameter_kinds[i]) {
    case ParameterKind::positive:
      return std::abs(p[i]);
    case ParameterKind::location:
    case ParameterKind::above_first:
      return p[1];
    case ParameterKind::shift:
      return min_x - p[i];
  }
  return nan;  // unreachable: every kind is handled above
}

/// Standard errors sqrt(diag(H^-1)), H the Hessian of -log L at the estimate, by central
/// differences with Richardson extrapolation (steps h and h/2, h = 1e-3 of each parameter's
/// natural scale: truncation error O(h^4) ~ 1e-12, rounding ~ eps |log L| / h^2 ~ 1e-9 relative).
/// Returns NaNs and a reason when H is not positive definite.
std::pair<std::vector<double>, std::string> observed_information_se(Family family,
                                                                    const std::vector<double>& p,
                                                                    std::span<const double> x) {
  const std::size_t k = p.size();
  std::vector<double> nans(k, nan);
  const double min_x = *std::min_element(x.begin(), x.end());
  std::vector<double> h(k);
  for (std::size_t i = 0; i < k; ++i) h[i] = 1e-3 * natural_scale(family, p, i, min_x);
  auto f = [&](const std::vector<double>& q) {
    return -log_likelihood(Distribution(family, q), x);
  };
  auto hessian = [&](double factor) {
    Eigen::MatrixXd H(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k));
    const double f0 = f(p);
    for (std::size_t i = 0; i < k; ++i) {
      const double hi = h[i] * factor;
      auto q = p;
      q[i] = p[i] + hi;
      const double fp = f(q);
      q[i] = p[i] - hi;
      const double fm = f(q);
      H(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)) =
          (fp - 2.0 * f0 + fm) / (hi * hi);
      for (std::size_t j = 0; j < i; ++j) {
        const double hj = h[j] * factor;
        auto r = p;
        r[i] = p[i] + hi;
        r[j] = p[j] + hj;
        const double fpp = f(r);
        r[i] = p[i] + hi;
        r[j] = p[j] - hj;
        const double fpm = f(r);
        r[i] = p[i] - hi;
        r[j] = p[j] + hj;
        const double fmp = f(r);
        r[i] = p[i] - hi;
        r[j] = p[j] - hj;
        const double fmm = f(r);
        const double v = (fpp - fpm - fmp + fmm) / (4.0 * hi * hj);
        H(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = v;
        H(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) = v;
      }
    }
    return H;
  };
  Eigen::MatrixXd H;
  try {
    const Eigen::MatrixXd H1 = hessian(1.0);
    const Eigen::MatrixXd H2 = hessian(0.5);
    H = (4.0 * H2 - H1) / 3.0;  // Richardson: cancels the h^2 term of the central differences
  } catch (const InputError&) {
    return {nans, "standard errors undefined: a differencing step left the parameter space"};
  }
  if (!H.allFinite()) return {nans, "standard errors undefined: the Hessian is not finite"};
  const Eigen::LLT<Eigen::MatrixXd> llt(H);
  if (llt.info() != Eigen::Success) {
    return {nans, "standard errors undefined: the observed information is not positive definite"};
  }
  const Eigen::MatrixXd cov = llt.solve(Eigen::MatrixXd::Identity(H.rows(), H.cols()));
  std::vector<double> se(k);
  for (std::size_t i = 0; i < k; ++i) {
    se[i] = std::sqrt(cov(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)));
  }
  return {se, ""};
}

/// The family's method-of-moments estimate and its summary.
ParameterEstimate fit_moments(Family family, std::span<const double> x) {
  if (!family.traits().moments) {
    throw InputError("fit: " + std::string(to_string(family)) +
                     " has no method-of-moments estimator");
  }
  FitSummary s{true, 0, "method of moments (mean, variance dividing by n"};
  s.message += family.traits().shifted() ? ", skewness m3/m2^1.5)" : ")";
  return {family.traits().moments(x), std::move(s)};
}

}  // namespace

std::string_view to_string(FitMethod method) {
  return method == FitMethod::mle ? "mle" : "moments";
}

FitMethod parse_fit_method(std::string_view name) {
  if (name == "mle") return FitMethod::mle;
  if (name == "moments") return FitMethod::moments;
  throw InputError("parse_fit_method: unknown method '" + std::string(name) +
                   "', expected mle or moments");
}

std::optional<std::string> why_not_applicable(Family family, std::span<const double> data) {
  if (data.size() < 3) {
    return "fewer than 3 values (n = " + std::to_string(data.size()) + ")";
  }
  for (std::size_t i = 0; i < data.size(); ++i) {
    if (!std::isfinite(data[i])) {
      return "value " + std::to_string(i + 1) + " is " + number_text(data[i]) +
             ", but every value must be finite";
    }
  }
  const auto [lo, hi] = std::minmax_element(data.begin(), data.end());
  if (*lo == *hi) return "all values equal " + number_text(*lo) + ": zero variance";
  if (requires_positive_data(family) && !(*lo > 0.0)) {
    return "data has values <= 0 (min " + number_text(*lo) + "), the " +
           std::string(to_string(family)) + " fit needs x > 0";
  }
  return std::nullopt;
}

FitResult fit(Family family, std::span<const double> data, const FitOptions& options) {
  if (const auto reason = why_not_applicable(family, data)) {
    throw InputError("fit: " + std::string(to_string(family)) + ": " + *reason);
  }
  if (!(options.relative_tolerance > 0.0) || options.max_iterations < 1) {
    throw InputError("fit: relative_tolerance is " + number_text(options.relative_tolerance) +
                     " and max_iterations " + std::to_string(options.max_iterations) +
                     ", but both must be > 0");
  }
  ParameterEstimate e = options.method == FitMethod::mle ? family.traits().mle(data, options)
                                                         : fit_moments(family, data);
  Distribution dist(family, e.parameters);
  const double ll = log_likelihood(dist, data);
  const double k = static_cast<double>(parameter_count(family));
  const double n = static_cast<double>(data.size());
  std::vector<double> se(parameter_count(family), nan);
  if (options.method == FitMethod::moments) {
    e.summary.message += "; standard errors are not computed for the method of moments";
  } else if (const auto reason = family.traits().standard_errors_undefined; !reason.empty()) {
    e.summary.message += "; standard errors undefined: " + std::string(reason);
  } else {
    auto [values, why] = observed_information_se(family, e.parameters, data);
    se = std::move(values);
    if (!why.empty()) e.summary.message += "; " + why;
  }
  return FitResult{
      std::move(dist),     std::move(se), ll, 2.0 * k - 2.0 * ll, k * std::log(n) - 2.0 * ll,
      std::move(e.summary)};
}

BootstrapIntervals bootstrap_intervals(const FitResult& fitted, std::size_t n, int replicates,
                                       Engine& engine, double level, const FitOptions& options) {
  if (n < 3) {
    throw InputError("bootstrap_intervals: n is " + std::to_string(n) + ", but must be >= 3");
  }
  if (replicates < 2) {
    throw InputError("bootstrap_intervals: replicates is " + std::to_string(replicates) +
                     ", but must be >= 2");
  }
  if (!(level > 0.0 && level < 1.0)) {
    throw InputError("bootstrap_intervals: level is " + number_text(level) +
                     ", but must be in (0, 1)");
  }
  const Family family = fitted.distribution.family();
  const std::size_t k = parameter_count(family);
  std::vector<std::vector<double>> draws(k);
  BootstrapIntervals out;
  out.level = level;
  out.replicates = replicates;
  for (int r = 0; r < replicates; ++r) {
    const auto sample = fitted.distribution.sample(engine, n);
    try {
      const FitResult refit = fit(family, sample, options);
      const auto p = refit.distribution.parameters();
      for (std::size_t i = 0; i < k; ++i) draws[i].push_back(p[i]);
    } catch (const ComputationError&) {
      ++out.failed;
    } catch (const InputError&) {
      ++out.failed;  // e.g. a resample whose values are all equal
    }
  }
  if (draws[0].size() < 2) {
    throw ComputationError("bootstrap_intervals: " + std::to_string(out.failed) + " of " +
                           std::to_string(replicates) + " refits of " +
                           std::string(to_string(family)) + " failed");
  }
  for (auto& d : draws) {
    std::sort(d.begin(), d.end());
    out.intervals.push_back({quantile_type7_sorted(d, 0.5 * (1.0 - level)),
                             quantile_type7_sorted(d, 0.5 * (1.0 + level))});
  }
  return out;
}

}  // namespace mixlab::stats
