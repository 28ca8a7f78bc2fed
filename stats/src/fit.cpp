// Estimation for the families of distribution.h: maximum likelihood (closed forms, 1-D and 2-D
// Newton solvers with safeguards, profile likelihood for the shifted families), the method of
// moments, standard errors from the observed information, parametric-bootstrap intervals.
//
// Where a sufficient statistic exists the solvers iterate on it (the gamma shape equation uses
// only mean(x) and mean(log x)); the Weibull, logistic and Gumbel equations have none, so each of
// their Newton steps is one O(n) pass over precomputed logs or standardised values.
#include "mixlab/stats/fit.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>
#include <boost/math/tools/roots.hpp>

#include "mixlab/stats/errors.h"
#include "mixlab/stats/quantile.h"
#include "number_text.h"

namespace mixlab::stats {
namespace {

using detail::number_text;
constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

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

Moments moments_of(std::span<const double> x) {
  Moments m;
  m.n = static_cast<double>(x.size());
  double sum = 0.0;
  for (double v : x) sum += v;
  m.mean = sum / m.n;
  double s2 = 0.0, s3 = 0.0;  // two-pass: no cancellation from sum(x^2) - n mean^2
  for (double v : x) {
    const double d = v - m.mean;
    s2 += d * d;
    s3 += d * d * d;
  }
  m.var = s2 / m.n;
  m.skew = m.var > 0.0 ? (s3 / m.n) / std::pow(m.var, 1.5) : 0.0;
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  m.min = *lo;
  m.max = *hi;
  return m;
}

std::vector<double> logs_of(std::span<const double> x) {
  std::vector<double> out(x.size());
  std::transform(x.begin(), x.end(), out.begin(), [](double v) { return std::log(v); });
  return out;
}

bool is_location_like(Family family, std::size_t index) {
  switch (family) {
    case Family::normal:
    case Family::lognormal:
    case Family::logistic:
    case Family::gumbel:
    case Family::lognormal3:
      return index == 0 || index == 2;
    case Family::weibull3:
    case Family::gamma3:
      return index == 2;
    case Family::uniform:
      return true;
    default:
      return false;
  }
}

/// Largest relative change between two parameter vectors. A location-like parameter (which may
/// be near zero) is measured relative to max(|value|, reference scale) instead of |value|.
double relative_change(Family family, const std::vector<double>& a, const std::vector<double>& b,
                       double reference_scale) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    double denom = std::abs(b[i]);
    if (is_location_like(family, i)) denom = std::max(denom, reference_scale);
    worst = std::max(worst, std::abs(b[i] - a[i]) / denom);
  }
  return worst;
}

// ---------------------------------------------------------------------------------------------
// A safeguarded Newton iteration for a monotone function of one variable.

struct RootOutcome {
  double x = 0.0;
  int iterations = 0;
  bool converged = false;
  double last_step = 0.0;
};

/// Solves f(u) = 0 for a strictly monotone f given as (value, derivative). For a monotone f the
/// Newton step -f/f' always points towards the root, so the iteration keeps the tightest bracket
/// [lo, hi] its own evaluations have shown, limits a step to 2 in u (callers pass u = log of a
/// positive parameter: at most a factor e^2 per step, which keeps a poor start from jumping into
/// overflow), and bisects whenever a step would land outside the bracket. Stops when |step| <=
/// tol, a relative tolerance on the parameter. No evaluations are spent on bracketing in advance:
/// warm-started solves (the profile search) converge in two or three passes over the data.
RootOutcome monotone_newton(const std::function<std::pair<double, double>(double)>& f, double u0,
                            double tol, int max_iterations) {
  constexpr double max_step = 2.0;
  RootOutcome out;
  double lo = -inf, hi = inf;
  double u = u0;
  for (int it = 1; it <= max_iterations; ++it) {
    const auto [v, d] = f(u);
    out.iterations = it;
    if (!std::isfinite(v) || !std::isfinite(d) || d == 0.0) {
      // Outside the range where f can be evaluated: retreat into the known bracket if there is
      // one, else give up (reported as non-convergence by the caller).
      if (!std::isfinite(lo) || !std::isfinite(hi)) return out;
      u = 0.5 * (lo + hi);
      continue;
    }
    if (v == 0.0) return {u, it, true, 0.0};
    const bool root_above = (v < 0.0) == (d > 0.0);
    if (root_above)
      lo = u;
    else
      hi = u;
    double next = u + std::clamp(-v / d, -max_step, max_step);
    if (!(next > lo && next < hi)) {
      if (std::isfinite(lo) && std::isfinite(hi)) next = 0.5 * (lo + hi);
    }
    const double step = std::abs(next - u);
    u = next;
    out.last_step = step;
    if (step <= tol) {
      out.x = u;
      out.converged = true;
      return out;
    }
  }
  out.x = u;
  return out;
}

