// The solvers behind the families' estimators (estimation.h): sample summaries, a safeguarded
// monotone Newton iteration, the Weibull and gamma shape equations, Newton's method for
// log-concave location-scale families, and the profile-likelihood search of the shifted families.
//
// Where a sufficient statistic exists the solvers iterate on it (the gamma shape equation uses
// only mean(x) and mean(log x)); the Weibull, logistic and Gumbel equations have none, so each of
// their Newton steps is one O(n) pass over precomputed logs or standardised values.
#include "estimation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>
#include <boost/math/tools/roots.hpp>

#include "mixlab/stats/errors.h"
#include "number_text.h"

namespace mixlab::stats::detail {

// ---------------------------------------------------------------------------------------------
// Sample summaries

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

// ---------------------------------------------------------------------------------------------
// Reporting

ParameterEstimate closed_form(std::vector<double> parameters) {
  return {std::move(parameters), {true, 0, "closed form"}};
}

std::string converged_message(int iterations, double step, double tol) {
  return "converged: relative step " + number_text(step) + " <= " + number_text(tol) + " after " +
         std::to_string(iterations) + " iterations";
}

[[noreturn]] void not_converged(std::string_view family, const std::string& what, int iterations) {
  throw ComputationError("fit: " + std::string(family) + " " + what + " did not converge in " +
                         std::to_string(iterations) + " iterations");
}

// ---------------------------------------------------------------------------------------------
// A safeguarded Newton iteration for a monotone function of one variable.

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

// ---------------------------------------------------------------------------------------------
// Shape equations

/// Weibull shape from the profile equation (Cohen 1965; e.g. Lawless, Statistical Models and
/// Methods for Lifetime Data, eq. 4.2.2):
///   g(k) = sum x^k log x / sum x^k - 1/k - mean(log x) = 0,   scale = (mean x^k)^(1/k).
/// g is increasing in k with one root. Solved in u = log k; x^k is formed as exp(k (log x -
/// max log x)) so that no power overflows.
WeibullShape weibull_shape(std::span<const double> log_x, double tol, int max_iterations,
                           double k_start) {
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

namespace {
/// log1p(t) - t, which for small |t| is -t^2/2 + ... and would lose its digits to cancellation.
double log1p_minus_t(double t) {
  if (std::abs(t) < 1e-3) {  // Taylor series; the first omitted term is < 1e-21 relative
    return t * t * (-1.0 / 2 + t * (1.0 / 3 + t * (-1.0 / 4 + t * (1.0 / 5 + t * (-1.0 / 6)))));
  }
  return std::log1p(t) - t;
}
}  // namespace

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

/// Gamma shape from log k - digamma(k) = log(mean x) - mean(log x) =: s > 0 (e.g. Johnson, Kotz
/// & Balakrishnan vol. 1, eq. 17.41; Minka 2002 for the start). The left side decreases in k, so
/// one root; Newton in u = log k with trigamma, on the two sufficient statistics only.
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

double solve_bracketed(const std::function<double(double)>& f, double lo, double hi,
                       std::string_view family, const std::string& what) {
  const double flo = f(lo), fhi = f(hi);
  if (!(flo * fhi < 0.0)) {
    throw ComputationError("fit: " + std::string(family) + " method of moments: " + what);
  }
  std::uintmax_t it = 200;
  const auto [a, b] = boost::math::tools::toms748_solve(
      f, lo, hi, flo, fhi, boost::math::tools::eps_tolerance<double>(52), it);
  return 0.5 * (a + b);
}

// ---------------------------------------------------------------------------------------------
// Location-scale families

namespace {
/// Largest relative change between two (location, scale) vectors; the location (which may be
/// near zero) is measured relative to max(|value|, reference scale) instead of |value|.
double location_scale_change(const std::vector<double>& a, const std::vector<double>& b,
                             double reference_scale) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    double denom = std::abs(b[i]);
    if (i == 0) denom = std::max(denom, reference_scale);
    worst = std::max(worst, std::abs(b[i] - a[i]) / denom);
  }
  return worst;
}
}  // namespace

