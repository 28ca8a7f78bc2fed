// The built-in families: one small type per family, in the manner of Boost.Math's distributions,
// holding everything that family has of its own (names and kinds of its parameters, support,
// distribution object or closed forms, log density, estimators), and one table entry per type
// (traits_of<Type>() at the end). Adding a family is a type, its table entry, its Family constant
// in family.h and its tests.
//
// Distribution functions use Boost.Math's distribution objects where Boost has the family, except
// the log-logistic (no Boost class), whose closed forms are written here. log_pdf is written out
// for every family, because log(pdf(x)) underflows to -inf far in the tails where the likelihood
// still needs a finite value.
//
// Boost policy (decision): every argument Boost sees has been checked first (parameters in the
// Distribution constructor, x against the support, p in [0, 1] with the end points answered
// directly), so a Boost domain error can only mean an internal edge we did not anticipate; it
// returns NaN rather than throwing a Boost exception type the callers do not expect. Overflow
// returns +-inf, which is the right value at the edges that reach it (the Weibull and gamma
// densities at x = 0 for shape < 1). Evaluation errors (a series that failed to converge) keep
// Boost's default and throw boost::math::evaluation_error, a std::runtime_error, as a failed
// computation should.
//
// The shifted families (weibull3, lognormal3, gamma3) derive from their two-parameter family: its
// distribution functions serve unchanged, because Distribution applies them to x - location.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <boost/math/distributions/exponential.hpp>
#include <boost/math/distributions/extreme_value.hpp>
#include <boost/math/distributions/gamma.hpp>
#include <boost/math/distributions/inverse_gaussian.hpp>
#include <boost/math/distributions/logistic.hpp>
#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/rayleigh.hpp>
#include <boost/math/distributions/uniform.hpp>
#include <boost/math/distributions/weibull.hpp>
#include <boost/math/special_functions/gamma.hpp>

#include "estimation.h"
#include "mixlab/stats/distribution.h"
#include "mixlab/stats/errors.h"
#include "number_text.h"