std::string converged_message(int iterations, double step, double tol) {
  return "converged: relative step " + number_text(step) + " <= " + number_text(tol) + " after " +
         std::to_string(iterations) + " iterations";
}

[[noreturn]] void not_converged(Family family, const std::string& what, int iterations) {
  throw ComputationError("fit: " + std::string(to_string(family)) + " " + what +
                         " did not converge in " + std::to_string(iterations) + " iterations");
}

// ---------------------------------------------------------------------------------------------
// Two-parameter maximum likelihood, each returning parameters in constructor order.

struct Estimate {
  std::vector<double> parameters;
  FitSummary summary;
};

/// Weibull shape from the profile equation (Cohen 1965; e.g. Lawless, Statistical Models and
/// Methods for Lifetime Data, eq. 4.2.2):
///   g(k) = sum x^k log x / sum x^k - 1/k - mean(log x) = 0,   scale = (mean x^k)^(1/k).
/// g is increasing in k with one root. Solved in u = log k; x^k is formed as exp(k (log x -
/// max log x)) so that no power overflows.
struct WeibullShape {
  double shape;
  double log_scale;
  RootOutcome root;
};
WeibullShape weibull_shape(std::span<const double> log_x, double tol, int max_iterations,
                           double k_start = nan) {
  const double n = static_cast<double>(log_x.size());
  double mean_l = 0.0, max_l = -inf;
  for (double l : log_x) {
    mean_l += l;
    max_l = std::max(max_l, l);
  }
  mean_l /= n;
  double var_l = 0.0;
  for (double l : log_x) var_l += (l - mean_l) * (l - mean_l);
  var_l /= n;
  // Start: log X is (min) Gumbel with sd pi / (k sqrt 6), so k ~ 1.2825 / sd(log x).
  const double k0 = std::isfinite(k_start) ? k_start : std::numbers::pi / std::sqrt(6.0 * var_l);
  auto g = [&](double u) -> std::pair<double, double> {
    const double k = std::exp(u);
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    for (double l : log_x) {
      const double d = l - mean_l;
      const double t = std::exp(k * (l - max_l));
      s0 += t;
      s1 += t * d;
      s2 += t * d * d;
    }
    const double r1 = s1 / s0;
    const double value = r1 - 1.0 / k;
    const double slope = (s2 / s0 - r1 * r1) + 1.0 / (k * k);
    return {value, slope * k};
  };
  const RootOutcome root = monotone_newton(g, std::log(k0), tol, max_iterations);
  const double k = std::exp(root.x);
  double s0 = 0.0;
  for (double l : log_x) s0 += std::exp(k * (l - max_l));
  return {k, max_l + (std::log(s0) - std::log(n)) / k, root};
}

/// Gamma shape from log k - digamma(k) = log(mean x) - mean(log x) =: s > 0 (e.g. Johnson, Kotz
/// & Balakrishnan vol. 1, eq. 17.41; Minka 2002 for the start). The left side decreases in k, so
/// one root; Newton in u = log k with trigamma, on the two sufficient statistics only.
struct GammaShape {
  double shape;
  RootOutcome root;
};
/// log1p(t) - t, which for small |t| is -t^2/2 + ... and would lose its digits to cancellation.
double log1p_minus_t(double t) {
  if (std::abs(t) < 1e-3) {  // Taylor series; the first omitted term is < 1e-21 relative
    return t * t * (-1.0 / 2 + t * (1.0 / 3 + t * (-1.0 / 4 + t * (1.0 / 5 + t * (-1.0 / 6)))));
  }
  return std::log1p(t) - t;
}