/// A location-scale family with log-concave standard density f0, fitted by Newton's method in
/// (a, b) = (1/scale, location/scale). There log L = sum log f0(a z_i - b) + n log a is jointly
/// concave (a sum of concave functions of affine maps, plus log a), so Newton with a backtracking
/// line search converges from any start (Boyd & Vandenberghe, Convex Optimization, 9.5).
/// z are the data standardised by their mean and sd, which makes the Hessian well scaled; the
/// result is transformed back.
LocationScale fit_location_scale(std::span<const double> x, const LogConcave& fam,
                                 std::string_view family, const FitOptions& o) {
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
    const double change = location_scale_change(before, after, after[1]);
    a = a1;
    b = b1;
    l = l1;
    if (change <= o.relative_tolerance) return {after[0], after[1], it, change};
  }
  not_converged(family, "Newton iteration", o.max_iterations);
}

ParameterEstimate location_scale_estimate(const LocationScale& r, const FitOptions& o,
                                          bool on_log_scale) {
  FitSummary s{true, r.iterations,
               converged_message(r.iterations, r.last_change, o.relative_tolerance)};
  if (on_log_scale) return {{1.0 / r.scale, std::exp(r.location)}, s};  // loglogistic
  return {{r.location, r.scale}, s};
}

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

ShiftedSample shifted_sample(std::span<const double> x, double tau) {
  const std::size_t count = x.size();
  ShiftedSample s;
  s.y.resize(count);
  s.ly.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    s.y[i] = x[i] - tau;
    s.ly[i] = std::log(s.y[i]);
    s.sum_y += s.y[i];
    s.sum_ly += s.ly[i];
    s.sum_inv += 1.0 / s.y[i];
  }
  return s;
}

ParameterEstimate fit_shifted(const ShiftedProfile& family, std::span<const double> x,
                              const FitOptions& o) {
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
    const Profile p = family.at(x, tau, inner_tol, o.max_iterations, k_hint);
    ps[j] = p.ok && std::isfinite(p.loglik) ? p.loglik : -inf;
    if (p.ok && family.warm_start) k_hint = p.base[0];
  }
  int best = -1;
  for (int j = 1; j + 1 < grid; ++j) {
    if (std::isfinite(ps[j]) && ps[j] >= ps[j - 1] && ps[j] >= ps[j + 1] &&
        (best < 0 || ps[j] > ps[best])) {
      best = j;
    }
  }
  const std::string name(family.family);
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
    const Profile p = family.at(x, m.min - gap, inner_tol, o.max_iterations, k_hint);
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
  if (std::abs(r_hi - r_lo) > t_tol) not_converged(family.family, "profile search", evaluations);
  const double t = 0.5 * (r_lo + r_hi);
  const double gap = range * std::exp(t);
  const double tau = m.min - gap;
  const Profile p = family.at(x, tau, inner_tol, o.max_iterations, k_hint);
  if (!p.ok) not_converged(family.family, "inner fit at the profile optimum", o.max_iterations);
  std::string message = "converged: profile likelihood over the location, |d log gap| " +
                        number_text(std::abs(r_hi - r_lo)) + " <= " + number_text(t_tol) +
                        " after " + std::to_string(static_cast<int>(max_iter)) + " root iterations";
  if (ps[0] > p.loglik) {
    message += "; local maximum: the likelihood is larger still as location -> min(x)";
  }
  if (family.shape_warning && p.base[0] <= 2.0) {
    message +=
        "; shape <= 2: the maximum likelihood estimator is not regular (Smith 1985), "
        "standard errors are unreliable";
  }
  return {{p.base[0], p.base[1], tau}, {true, static_cast<int>(max_iter), message}};
}

}  // namespace mixlab::stats::detail