namespace mixlab::stats {
namespace {

namespace bm = boost::math;
using Policy = bm::policies::policy<bm::policies::domain_error<bm::policies::ignore_error>,
                                    bm::policies::overflow_error<bm::policies::ignore_error>>;
using Params = std::span<const double>;
using Data = std::span<const double>;
using detail::inf;
using detail::log_2pi;
using detail::Moments;
using detail::moments_of;
using detail::number_text;
using enum ParameterKind;

// ---------------------------------------------------------------------------------------------
// Log-logistic (Fisk) distribution, F(x) = 1 / (1 + (x/scale)^-shape), x > 0. Boost has no class
// for it; these are its closed forms (e.g. Johnson, Kotz & Balakrishnan, Continuous Univariate
// Distributions vol. 2, or any text on the Fisk distribution). It is the law of exp(Y) for Y
// logistic(log scale, 1/shape), which the CDF and quantile below use directly.

struct LogLogisticDistribution {
  double shape;
  double scale;
};

/// log(1 + exp(u)) without overflow for large u or loss of digits for very negative u.
double softplus(double u) {
  return std::max(u, 0.0) + std::log1p(std::exp(-std::abs(u)));
}

double ll_log_pdf(const LogLogisticDistribution& d, double y) {
  if (y == 0.0) {
    if (d.shape < 1.0) return inf;
    return d.shape == 1.0 ? -std::log(d.scale) : -inf;
  }
  const double log_ratio = std::log(y / d.scale);
  return std::log(d.shape / d.scale) + (d.shape - 1.0) * log_ratio -
         2.0 * softplus(d.shape * log_ratio);
}

// Accessors with the names Boost uses, so the generic code below serves this family too.
double pdf(const LogLogisticDistribution& d, double y) {
  return std::exp(ll_log_pdf(d, y));
}
double cdf(const LogLogisticDistribution& d, double y) {
  if (y == 0.0) return 0.0;
  return 1.0 / (1.0 + std::exp(-d.shape * std::log(y / d.scale)));
}
double quantile(const LogLogisticDistribution& d, double p) {
  // logit(p) = log(p) - log1p(-p) keeps digits for p near 0 and near 1.
  return d.scale * std::exp((std::log(p) - std::log1p(-p)) / d.shape);
}
double mean(const LogLogisticDistribution& d) {
  if (d.shape <= 1.0) return inf;
  const double b = std::numbers::pi / d.shape;
  return d.scale * b / std::sin(b);
}
double standard_deviation(const LogLogisticDistribution& d) {
  if (d.shape <= 2.0) return inf;
  const double b = std::numbers::pi / d.shape;
  const double sb = std::sin(b);
  return d.scale * std::sqrt(2.0 * b / std::sin(2.0 * b) - b * b / (sb * sb));
}
struct LogLogisticComplement {
  LogLogisticDistribution dist;
  double y;
};
LogLogisticComplement complement(const LogLogisticDistribution& d, double y) {
  return {d, y};
}
double cdf(const LogLogisticComplement& c) {
  if (c.y == 0.0) return 1.0;
  return 1.0 / (1.0 + std::exp(c.dist.shape * std::log(c.y / c.dist.scale)));
}

// ---------------------------------------------------------------------------------------------
// Distribution functions from a family's distribution object F::distribution(p). Unqualified
// calls find Boost's free functions by argument-dependent lookup and the log-logistic ones above.

template <class F>
double object_pdf(Params p, double y) {
  return pdf(F::distribution(p), y);
}
template <class F>
double object_cdf(Params p, double y) {
  return cdf(F::distribution(p), y);
}
template <class F>
double object_sf(Params p, double y) {
  return cdf(complement(F::distribution(p), y));
}
template <class F>
double object_quantile(Params p, double q) {
  return quantile(F::distribution(p), q);
}
template <class F>
double object_mean(Params p) {
  return mean(F::distribution(p));
}
template <class F>
double object_sd(Params p) {
  return standard_deviation(F::distribution(p));
}

double minus_infinity(Params) {
  return -inf;
}
double zero(Params) {
  return 0.0;
}
double plus_infinity(Params) {
  return inf;
}

/// A method-of-moments result's standard skewness requirement of the shifted families.
void require_positive_skewness(std::string_view family, const Moments& m) {
  if (!(m.skew > 0.0)) {
    throw ComputationError("fit: " + std::string(family) +
                           " method of moments needs positive skewness, the data have " +
                           number_text(m.skew));
  }
}

// ---------------------------------------------------------------------------------------------
// The families

struct Normal {
  static constexpr std::string_view name = "normal";
  static constexpr std::array<std::string_view, 2> names = {"mean", "sd"};
  static constexpr std::array<ParameterKind, 2> kinds = {location, positive};
  static constexpr bool positive_data = false;
  static constexpr auto lower = minus_infinity;
  static constexpr auto upper = plus_infinity;
  static auto distribution(Params p) { return bm::normal_distribution<double, Policy>(p[0], p[1]); }
  static double log_pdf(Params p, double y) {
    const double z = (y - p[0]) / p[1];
    return -0.5 * z * z - std::log(p[1]) - 0.5 * log_2pi;
  }
  static ParameterEstimate mle(Data x, const FitOptions&) {
    const Moments m = moments_of(x);
    return detail::closed_form({m.mean, std::sqrt(m.var)});  // sd divides by n
  }
  static std::vector<double> moments(Data x) {
    const Moments m = moments_of(x);
    return {m.mean, std::sqrt(m.var)};
  }
};

struct Lognormal {
  static constexpr std::string_view name = "lognormal";
  static constexpr std::array<std::string_view, 2> names = {"meanlog", "sdlog"};
  static constexpr std::array<ParameterKind, 2> kinds = {location, positive};
  static constexpr bool positive_data = true;
  static constexpr auto lower = zero;
  static constexpr auto upper = plus_infinity;
  static auto distribution(Params p) {
    return bm::lognormal_distribution<double, Policy>(p[0], p[1]);
  }
  static double log_pdf(Params p, double y) {
    if (y == 0.0) return -inf;
    const double ly = std::log(y);
    const double z = (ly - p[0]) / p[1];
    return -0.5 * z * z - std::log(p[1]) - 0.5 * log_2pi - ly;
  }
  static ParameterEstimate mle(Data x, const FitOptions&) {
    const Moments ml = moments_of(detail::logs_of(x));
    return detail::closed_form({ml.mean, std::sqrt(ml.var)});
  }
  static std::vector<double> moments(Data x) {
    const Moments m = moments_of(x);
    const double cv2 = m.var / (m.mean * m.mean);
    const double s2 = std::log1p(cv2);  // as fitdistrplus's mme for "lnorm"
    return {std::log(m.mean) - 0.5 * s2, std::sqrt(s2)};
  }
};

struct Weibull {
  static constexpr std::string_view name = "weibull";
  static constexpr std::array<std::string_view, 2> names = {"shape", "scale"};
  static constexpr std::array<ParameterKind, 2> kinds = {positive, positive};
  static constexpr bool positive_data = true;
  static constexpr auto lower = zero;
  static constexpr auto upper = plus_infinity;
  static auto distribution(Params p) {
    return bm::weibull_distribution<double, Policy>(p[0], p[1]);
  }
  static double log_pdf(Params p, double y) {
    const double k = p[0], lambda = p[1];
    if (y == 0.0) {
      if (k < 1.0) return inf;
      return k == 1.0 ? -std::log(lambda) : -inf;
    }
    const double log_ratio = std::log(y / lambda);
    return std::log(k / lambda) + (k - 1.0) * log_ratio - std::exp(k * log_ratio);
  }
  static ParameterEstimate mle(Data x, const FitOptions& o) {
    const auto w =
        detail::weibull_shape(detail::logs_of(x), o.relative_tolerance, o.max_iterations);
    if (!w.root.converged) detail::not_converged(name, "shape equation", w.root.iterations);
    return {{w.shape, std::exp(w.log_scale)},
            {true, w.root.iterations,
             detail::converged_message(w.root.iterations, w.root.last_step, o.relative_tolerance)}};
  }
  static std::vector<double> moments(Data x) {
    // E X^2 / (E X)^2 = Gamma(1 + 2/k) / Gamma(1 + 1/k)^2 = 1 + cv^2, decreasing in k.
    const Moments m = moments_of(x);
    const double target = std::log1p(m.var / (m.mean * m.mean));
    const double u = detail::solve_bracketed(
        [target](double uu) {
          const double k = std::exp(uu);
          return bm::lgamma(1.0 + 2.0 / k) - 2.0 * bm::lgamma(1.0 + 1.0 / k) - target;
        },
        std::log(0.02), std::log(1e8), name, "no shape matches the coefficient of variation");
    const double k = std::exp(u);
    return {k, m.mean / bm::tgamma(1.0 + 1.0 / k)};
  }
};

struct Gamma {
  static constexpr std::string_view name = "gamma";
  static constexpr std::array<std::string_view, 2> names = {"shape", "scale"};
  static constexpr std::array<ParameterKind, 2> kinds = {positive, positive};
  static constexpr bool positive_data = true;
  static constexpr auto lower = zero;
  static constexpr auto upper = plus_infinity;
  static auto distribution(Params p) { return bm::gamma_distribution<double, Policy>(p[0], p[1]); }
  static double log_pdf(Params p, double y) {
    const double k = p[0], theta = p[1];
    if (y == 0.0) {
      if (k < 1.0) return inf;
      return k == 1.0 ? -std::log(theta) : -inf;
    }
    // boost::math::lgamma, not std::lgamma: glibc's lgamma writes the global signgam.
    return (k - 1.0) * std::log(y) - y / theta - bm::lgamma(k, Policy()) - k * std::log(theta);
  }
  /// Boost's gamma pdf returns 0 at y = 0 for every shape; the limit is +inf for shape < 1 and
  /// 1/scale for shape = 1, which the log density has.
  static double pdf(Params p, double y) {
    if (y == 0.0) return std::exp(log_pdf(p, y));
    return object_pdf<Gamma>(p, y);
  }
  /// The sum of log_pdf with the parameter-only terms (lgamma, k log theta) taken out of the
  /// loop: lgamma costs more than the rest of a term, and fits evaluate this many times.
  static double log_likelihood(const Distribution& dist, Data data) {
    const auto p = dist.parameters();
    const double offset = dist.family().traits().shifted() ? p[2] : 0.0;
    const double k = p[0], theta = p[1];
    double sum = 0.0;
    for (double x : data) {
      const double y = x - offset;
      if (!(y > 0.0) || std::isinf(y)) {
        const double lp = dist.log_pdf(x);  // the edge cases (y = 0, outside) as log_pdf has them
        if (lp == -inf || std::isnan(lp)) return lp;
        sum += lp + bm::lgamma(k, Policy()) + k * std::log(theta);
        continue;
      }
      sum += (k - 1.0) * std::log(y) - y / theta;
    }
    return sum - static_cast<double>(data.size()) * (bm::lgamma(k, Policy()) + k * std::log(theta));
  }
  static ParameterEstimate mle(Data x, const FitOptions& o) {
    const Moments m = moments_of(x);
    const double s = detail::gamma_log_ratio(x);
    if (!(s > 0.0)) {
      throw ComputationError(
          "fit: gamma: the data vary too little relative to their mean (log(mean) "
          "- mean(log x) = " +
          number_text(s) + ") to determine a shape");
    }
    const auto g = detail::gamma_shape(s, o.relative_tolerance, o.max_iterations);
    if (!g.root.converged) detail::not_converged(name, "shape equation", g.root.iterations);
    return {{g.shape, m.mean / g.shape},
            {true, g.root.iterations,
             detail::converged_message(g.root.iterations, g.root.last_step, o.relative_tolerance)}};
  }
  static std::vector<double> moments(Data x) {
    const Moments m = moments_of(x);
    return {m.mean * m.mean / m.var, m.var / m.mean};
  }
};

struct Exponential {
  static constexpr std::string_view name = "exponential";
  static constexpr std::array<std::string_view, 1> names = {"rate"};
  static constexpr std::array<ParameterKind, 1> kinds = {positive};
  static constexpr bool positive_data = true;
  static constexpr auto lower = zero;
  static constexpr auto upper = plus_infinity;
  static auto distribution(Params p) { return bm::exponential_distribution<double, Policy>(p[0]); }
  static double log_pdf(Params p, double y) { return std::log(p[0]) - p[0] * y; }
  static ParameterEstimate mle(Data x, const FitOptions&) {
    return detail::closed_form({1.0 / moments_of(x).mean});
  }
  static std::vector<double> moments(Data x) { return {1.0 / moments_of(x).mean}; }
};

// Standard logistic and Gumbel densities for the location-scale Newton solver.
double logistic_log_f(double w) {
  const double a = std::abs(w);
  return -a - 2.0 * std::log1p(std::exp(-a));
}
double logistic_psi1(double w) {
  return -std::tanh(0.5 * w);
}
double logistic_psi2(double w) {
  const double c = std::cosh(0.5 * w);
  return -0.5 / (c * c);
}
double gumbel_log_f(double w) {
  return -w - std::exp(-w);
}
double gumbel_psi1(double w) {
  return -1.0 + std::exp(-w);
}
double gumbel_psi2(double w) {
  return -std::exp(-w);
}
const detail::LogConcave logistic_density{logistic_log_f, logistic_psi1, logistic_psi2,
                                          std::sqrt(3.0) / std::numbers::pi, 0.0};
const detail::LogConcave gumbel_density{gumbel_log_f, gumbel_psi1, gumbel_psi2,
                                        std::sqrt(6.0) / std::numbers::pi,
                                        -detail::euler_gamma* std::sqrt(6.0) / std::numbers::pi};

struct Logistic {
  static constexpr std::string_view name = "logistic";
  static constexpr std::array<std::string_view, 2> names = {"location", "scale"};
  static constexpr std::array<ParameterKind, 2> kinds = {location, positive};
  static constexpr bool positive_data = false;
  static constexpr auto lower = minus_infinity;
  static constexpr auto upper = plus_infinity;
  static auto distribution(Params p) {
    return bm::logistic_distribution<double, Policy>(p[0], p[1]);
  }
  static double log_pdf(Params p, double y) {
    const double z = std::abs(y - p[0]) / p[1];  // the density is symmetric
    return -z - std::log(p[1]) - 2.0 * std::log1p(std::exp(-z));
  }
  static ParameterEstimate mle(Data x, const FitOptions& o) {
    return detail::location_scale_estimate(detail::fit_location_scale(x, logistic_density, name, o),
                                           o, false);
  }
  static std::vector<double> moments(Data x) {
    const Moments m = moments_of(x);
    return {m.mean, std::sqrt(m.var) * std::sqrt(3.0) / std::numbers::pi};
  }
};

struct Gumbel {
  static constexpr std::string_view name = "gumbel";
  static constexpr std::array<std::string_view, 2> names = {"location", "scale"};
  static constexpr std::array<ParameterKind, 2> kinds = {location, positive};
  static constexpr bool positive_data = false;
  static constexpr auto lower = minus_infinity;
  static constexpr auto upper = plus_infinity;
  static auto distribution(Params p) {
    return bm::extreme_value_distribution<double, Policy>(p[0], p[1]);
  }
  static double log_pdf(Params p, double y) {
    const double z = (y - p[0]) / p[1];
    return -std::log(p[1]) - z - std::exp(-z);
  }
  static ParameterEstimate mle(Data x, const FitOptions& o) {
    return detail::location_scale_estimate(detail::fit_location_scale(x, gumbel_density, name, o),
                                           o, false);
  }
  static std::vector<double> moments(Data x) {
    const Moments m = moments_of(x);
    const double beta = std::sqrt(m.var) * std::sqrt(6.0) / std::numbers::pi;
    return {m.mean - detail::euler_gamma * beta, beta};
  }
};

struct LogLogistic {
  static constexpr std::string_view name = "loglogistic";
  static constexpr std::array<std::string_view, 2> names = {"shape", "scale"};
  static constexpr std::array<ParameterKind, 2> kinds = {positive, positive};
  static constexpr bool positive_data = true;
  static constexpr auto lower = zero;
  static constexpr auto upper = plus_infinity;
  static auto distribution(Params p) { return LogLogisticDistribution{p[0], p[1]}; }
  static double log_pdf(Params p, double y) { return ll_log_pdf(distribution(p), y); }
  static ParameterEstimate mle(Data x, const FitOptions& o) {
    // log X ~ logistic(log scale, 1/shape); the Jacobian of the log does not involve the
    // parameters, so the logistic MLE of log x is the log-logistic MLE.
    const auto r =
        detail::fit_location_scale(detail::logs_of(x), logistic_density, Logistic::name, o);
    return detail::location_scale_estimate(r, o, true);
  }
  static std::vector<double> moments(Data x) {
    // With b = pi/shape: E X = scale b / sin b, E X^2 / (E X)^2 = tan(b) / b = 1 + cv^2
    // (finite variance needs shape > 2, i.e. b < pi/2, where tan(b)/b runs from 1 to inf).
    // Solved as tan(b)/b - 1 = cv^2, with the Taylor series b^2/3 + 2 b^4/15 + 17 b^6/315
    // for small b (error < b^8 / 20 < 1e-25 relative below 1e-3) where tan(b)/b - 1 cancels.
    const Moments m = moments_of(x);
    const double target = m.var / (m.mean * m.mean);
    auto excess = [](double bb) {
      if (bb < 1e-3) {
        const double b2 = bb * bb;
        return b2 * (1.0 / 3.0 + b2 * (2.0 / 15.0 + b2 * 17.0 / 315.0));
      }
      return std::tan(bb) / bb - 1.0;
    };
    const double b = detail::solve_bracketed([&](double bb) { return excess(bb) - target; }, 1e-150,
                                             0.5 * std::numbers::pi - 1e-12, name,
                                             "no shape matches the coefficient of variation");
    return {std::numbers::pi / b, m.mean * std::sin(b) / b};
  }
};

struct Rayleigh {
  static constexpr std::string_view name = "rayleigh";
  static constexpr std::array<std::string_view, 1> names = {"scale"};
  static constexpr std::array<ParameterKind, 1> kinds = {positive};
  static constexpr bool positive_data = true;
  static constexpr auto lower = zero;
  static constexpr auto upper = plus_infinity;
  static auto distribution(Params p) { return bm::rayleigh_distribution<double, Policy>(p[0]); }
  static double log_pdf(Params p, double y) {
    if (y == 0.0) return -inf;
    const double s = p[0];
    return std::log(y) - 2.0 * std::log(s) - y * y / (2.0 * s * s);
  }
  static ParameterEstimate mle(Data x, const FitOptions&) {
    double s2 = 0.0;
    for (double v : x) s2 += v * v;
    const double n = static_cast<double>(x.size());
    return detail::closed_form({std::sqrt(s2 / (2.0 * n))});  // scale^2 = sum x^2 / (2n)
  }
  static std::vector<double> moments(Data x) {
    return {moments_of(x).mean / std::sqrt(0.5 * std::numbers::pi)};
  }
};

struct InverseGaussian {
  static constexpr std::string_view name = "inverse_gaussian";
  static constexpr std::array<std::string_view, 2> names = {"mean", "shape"};
  static constexpr std::array<ParameterKind, 2> kinds = {positive, positive};
  static constexpr bool positive_data = true;
  static constexpr auto lower = zero;
  static constexpr auto upper = plus_infinity;
  static auto distribution(Params p) {
    // Boost's (mean, scale) is (mean, lambda): pdf = sqrt(scale/(2 pi x^3)) exp(...).
    return bm::inverse_gaussian_distribution<double, Policy>(p[0], p[1]);
  }
  static double log_pdf(Params p, double y) {
    if (y == 0.0) return -inf;
    const double mu = p[0], lambda = p[1];
    const double d = y - mu;
    return 0.5 * (std::log(lambda) - log_2pi - 3.0 * std::log(y)) -
           lambda * d * d / (2.0 * mu * mu * y);
  }
  /// Boost's pdf, sqrt(l/(2 pi x^3)) * exp(-l (x-m)^2/(2 m^2 x)), is inf * 0 = NaN for tiny
  /// x > 0; the log density is not.
  static double pdf(Params p, double y) { return std::exp(log_pdf(p, y)); }
  static ParameterEstimate mle(Data x, const FitOptions&) {
    const Moments m = moments_of(x);
    double s = 0.0;  // 1/lambda = mean(1/x - 1/mean)
    for (double v : x) s += 1.0 / v - 1.0 / m.mean;
    return detail::closed_form({m.mean, m.n / s});
  }
  static std::vector<double> moments(Data x) {
    const Moments m = moments_of(x);
    return {m.mean, m.mean * m.mean * m.mean / m.var};
  }
};

struct Uniform {
  static constexpr std::string_view name = "uniform";
  static constexpr std::array<std::string_view, 2> names = {"min", "max"};
  static constexpr std::array<ParameterKind, 2> kinds = {location, above_first};
  static constexpr bool positive_data = false;
  static double lower(Params p) { return p[0]; }
  static double upper(Params p) { return p[1]; }
  static auto distribution(Params p) {
    return bm::uniform_distribution<double, Policy>(p[0], p[1]);
  }
  static double log_pdf(Params p, double) { return -std::log(p[1] - p[0]); }
  static ParameterEstimate mle(Data x, const FitOptions&) {
    const Moments m = moments_of(x);
    return detail::closed_form({m.min, m.max});
  }
  static std::vector<double> moments(Data x) {
    const Moments m = moments_of(x);
    const double sd = std::sqrt(m.var);
    return {m.mean - std::sqrt(3.0) * sd, m.mean + std::sqrt(3.0) * sd};
  }
  static constexpr std::string_view standard_errors_undefined =
      "the support depends on the parameters (non-regular model)";
};

// The shifted families. Their profile likelihoods at a location tau (estimation.h, fit_shifted)
// fit the two-parameter family to y = x - tau.

struct Weibull3 : Weibull {
  static constexpr std::string_view name = "weibull3";
  static constexpr std::array<std::string_view, 3> names = {"shape", "scale", "location"};
  static constexpr std::array<ParameterKind, 3> kinds = {positive, positive, shift};
  static constexpr bool positive_data = false;
  static detail::Profile profile(Data x, double tau, double inner_tol, int max_iterations,
                                 double k_hint) {
    const auto s = detail::shifted_sample(x, tau);
    const double n = static_cast<double>(x.size());
    const auto w = detail::weibull_shape(s.ly, inner_tol, max_iterations, k_hint);
    const double k = w.shape, log_lambda = w.log_scale;
    double s_pow = 0.0;  // sum (y/lambda)^(k-1)
    for (double l : s.ly) s_pow += std::exp((k - 1.0) * (l - log_lambda));
    const double ll = n * std::log(k) - n * k * log_lambda + (k - 1.0) * s.sum_ly - n;
    const double slope = -(k - 1.0) * s.sum_inv + k / std::exp(log_lambda) * s_pow;
    return {ll, slope, {k, std::exp(log_lambda)}, w.root.converged};
  }
  static ParameterEstimate mle(Data x, const FitOptions& o) {
    return detail::fit_shifted({name, profile, true, true}, x, o);
  }
  static std::vector<double> moments(Data x) {
    // Skewness of the Weibull, a decreasing function of the shape from +inf (k -> 0) to about
    // -1.1395 (k -> inf).
    const Moments m = moments_of(x);
    const double sd = std::sqrt(m.var);
    auto skew_of = [](double k) {
      const double g1 = bm::tgamma(1.0 + 1.0 / k), g2 = bm::tgamma(1.0 + 2.0 / k),
                   g3 = bm::tgamma(1.0 + 3.0 / k);
      return (g3 - 3.0 * g1 * g2 + 2.0 * g1 * g1 * g1) / std::pow(g2 - g1 * g1, 1.5);
    };
    const double target = m.skew;
    const double u = detail::solve_bracketed(
        [&](double uu) { return skew_of(std::exp(uu)) - target; }, std::log(0.08), std::log(1e3),
        name, "sample skewness " + number_text(m.skew) + " is outside the Weibull range");
    const double k = std::exp(u);
    const double g1 = bm::tgamma(1.0 + 1.0 / k), g2 = bm::tgamma(1.0 + 2.0 / k);
    const double scale = sd / std::sqrt(g2 - g1 * g1);
    return {k, scale, m.mean - scale * g1};
  }
};

struct Lognormal3 : Lognormal {
  static constexpr std::string_view name = "lognormal3";
  static constexpr std::array<std::string_view, 3> names = {"meanlog", "sdlog", "location"};
  static constexpr std::array<ParameterKind, 3> kinds = {location, positive, shift};
  static constexpr bool positive_data = false;
  static detail::Profile profile(Data x, double tau, double, int, double) {
    const auto s = detail::shifted_sample(x, tau);
    const std::size_t count = x.size();
    const double n = static_cast<double>(count);
    const double mu = s.sum_ly / n;
    double ss = 0.0, s_term = 0.0;
    for (std::size_t i = 0; i < count; ++i) ss += (s.ly[i] - mu) * (s.ly[i] - mu);
    const double var = ss / n;
    for (std::size_t i = 0; i < count; ++i) s_term += (1.0 + (s.ly[i] - mu) / var) / s.y[i];
    const double sigma = std::sqrt(var);
    const double ll = -s.sum_ly - n * std::log(sigma) - 0.5 * n - 0.5 * n * log_2pi;
    return {ll, s_term, {mu, sigma}, var > 0.0};
  }
  static ParameterEstimate mle(Data x, const FitOptions& o) {
    return detail::fit_shifted({name, profile, false, false}, x, o);
  }
  static std::vector<double> moments(Data x) {
    // skewness (w + 2) sqrt(w - 1) with w = exp(sdlog^2); its inverse in closed form (the
    // real root of the cubic, e.g. Cohen & Whitten 1980): w = c + 1/c - 1 with
    // c^3 = 1 + g^2/2 + g sqrt(1 + g^2/4).
    const Moments m = moments_of(x);
    require_positive_skewness(name, m);
    const double g = m.skew;
    const double c = std::cbrt(1.0 + 0.5 * g * g + g * std::sqrt(1.0 + 0.25 * g * g));
    const double w = c + 1.0 / c - 1.0;
    const double meanlog = 0.5 * std::log(m.var / (w * (w - 1.0)));
    return {meanlog, std::sqrt(std::log(w)), m.mean - std::exp(meanlog) * std::sqrt(w)};
  }
};

struct Gamma3 : Gamma {
  static constexpr std::string_view name = "gamma3";
  static constexpr std::array<std::string_view, 3> names = {"shape", "scale", "location"};
  static constexpr std::array<ParameterKind, 3> kinds = {positive, positive, shift};
  static constexpr bool positive_data = false;
  static detail::Profile profile(Data x, double tau, double inner_tol, int max_iterations, double) {
    const auto s = detail::shifted_sample(x, tau);
    const double n = static_cast<double>(x.size());
    const auto g = detail::gamma_shape(detail::gamma_log_ratio(s.y), inner_tol, max_iterations);
    if (!g.root.converged) return {detail::nan, detail::nan, {}, false};
    const double k = g.shape, theta = s.sum_y / n / k;
    const double ll = (k - 1.0) * s.sum_ly - n * k - n * bm::lgamma(k) - n * k * std::log(theta);
    return {ll, -(k - 1.0) * s.sum_inv + n / theta, {k, theta}, g.root.converged};
  }
  static ParameterEstimate mle(Data x, const FitOptions& o) {
    return detail::fit_shifted({name, profile, false, true}, x, o);
  }
  static std::vector<double> moments(Data x) {
    // skewness 2/sqrt(k) (Johnson, Kotz & Balakrishnan vol. 1, ch. 17).
    const Moments m = moments_of(x);
    require_positive_skewness(name, m);
    const double k = 4.0 / (m.skew * m.skew);
    const double theta = std::sqrt(m.var) * m.skew / 2.0;
    return {k, theta, m.mean - k * theta};
  }
};

// ---------------------------------------------------------------------------------------------
// The table entry of a family type: its record.

template <class F>
constexpr FamilyTraits traits_of() {
  static_assert(F::names.size() == F::kinds.size(), "one kind per parameter");
  FamilyTraits t{};
  t.name = F::name;
  t.parameter_names = F::names;
  t.parameter_kinds = F::kinds;
  t.positive_data = F::positive_data;
  t.support_lower = F::lower;
  t.support_upper = F::upper;
  if constexpr (requires { F::pdf; }) {
    t.pdf = F::pdf;
  } else {
    t.pdf = object_pdf<F>;
  }
  t.log_pdf = F::log_pdf;
  t.cdf = object_cdf<F>;
  t.sf = object_sf<F>;
  t.quantile = object_quantile<F>;
  t.mean = object_mean<F>;
  t.sd = object_sd<F>;
  if constexpr (requires { F::log_likelihood; }) t.log_likelihood = F::log_likelihood;
  t.mle = F::mle;
  t.moments = F::moments;
  if constexpr (requires { F::standard_errors_undefined; }) {
    t.standard_errors_undefined = F::standard_errors_undefined;
  }
  return t;
}

}  // namespace

namespace detail {
constexpr FamilyTraits normal_family = traits_of<Normal>();
constexpr FamilyTraits lognormal_family = traits_of<Lognormal>();
constexpr FamilyTraits weibull_family = traits_of<Weibull>();
constexpr FamilyTraits gamma_family = traits_of<Gamma>();
constexpr FamilyTraits exponential_family = traits_of<Exponential>();
constexpr FamilyTraits logistic_family = traits_of<Logistic>();
constexpr FamilyTraits gumbel_family = traits_of<Gumbel>();
constexpr FamilyTraits loglogistic_family = traits_of<LogLogistic>();
constexpr FamilyTraits rayleigh_family = traits_of<Rayleigh>();
constexpr FamilyTraits inverse_gaussian_family = traits_of<InverseGaussian>();
constexpr FamilyTraits uniform_family = traits_of<Uniform>();
constexpr FamilyTraits weibull3_family = traits_of<Weibull3>();
constexpr FamilyTraits lognormal3_family = traits_of<Lognormal3>();
constexpr FamilyTraits gamma3_family = traits_of<Gamma3>();
}  // namespace detail

namespace {
constexpr std::array<Family, 14> families = {
    Family::normal,      Family::lognormal,        Family::weibull, Family::gamma,
    Family::exponential, Family::logistic,         Family::gumbel,  Family::loglogistic,
    Family::rayleigh,    Family::inverse_gaussian, Family::uniform, Family::weibull3,
    Family::lognormal3,  Family::gamma3,
};
}  // namespace

std::span<const Family> all_families() {
  return families;
}

std::string_view to_string(Family family) {
  return family.traits().name;
}

std::string family_names(std::string_view separator) {
  std::string out;
  for (const Family f : families) {
    if (!out.empty()) out += separator;
    out += to_string(f);
  }
  return out;
}

Family parse_family(std::string_view name) {
  for (const Family f : families) {
    if (to_string(f) == name) return f;
  }
  throw InputError("parse_family: unknown distribution '" + std::string(name) +
                   "', expected one of: " + family_names());
}

std::span<const std::string_view> parameter_names(Family family) {
  return family.traits().parameter_names;
}

std::size_t parameter_count(Family family) {
  return family.traits().parameter_names.size();
}

bool requires_positive_data(Family family) {
  return family.traits().positive_data;
}

}  // namespace mixlab::stats