/// s = log(mean y) - mean(log y) >= 0, the gamma shape equation's statistic. For nearly constant
/// data s ~ cv^2/2 is far below the rounding of log(mean), so it is formed from the deviations
/// d = y - m about the computed mean m: s = -mean(log1p(d/m) - d/m) exactly (the mean(d)/m term
/// corrects for the rounding of m itself), and each term is accurate to a few ulp.
double gamma_log_ratio(std::span<const double> y) {
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  double sum = 0.0;
  for (double v : y) sum += log1p_minus_t((v - mean) / mean);
  return -sum / static_cast<double>(y.size());
}

GammaShape gamma_shape(double s, double tol, int max_iterations) {
  if (!(s > 0.0) || !std::isfinite(s)) return {nan, RootOutcome{}};  // the caller reports it
  const double k0 = (3.0 - s + std::sqrt((s - 3.0) * (s - 3.0) + 24.0 * s)) / (12.0 * s);
  auto f = [s](double u) -> std::pair<double, double> {
    const double k = std::exp(u);
    if (k >= 20.0) {
      // For large k, log k - digamma(k) ~ 1/(2k) is far smaller than log k, and the difference
      // of the two would keep only a few digits (nearly constant data give k ~ 1e10). The
      // asymptotic series 1/(2k) + sum B_2j / (2j k^2j) (Abramowitz & Stegun 6.3.18), truncated
      // after k^-10, is accurate to ~1e-16 relative here; its derivative term by term.
      const double r = 1.0 / k, r2 = r * r;
      const double a =
          0.5 * r +
          r2 * (1.0 / 12 + r2 * (-1.0 / 120 + r2 * (1.0 / 252 + r2 * (-1.0 / 240 + r2 / 132))));
      const double da_dk =
          -0.5 * r2 -
          r2 * r *
              (1.0 / 6 + r2 * (-1.0 / 30 + r2 * (1.0 / 42 + r2 * (-1.0 / 30 + r2 * 5.0 / 66))));
      return {a - s, k * da_dk};
    }
    return {u - boost::math::digamma(k) - s, 1.0 - k * boost::math::trigamma(k)};
  };
  const RootOutcome root = monotone_newton(f, std::log(k0), tol, max_iterations);
  return {std::exp(root.x), root};
}

Estimate fit_weibull(std::span<const double> x, const FitOptions& o) {
  const auto lx = logs_of(x);
  const auto w = weibull_shape(lx, o.relative_tolerance, o.max_iterations);
  if (!w.root.converged) not_converged(Family::weibull, "shape equation", w.root.iterations);
  return {{w.shape, std::exp(w.log_scale)},
          {true, w.root.iterations,
           converged_message(w.root.iterations, w.root.last_step, o.relative_tolerance)}};
}

Estimate fit_gamma(std::span<const double> x, const FitOptions& o) {
  const Moments m = moments_of(x);
  const double s = gamma_log_ratio(x);
  if (!(s > 0.0)) {
    throw ComputationError(
        "fit: gamma: the data vary too little relative to their mean (log(mean) "
        "- mean(log x) = " +
        number_text(s) + ") to determine a shape");
  }
  const auto g = gamma_shape(s, o.relative_tolerance, o.max_iterations);
  if (!g.root.converged) not_converged(Family::gamma, "shape equation", g.root.iterations);
  return {{g.shape, m.mean / g.shape},
          {true, g.root.iterations,
           converged_message(g.root.iterations, g.root.last_step, o.relative_tolerance)}};
}

/// A location-scale family with log-concave standard density f0, fitted by Newton's method in
/// (a, b) = (1/scale, location/scale). There log L = sum log f0(a z_i - b) + n log a is jointly
/// concave (a sum of concave functions of affine maps, plus log a), so Newton with a backtracking
/// line search converges from any start (Boyd & Vandenberghe, Convex Optimization, 9.5).
/// z are the data standardised by their mean and sd, which makes the Hessian well scaled; the
/// result is transformed back.
struct LogConcave {
  double (*log_f)(double);  // log f0(w)
  double (*psi1)(double);   // d/dw log f0
  double (*psi2)(double);   // d2/dw2 log f0 (< 0)
  double start_scale;       // standardised-units start: sd of the standard member
  double start_location;
};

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

constexpr double euler_gamma = 0.57721566490153286061;

struct LocationScale {
  double location;
  double scale;
  int iterations;
  double last_change;
};

LocationScale fit_location_scale(std::span<const double> x, const LogConcave& fam, Family family,
                                 const FitOptions& o) {
  const Moments m = moments_of(x);
  const double c = m.mean, d = std::sqrt(m.var);
  std::vector<double> z(x.size());
  std::transform(x.begin(), x.end(), z.begin(), [c, d](double v) { return (v - c) / d; });
  const double n = m.n;
  auto loglik = [&](double a, double b) {
    double s = n * std::log(a);
    for (double zi : z) s += fam.log_f(a * zi - b);
    return s;
  };
  double a = 1.0 / fam.start_scale, b = fam.start_location / fam.start_scale;
  double l = loglik(a, b);
  for (int it = 1; it <= o.max_iterations; ++it) {
    double ga = n / a, gb = 0.0, haa = -n / (a * a), hab = 0.0, hbb = 0.0;
    for (double zi : z) {
      const double w = a * zi - b;
      const double p1 = fam.psi1(w), p2 = fam.psi2(w);
      ga += p1 * zi;
      gb -= p1;
      haa += p2 * zi * zi;
      hab -= p2 * zi;
      hbb += p2;
    }
    const double det = haa * hbb - hab * hab;  // > 0: H is negative definite
    double da = -(hbb * ga - hab * gb) / det;
    double db = -(-hab * ga + haa * gb) / det;
    double t = 1.0;
    double a1 = a, b1 = b, l1 = l;
    for (int half = 0; half < 60; ++half, t *= 0.5) {
      a1 = a + t * da;
      b1 = b + t * db;
      if (!(a1 > 0.0)) continue;
      l1 = loglik(a1, b1);
      // Accept an ascent step; at the optimum, differences at rounding level are accepted too.
      if (l1 >= l - 1e-14 * std::abs(l)) break;
    }
    const std::vector<double> before = {c + d * b / a, d / a};
    const std::vector<double> after = {c + d * b1 / a1, d / a1};
    const double change = relative_change(family, before, after, after[1]);
    a = a1;
    b = b1;
    l = l1;
    if (change <= o.relative_tolerance) return {after[0], after[1], it, change};
  }
  not_converged(family, "Newton iteration", o.max_iterations);
}

Estimate location_scale_estimate(const LocationScale& r, const FitOptions& o, bool on_log_scale) {
  FitSummary s{true, r.iterations,
               converged_message(r.iterations, r.last_change, o.relative_tolerance)};
  if (on_log_scale) return {{1.0 / r.scale, std::exp(r.location)}, s};  // loglogistic
  return {{r.location, r.scale}, s};
}

const LogConcave logistic_family{logistic_log_f, logistic_psi1, logistic_psi2,
                                 std::sqrt(3.0) / std::numbers::pi, 0.0};
const LogConcave gumbel_family{gumbel_log_f, gumbel_psi1, gumbel_psi2,
                               std::sqrt(6.0) / std::numbers::pi,
                               -euler_gamma* std::sqrt(6.0) / std::numbers::pi};

// ---------------------------------------------------------------------------------------------
// Three-parameter (shifted) families: profile likelihood over the location tau < min(x).
//
// For a fixed tau the base family is fitted to y = x - tau (closed form or the 1-D solvers
// above), giving the profile log-likelihood P(tau) and, by the envelope theorem, its slope
// dP/dtau = d log L / d tau at the inner estimate. The location is scanned on a logarithmic grid
// of gaps min(x) - tau from 1e-8 to 1e3 times the data range (beyond that the shifted family
// is numerically its tau -> -inf limit, e.g. the normal for gamma3 and lognormal3); the best
// interior local maximum is refined by solving dP/dtau = 0 (TOMS 748 on log gap). No interior
// maximum means the likelihood keeps rising towards a boundary, tau -> min(x) or tau -> -inf: that
// is reported as a failed fit (ComputationError), not as an estimate.

struct Profile {
  double loglik;             // P(tau)
  double slope;              // dP/dtau
  std::vector<double> base;  // inner estimate (two parameters)
  bool ok;
};

constexpr double log_2pi = 1.8378770664093454836;

Profile profile_at(Family family, std::span<const double> x, double tau, double inner_tol,
                   int max_iterations, double k_hint) {
  const std::size_t count = x.size();
  const double n = static_cast<double>(count);
  std::vector<double> y(count), ly(count);
  double sum_y = 0.0, sum_ly = 0.0, sum_inv = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    y[i] = x[i] - tau;
    ly[i] = std::log(y[i]);
    sum_y += y[i];
    sum_ly += ly[i];
    sum_inv += 1.0 / y[i];
  }
  switch (family) {
    case Family::lognormal3: {
      const double mu = sum_ly / n;
      double ss = 0.0, s_term = 0.0;
      for (std::size_t i = 0; i < count; ++i) ss += (ly[i] - mu) * (ly[i] - mu);
      const double var = ss / n;
      for (std::size_t i = 0; i < count; ++i) s_term += (1.0 + (ly[i] - mu) / var) / y[i];
      const double sigma = std::sqrt(var);
      const double ll = -sum_ly - n * std::log(sigma) - 0.5 * n - 0.5 * n * log_2pi;
      return {ll, s_term, {mu, sigma}, var > 0.0};
    }
    case Family::gamma3: {
      const auto g = gamma_shape(gamma_log_ratio(y), inner_tol, max_iterations);
      if (!g.root.converged) return {nan, nan, {}, false};
      const double k = g.shape, theta = sum_y / n / k;
      const double ll =
          (k - 1.0) * sum_ly - n * k - n * boost::math::lgamma(k) - n * k * std::log(theta);
      return {ll, -(k - 1.0) * sum_inv + n / theta, {k, theta}, g.root.converged};
    }
    case Family::weibull3: {
      const auto w = weibull_shape(ly, inner_tol, max_iterations, k_hint);
      const double k = w.shape, log_lambda = w.log_scale;
      double s_pow = 0.0;  // sum (y/lambda)^(k-1)
      for (double l : ly) s_pow += std::exp((k - 1.0) * (l - log_lambda));
      const double ll = n * std::log(k) - n * k * log_lambda + (k - 1.0) * sum_ly - n;
      const double slope = -(k - 1.0) * sum_inv + k / std::exp(log_lambda) * s_pow;
      return {ll, slope, {k, std::exp(log_lambda)}, w.root.converged};
    }
    default:
      break;
  }
  return {nan, nan, {}, false};
}

Estimate fit_shifted(Family family, std::span<const double> x, const FitOptions& o) {
  const Moments m = moments_of(x);
  const double range = m.max - m.min;
  const double inner_tol = std::min(o.relative_tolerance, 1e-14);
  // Grid in t = log(gap / range), gap = min(x) - tau.
  const double t_lo = std::log(1e-8), t_hi = std::log(1e3);
  const int grid = 24;
  std::vector<double> ts(grid), ps(grid);
  double k_hint = nan;
  for (int j = grid - 1; j >= 0; --j) {  // from far to near: shapes vary smoothly, warm starts
    ts[j] = t_lo + (t_hi - t_lo) * j / (grid - 1);
    const double tau = m.min - range * std::exp(ts[j]);
    const Profile p = profile_at(family, x, tau, inner_tol, o.max_iterations, k_hint);
    ps[j] = p.ok && std::isfinite(p.loglik) ? p.loglik : -inf;
    if (p.ok && family == Family::weibull3) k_hint = p.base[0];
  }
  int best = -1;
  for (int j = 1; j + 1 < grid; ++j) {
    if (std::isfinite(ps[j]) && ps[j] >= ps[j - 1] && ps[j] >= ps[j + 1] &&
        (best < 0 || ps[j] > ps[best])) {
      best = j;
    }
  }
  const std::string name(to_string(family));
  if (best < 0) {
    const bool near = ps[0] >= ps[grid - 1];
    throw ComputationError(
        "fit: " + name + " has no interior likelihood maximum: the profile likelihood rises " +
        (near ? "as the location approaches min(x) = " + number_text(m.min) +
                    " (a boundary: no finite maximum inside the parameter space)"
              : std::string("as the location goes to -inf (towards a two-parameter limit: the "
                            "normal for gamma3 and lognormal3, the smallest-extreme-value "
                            "distribution for weibull3)")));
  }
  // dP/dt = dP/dtau * dtau/dt = -gap * dP/dtau.
  int evaluations = 0;
  auto dpdt = [&](double t) {
    ++evaluations;
    const double gap = range * std::exp(t);
    const Profile p = profile_at(family, x, m.min - gap, inner_tol, o.max_iterations, k_hint);
    if (!p.ok) throw ComputationError("fit: " + name + " inner fit failed in the profile search");
    return -gap * p.slope;
  };
  double a = ts[best - 1], b = ts[best + 1];
  double fa = dpdt(a), fb = dpdt(b);
  if (!(fa > 0.0 && fb < 0.0)) {
    throw ComputationError("fit: " + name +
                           " profile likelihood slope does not change sign "
                           "around its maximum; cannot locate the location parameter");
  }
  // Tolerance on t (log gap) of 1e-3 * relative_tolerance: the location's error is then far
  // below relative_tolerance of max(|tau|, gap), and shape and scale follow it smoothly.
  const double t_tol = 1e-3 * o.relative_tolerance;
  std::uintmax_t max_iter = static_cast<std::uintmax_t>(o.max_iterations);
  const auto [r_lo, r_hi] = boost::math::tools::toms748_solve(
      dpdt, a, b, fa, fb, [t_tol](double u, double v) { return std::abs(v - u) <= t_tol; },
      max_iter);
  if (std::abs(r_hi - r_lo) > t_tol) not_converged(family, "profile search", evaluations);
  const double t = 0.5 * (r_lo + r_hi);
  const double gap = range * std::exp(t);
  const double tau = m.min - gap;
  const Profile p = profile_at(family, x, tau, inner_tol, o.max_iterations, k_hint);
  if (!p.ok) not_converged(family, "inner fit at the profile optimum", o.max_iterations);
  std::string message = "converged: profile likelihood over the location, |d log gap| " +
                        number_text(std::abs(r_hi - r_lo)) + " <= " + number_text(t_tol) +
                        " after " + std::to_string(static_cast<int>(max_iter)) + " root iterations";
  if (ps[0] > p.loglik) {
    message += "; local maximum: the likelihood is larger still as location -> min(x)";
  }
  if ((family == Family::weibull3 || family == Family::gamma3) && p.base[0] <= 2.0) {
    message +=
        "; shape <= 2: the maximum likelihood estimator is not regular (Smith 1985), "
        "standard errors are unreliable";
  }
  return {{p.base[0], p.base[1], tau}, {true, static_cast<int>(max_iter), message}};
}

// ---------------------------------------------------------------------------------------------
// Maximum likelihood dispatch

Estimate closed_form(std::vector<double> parameters) {
  return {std::move(parameters), {true, 0, "closed form"}};
}

Estimate fit_mle(Family family, std::span<const double> x, const FitOptions& o) {
  const Moments m = moments_of(x);
  switch (family) {
    case Family::normal:
      return closed_form({m.mean, std::sqrt(m.var)});  // sd divides by n
    case Family::lognormal: {
      const auto lx = logs_of(x);
      const Moments ml = moments_of(lx);
      return closed_form({ml.mean, std::sqrt(ml.var)});
    }
    case Family::exponential:
      return closed_form({1.0 / m.mean});
    case Family::rayleigh: {
      double s2 = 0.0;
      for (double v : x) s2 += v * v;
      return closed_form({std::sqrt(s2 / (2.0 * m.n))});  // scale^2 = sum x^2 / (2n)
    }
    case Family::inverse_gaussian: {
      double s = 0.0;  // 1/lambda = mean(1/x - 1/mean)
      for (double v : x) s += 1.0 / v - 1.0 / m.mean;
      return closed_form({m.mean, m.n / s});
    }
    case Family::uniform:
      return closed_form({m.min, m.max});
    case Family::weibull:
      return fit_weibull(x, o);
    case Family::gamma:
      return fit_gamma(x, o);
    case Family::logistic:
      return location_scale_estimate(fit_location_scale(x, logistic_family, family, o), o, false);
    case Family::gumbel:
      return location_scale_estimate(fit_location_scale(x, gumbel_family, family, o), o, false);
    case Family::loglogistic: {
      // log X ~ logistic(log scale, 1/shape); the Jacobian of the log does not involve the
      // parameters, so the logistic MLE of log x is the log-logistic MLE.
      const auto lx = logs_of(x);
      const auto r = fit_location_scale(lx, logistic_family, Family::logistic, o);
      return location_scale_estimate(r, o, true);
    }
    case Family::weibull3:
    case Family::lognormal3:
    case Family::gamma3:
      return fit_shifted(family, x, o);
  }
  throw InputError("fit: unknown family");
}

// ---------------------------------------------------------------------------------------------
// Method of moments

double solve_bracketed(const std::function<double(double)>& f, double lo, double hi, Family family,
                       const std::string& what) {
  const double flo = f(lo), fhi = f(hi);
  if (!(flo * fhi < 0.0)) {
    throw ComputationError("fit: " + std::string(to_string(family)) +
                           " method of moments: " + what);
  }
  std::uintmax_t it = 200;
  const auto [a, b] = boost::math::tools::toms748_solve(
      f, lo, hi, flo, fhi, boost::math::tools::eps_tolerance<double>(52), it);
  return 0.5 * (a + b);
}

Estimate fit_moments(Family family, std::span<const double> x) {
  const Moments m = moments_of(x);
  const double sd = std::sqrt(m.var);
  const double cv2 = m.var / (m.mean * m.mean);
  FitSummary s{true, 0, "method of moments (mean, variance dividing by n"};
  s.message +=
      (family == Family::weibull3 || family == Family::lognormal3 || family == Family::gamma3)
          ? ", skewness m3/m2^1.5)"
          : ")";
  auto est = [&s](std::vector<double> p) { return Estimate{std::move(p), s}; };
  using boost::math::lgamma;
  using boost::math::tgamma;
  switch (family) {
    case Family::normal:
      return est({m.mean, sd});
    case Family::lognormal: {
      const double s2 = std::log1p(cv2);  // as fitdistrplus's mme for "lnorm"
      return est({std::log(m.mean) - 0.5 * s2, std::sqrt(s2)});
    }
    case Family::exponential:
      return est({1.0 / m.mean});
    case Family::rayleigh:
      return est({m.mean / std::sqrt(0.5 * std::numbers::pi)});
    case Family::inverse_gaussian:
      return est({m.mean, m.mean * m.mean * m.mean / m.var});
    case Family::uniform:
      return est({m.mean - std::sqrt(3.0) * sd, m.mean + std::sqrt(3.0) * sd});
    case Family::logistic:
      return est({m.mean, sd * std::sqrt(3.0) / std::numbers::pi});
    case Family::gumbel: {
      const double beta = sd * std::sqrt(6.0) / std::numbers::pi;
      return est({m.mean - euler_gamma * beta, beta});
    }
    case Family::gamma:
      return est({m.mean * m.mean / m.var, m.var / m.mean});
    case Family::weibull: {
      // E X^2 / (E X)^2 = Gamma(1 + 2/k) / Gamma(1 + 1/k)^2 = 1 + cv^2, decreasing in k.
      const double target = std::log1p(cv2);
      const double u = solve_bracketed(
          [target](double uu) {
            const double k = std::exp(uu);
            return lgamma(1.0 + 2.0 / k) - 2.0 * lgamma(1.0 + 1.0 / k) - target;
          },
          std::log(0.02), std::log(1e8), family, "no shape matches the coefficient of variation");
      const double k = std::exp(u);
      return est({k, m.mean / tgamma(1.0 + 1.0 / k)});
    }
    case Family::loglogistic: {
      // With b = pi/shape: E X = scale b / sin b, E X^2 / (E X)^2 = tan(b) / b = 1 + cv^2
      // (finite variance needs shape > 2, i.e. b < pi/2, where tan(b)/b runs from 1 to inf).
      // Solved as tan(b)/b - 1 = cv^2, with the Taylor series b^2/3 + 2 b^4/15 + 17 b^6/315
      // for small b (error < b^8 / 20 < 1e-25 relative below 1e-3) where tan(b)/b - 1 cancels.
      const double target = cv2;
      auto excess = [](double bb) {
        if (bb < 1e-3) {
          const double b2 = bb * bb;
          return b2 * (1.0 / 3.0 + b2 * (2.0 / 15.0 + b2 * 17.0 / 315.0));
        }
        return std::tan(bb) / bb - 1.0;
      };
      const double b = solve_bracketed([&](double bb) { return excess(bb) - target; }, 1e-150,
                                       0.5 * std::numbers::pi - 1e-12, family,
                                       "no shape matches the coefficient of variation");
      return est({std::numbers::pi / b, m.mean * std::sin(b) / b});
    }
    case Family::gamma3: {
      // skewness 2/sqrt(k) (Johnson, Kotz & Balakrishnan vol. 1, ch. 17).
      if (!(m.skew > 0.0)) {
        throw ComputationError(
            "fit: gamma3 method of moments needs positive skewness, the data "
            "have " +
            number_text(m.skew));
      }
      const double k = 4.0 / (m.skew * m.skew);
      const double theta = sd * m.skew / 2.0;
      return est({k, theta, m.mean - k * theta});
    }
    case Family::lognormal3: {
      // skewness (w + 2) sqrt(w - 1) with w = exp(sdlog^2); its inverse in closed form (the
      // real root of the cubic, e.g. Cohen & Whitten 1980): w = c + 1/c - 1 with
      // c^3 = 1 + g^2/2 + g sqrt(1 + g^2/4).
      if (!(m.skew > 0.0)) {
        throw ComputationError(
            "fit: lognormal3 method of moments needs positive skewness, the "
            "data have " +
            number_text(m.skew));
      }
      const double g = m.skew;
      const double c = std::cbrt(1.0 + 0.5 * g * g + g * std::sqrt(1.0 + 0.25 * g * g));
      const double w = c + 1.0 / c - 1.0;
      const double meanlog = 0.5 * std::log(m.var / (w * (w - 1.0)));
      return est({meanlog, std::sqrt(std::log(w)), m.mean - std::exp(meanlog) * std::sqrt(w)});
    }
    case Family::weibull3: {
      // Skewness of the Weibull, a decreasing function of the shape from +inf (k -> 0) to about
      // -1.1395 (k -> inf).
      auto skew_of = [](double k) {
        const double g1 = tgamma(1.0 + 1.0 / k), g2 = tgamma(1.0 + 2.0 / k),
                     g3 = tgamma(1.0 + 3.0 / k);
        return (g3 - 3.0 * g1 * g2 + 2.0 * g1 * g1 * g1) / std::pow(g2 - g1 * g1, 1.5);
      };
      const double target = m.skew;
      const double u = solve_bracketed(
          [&](double uu) { return skew_of(std::exp(uu)) - target; }, std::log(0.08), std::log(1e3),
          family, "sample skewness " + number_text(m.skew) + " is outside the Weibull range");
      const double k = std::exp(u);
      const double g1 = tgamma(1.0 + 1.0 / k), g2 = tgamma(1.0 + 2.0 / k);
      const double scale = sd / std::sqrt(g2 - g1 * g1);
      return est({k, scale, m.mean - scale * g1});
    }
  }
  throw InputError("fit: unknown family");
}

// ---------------------------------------------------------------------------------------------
// Observed information

/// Step scale for differencing parameter i: its own magnitude, or for a location-like parameter
/// the family's scale (and for a shifted family's location the gap to min(x), so that the
/// perturbed location stays below the data).
double natural_scale(Family family, const std::vector<double>& p, std::size_t i, double min_x) {
  if (!is_location_like(family, i)) return std::abs(p[i]);
  switch (family) {
    case Family::weibull3:
    case Family::gamma3:
    case Family::lognormal3:
      return i == 2 ? (min_x - p[2]) : p[1];
    default:
      return p[1];
  }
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
  Estimate e =
      options.method == FitMethod::mle ? fit_mle(family, data, options) : fit_moments(family, data);
  Distribution dist(family, e.parameters);
  const double ll = log_likelihood(dist, data);
  const double k = static_cast<double>(parameter_count(family));
  const double n = static_cast<double>(data.size());
  std::vector<double> se(parameter_count(family), nan);
  if (options.method == FitMethod::moments) {
    e.summary.message += "; standard errors are not computed for the method of moments";
  } else if (family == Family::uniform) {
    e.summary.message +=
        "; standard errors undefined: the support depends on the parameters "
        "(non-regular model)";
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
