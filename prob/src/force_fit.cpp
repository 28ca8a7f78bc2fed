#include "mixlab/prob/force_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <string>

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_multimin.h>
#include <Eigen/Dense>
#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/gamma.hpp>

#include "boost_reason.h"
#include "mixlab/prob/errors.h"
#include "mixlab/prob/quadrature.h"
#include "mixlab/stats/quantile.h"
#include "number_text.h"

namespace mixlab::prob {

using detail::number_text;  // numbers in messages (number_text.h)

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_forces(std::span<const double> f, const char* where, std::size_t at_least) {
  if (f.size() < at_least)
    throw InputError(std::string(where) + ": " + std::to_string(f.size()) +
                     " force(s), but at least " + std::to_string(at_least) + " are needed");
  for (std::size_t i = 0; i < f.size(); ++i)
    if (!std::isfinite(f[i]) || f[i] < 0.0)
      throw InputError(std::string(where) + ": force " + std::to_string(i) + " is " +
                       number_text(f[i]) +
                       ", but normalised maximum contact forces must be finite and >= 0");
}

// ---- robust start: grid over a, linear least squares in (b, c, d) for each a ----------------

struct Start {
  double a = kNaN, b = kNaN, c = kNaN, d = kNaN;
  double sse = std::numeric_limits<double>::infinity();
};

Start linear_start(const DensityHistogram& hist) {
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < hist.count.size(); ++i)
    if (hist.count[i] > 0) used.push_back(i);
  Start best;
  if (used.size() < 4) return best;
  const std::size_t m = used.size();
  // log y = b log(x + a) - c x - d; weight sqrt(count) (var log y ~ 1 / count).
  for (int k = 0; k <= 120; ++k) {
    const double a = std::pow(10.0, -2.0 + 3.5 * k / 120.0);  // 0.01 .. ~31.6
    Eigen::MatrixXd X(m, 3);
    Eigen::VectorXd y(m);
    for (std::size_t r = 0; r < m; ++r) {
      const std::size_t i = used[r];
      const double w = std::sqrt(hist.count[i]);
      X(r, 0) = w * std::log(hist.centre[i] + a);
      X(r, 1) = -w * hist.centre[i];
      X(r, 2) = -w;
      y(r) = w * std::log(hist.density[i]);
    }
    const Eigen::Vector3d p = X.colPivHouseholderQr().solve(y);
    if (!(p(0) > -1.0) || !(p(1) > 0.0) || !std::isfinite(p(2))) continue;
    Start s{a, p(0), p(1), p(2), 0.0};
    for (std::size_t i = 0; i < hist.centre.size(); ++i) {
      const double e = g_unchecked(hist.centre[i], a, s.b, s.c, s.d) - hist.density[i];
      s.sse += e * e;
    }
    if (std::isfinite(s.sse) && s.sse < best.sse) best = s;
  }
  return best;
}

// ---- NLS ------------------------------------------------------------------------------------

// The parameter vector is (a, b, c, d), or (b, c, d) with a = 0 when a_fixed_at_zero (the
// refit on the active bound a >= 0).
struct NlsData {
  const DensityHistogram* hist;
  bool a_fixed_at_zero = false;
};

void unpack(const gsl_vector* x, const NlsData& data, double& a, double& b, double& c, double& d) {
  const std::size_t o = data.a_fixed_at_zero ? 0 : 1;
  a = data.a_fixed_at_zero ? 0.0 : gsl_vector_get(x, 0);
  b = gsl_vector_get(x, o);
  c = gsl_vector_get(x, o + 1);
  d = gsl_vector_get(x, o + 2);
}

int nls_f(const gsl_vector* x, void* params, gsl_vector* f) {
  const auto& data = *static_cast<NlsData*>(params);
  const auto& h = *data.hist;
  double a, b, c, d;
  unpack(x, data, a, b, c, d);
  for (std::size_t i = 0; i < h.centre.size(); ++i) {
    const double xi = h.centre[i];
    // Outside f + a > 0 the model is undefined: a huge residual makes LM reject the step.
    const double gi = xi + a > 0.0 ? g_unchecked(xi, a, b, c, d) : 1e100;
    gsl_vector_set(f, i, std::isfinite(gi) ? gi - h.density[i] : 1e100);
  }
  return GSL_SUCCESS;
}

int nls_df(const gsl_vector* x, void* params, gsl_matrix* J) {
  const auto& data = *static_cast<NlsData*>(params);
  const auto& h = *data.hist;
  double a, b, c, d;
  unpack(x, data, a, b, c, d);
  const std::size_t o = data.a_fixed_at_zero ? 0 : 1;
  for (std::size_t i = 0; i < h.centre.size(); ++i) {
    const double xi = h.centre[i];
    const double gi = g_unchecked(xi, a, b, c, d);
    if (!data.a_fixed_at_zero) gsl_matrix_set(J, i, 0, gi * b / (xi + a));  // dg/da
    gsl_matrix_set(J, i, o, gi * std::log(xi + a));                         // dg/db
    gsl_matrix_set(J, i, o + 1, -gi * xi);                                  // dg/dc
    gsl_matrix_set(J, i, o + 2, -gi);                                       // dg/dd
  }
  return GSL_SUCCESS;
}

struct LmOutcome {
  int status = GSL_FAILURE;
  int info = 0;
  double x[4] = {kNaN, kNaN, kNaN, kNaN};  // a, b, c, d
  double cov[4][4];  // (J'J)^-1 in (a, b, c, d); NaN in a's row/column if fixed
  int iterations = 0, nevalf = 0, nevaldf = 0;
};

// One Levenberg-Marquardt run from start (a, b, c, d); with a_fixed_at_zero, start[0] is ignored.
LmOutcome run_lm(const DensityHistogram& hist, bool a_fixed_at_zero, const double start[4],
                 const ForceFitOptions& options) {
  NlsData data{&hist, a_fixed_at_zero};
  // Index shift from (a, b, c, d) to the solver's vector: (b, c, d) when a is fixed.
  const std::size_t shift = a_fixed_at_zero ? 1 : 0, p = 4 - shift;
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = &nls_f;
  fdf.df = &nls_df;
  fdf.fvv = nullptr;
  fdf.n = hist.centre.size();
  fdf.p = p;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  params.trs = gsl_multifit_nlinear_trs_lm;
  gsl_multifit_nlinear_workspace* w =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, fdf.n, fdf.p);
  if (!w) throw ComputationError("fit_force_pdf (nls): GSL could not allocate the LM workspace");
  double x0[4];
  for (std::size_t k = 0; k < p; ++k) x0[k] = start[k + shift];
  gsl_vector_view xv = gsl_vector_view_array(x0, p);
  gsl_multifit_nlinear_init(&xv.vector, &fdf, w);
  LmOutcome out;
  out.status = gsl_multifit_nlinear_driver(static_cast<std::size_t>(options.max_iterations),
                                           options.relative_tolerance, 1e-14, 1e-14, nullptr,
                                           nullptr, &out.info, w);
  const gsl_vector* x = gsl_multifit_nlinear_position(w);
  unpack(x, data, out.x[0], out.x[1], out.x[2], out.x[3]);
  out.iterations = static_cast<int>(gsl_multifit_nlinear_niter(w));
  out.nevalf = static_cast<int>(fdf.nevalf);
  out.nevaldf = static_cast<int>(fdf.nevaldf);
  gsl_matrix* cov = gsl_matrix_alloc(p, p);
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, cov);
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 4; ++j)
      out.cov[i][j] = i < shift || j < shift ? kNaN : gsl_matrix_get(cov, i - shift, j - shift);
  gsl_matrix_free(cov);
  gsl_multifit_nlinear_free(w);
  return out;
}

double r_squared_of(const ForcePdf& g, const DensityHistogram& hist) {
  const double mean = std::accumulate(hist.density.begin(), hist.density.end(), 0.0) /
                      static_cast<double>(hist.density.size());
  double sst = 0.0;
  for (double y : hist.density) sst += (y - mean) * (y - mean);
  return 1.0 - histogram_sse(g, hist) / sst;
}

const char* lm_termination(int status, int info) {
  if (status == GSL_SUCCESS)
    return info == 1   ? "small step (relative step < xtol)"
           : info == 2 ? "small gradient (gtol)"
                       : "small cost change (ftol)";
  // LM could not lower the cost any further from here: a minimum to machine precision.
  if (status == GSL_ENOPROG) return "no further reduction possible (at machine precision)";
  return nullptr;
}

ForceFitResult fit_nls(std::span<const double> f, const ForceFitOptions& options) {
  ForceFitResult out;
  out.method = ForceFitMethod::nls;
  out.n = f.size();
  const double upper = options.fit_quantile < 1.0 ? force_quantile(f, options.fit_quantile)
                                                  : *std::max_element(f.begin(), f.end());
  const auto binned = static_cast<std::size_t>(
      std::count_if(f.begin(), f.end(), [upper](double x) { return x <= upper; }));
  const std::size_t bins = options.bins > 0 ? options.bins : default_force_bins(binned);
  out.histogram = density_histogram(f, bins, upper);
  const DensityHistogram& hist = out.histogram;
  if (hist.centre.size() < 6)
    throw InputError("fit_force_pdf (nls): " + std::to_string(hist.centre.size()) +
                     " bins, but at least 6 are needed to fit 4 coefficients");
  const Start s = linear_start(hist);
  if (!std::isfinite(s.sse))
    throw ComputationError(
        "fit_force_pdf (nls): no starting point: for every a on the grid the linear fit of log "
        "density gave b <= -1 or c <= 0 (the histogram does not look like g)");

  ensure_gsl_errors_are_status_codes();
  out.summary.solver = "GSL multifit_nlinear trust region, Levenberg-Marquardt, analytic Jacobian";
  out.summary.start =
      "grid over a in [0.01, 31.6] (121 log-spaced), count-weighted linear LS of "
      "log density for (b, c, d); best a = " +
      number_text(s.a);
  if (options.fit_quantile < 1.0)
    out.summary.start += "; histogram on [0, " + number_text(upper) + "] = [0, quantile " +
                         number_text(options.fit_quantile) + "], " + std::to_string(binned) +
                         " of " + std::to_string(f.size()) + " forces binned";
  out.summary.initial_cost = 0.5 * s.sse;
  const double start[4] = {s.a, s.b, s.c, s.d};
  LmOutcome lm = run_lm(hist, false, start, options);
  out.summary.iterations = lm.iterations;
  out.summary.function_evaluations = lm.nevalf;
  out.summary.jacobian_evaluations = lm.nevaldf;
  const char* why = lm_termination(lm.status, lm.info);
  if (!why)
    throw ComputationError(
        "fit_force_pdf (nls): Levenberg-Marquardt stopped without converging "
        "after " +
        std::to_string(lm.iterations) + " iterations: GSL: " + gsl_strerror(lm.status));
  out.summary.termination = why;
  if (lm.x[0] < 0.0 && lm.x[1] > -1.0 && lm.x[2] > 0.0 && std::isfinite(lm.x[3])) {
    // The unconstrained optimum is outside a >= 0. SSE is smooth in a, so the optimum under the
    // constraint lies on the bound: refit (b, c, d) with a = 0, from the unconstrained values.
    const double a_free = lm.x[0];
    lm = run_lm(hist, true, lm.x, options);
    out.summary.iterations += lm.iterations;
    out.summary.function_evaluations += lm.nevalf;
    out.summary.jacobian_evaluations += lm.nevaldf;
    why = lm_termination(lm.status, lm.info);
    if (!why)
      throw ComputationError(
          "fit_force_pdf (nls): the refit with a on its bound 0 stopped without "
          "converging: GSL: " +
          std::string(gsl_strerror(lm.status)));
    out.summary.a_at_bound = true;
    out.summary.termination = std::string(why) +
                              "; a on its bound 0 (the unconstrained optimum "
                              "had a = " +
                              number_text(a_free) + "), b, c, d refitted with a = 0";
  }
  out.summary.converged = true;
  const double a = lm.x[0], b = lm.x[1], c = lm.x[2], d = lm.x[3];
  if (!(a >= 0.0) || !(b > -1.0) || !(c > 0.0) || !std::isfinite(d))
    throw ComputationError("fit_force_pdf (nls): the least-squares optimum a = " + number_text(a) +
                           ", b = " + number_text(b) + ", c = " + number_text(c) +
                           ", d = " + number_text(d) + " is outside a >= 0, b > -1, c > 0");
  out.pdf = ForcePdf(a, b, c, d);
  out.sse = histogram_sse(out.pdf, hist);
  out.summary.final_cost = 0.5 * out.sse;
  const std::size_t free_coefficients = out.summary.a_at_bound ? 3 : 4;
  const double s2 = out.sse / static_cast<double>(hist.centre.size() - free_coefficients);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) out.covariance[i][j] = s2 * lm.cov[i][j];
    out.std_errors[i] = std::sqrt(out.covariance[i][i]);
  }
  out.r_squared = r_squared_of(out.pdf, hist);
  out.log_likelihood = kNaN;
  return out;
}

// ---- MLE ------------------------------------------------------------------------------------

// log Z(a, b, c) = c a - (b+1) log c + lgamma(b+1) + log Q(b+1, c a): Z = int_0^inf (f+a)^b e^-cf.
double log_z(double a, double b, double c) {
  const double s = b + 1.0;
  return c * a - s * std::log(c) + boost::math::lgamma(s) + log_gamma_q(s, c * a);
}

struct MleData {
  std::span<const double> f;
  double mean_f = 0.0;
};

// -log L / n.
double mean_nll(const MleData& m, double a, double b, double c) {
  if (!(a > 0.0) || !(b > -1.0) || !(c > 0.0)) return std::numeric_limits<double>::infinity();
  double sum_log = 0.0;
  for (double x : m.f) sum_log += std::log(x + a);
  const double v = -(b * sum_log / static_cast<double>(m.f.size()) - c * m.mean_f) + log_z(a, b, c);
  return std::isfinite(v) ? v : std::numeric_limits<double>::infinity();
}

// Gradient of mean_nll in (a, b, c). d log Z/da = c - c (ca)^b e^-ca / Gamma(b+1, ca),
// d log Z/dc = a - (b+1)/c - a (ca)^b e^-ca / Gamma(b+1, ca), d log Z/db = -log c + psi(b+1) +
// d log Q(s, ca)/ds (central difference of the O(1) quantity log Q, so no cancellation).
Eigen::Vector3d mean_nll_gradient(const MleData& m, double a, double b, double c) {
  const double s = b + 1.0, ca = c * a;
  double inv = 0.0, logs = 0.0;
  for (double x : m.f) {
    inv += 1.0 / (x + a);
    logs += std::log(x + a);
  }
  const double n = static_cast<double>(m.f.size());
  const double log_upper = boost::math::lgamma(s) + log_gamma_q(s, ca);
  const double ratio = std::exp(b * std::log(ca) - ca - log_upper);  // (ca)^b e^-ca / Gamma(s,ca)
  // Central difference step, kept inside s > 0 when s is tiny (b near -1).
  const double hs = std::min(1e-5 * std::max(1.0, s), 0.5 * s);
  const double dlogq_ds = (log_gamma_q(s + hs, ca) - log_gamma_q(s - hs, ca)) / (2.0 * hs);
  Eigen::Vector3d grad;
  grad(0) = -b * inv / n + (c - c * ratio);
  grad(1) = -logs / n + (-std::log(c) + boost::math::digamma(s) + dlogq_ds);
  grad(2) = m.mean_f + (a - s / c - a * ratio);
  return grad;
}

Eigen::Matrix3d mean_nll_hessian(const MleData& m, const Eigen::Vector3d& x) {
  Eigen::Matrix3d H;
  for (int j = 0; j < 3; ++j) {
    const double h = 1e-5 * std::max(std::fabs(x(j)), 1e-3);
    Eigen::Vector3d xp = x, xm = x;
    xp(j) += h;
    xm(j) -= h;
    H.col(j) =
        (mean_nll_gradient(m, xp(0), xp(1), xp(2)) - mean_nll_gradient(m, xm(0), xm(1), xm(2))) /
        (2.0 * h);
  }
  return 0.5 * (H + H.transpose());
}

double nm_objective(const gsl_vector* t, void* params) {
  const auto& m = *static_cast<MleData*>(params);
  const double a = std::exp(gsl_vector_get(t, 0));
  const double b = std::exp(gsl_vector_get(t, 1)) - 1.0;
  const double c = std::exp(gsl_vector_get(t, 2));
  const double v = mean_nll(m, a, b, c);
  return std::isfinite(v) ? v : GSL_POSINF;
}

// Nelder-Mead on (log a, log(b + 1), log c) from the histogram start s: the (a, b, c) it ends at.
// Throws ComputationError when it ends at the boundary b = -1. Counts its iterations in summary.
Eigen::Vector3d nelder_mead_mle(MleData& m, const Start& s, const ForceFitOptions& options,
                                ForceFitSummary& summary) {
  ensure_gsl_errors_are_status_codes();
  gsl_multimin_function fn{&nm_objective, 3, &m};
  double t0[3] = {std::log(s.a), std::log(s.b + 1.0), std::log(s.c)};
  gsl_vector_view tv = gsl_vector_view_array(t0, 3);
  double st[3] = {0.1, 0.1, 0.1};
  gsl_vector_view sv = gsl_vector_view_array(st, 3);
  gsl_multimin_fminimizer* nm =
      gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 3);
  gsl_multimin_fminimizer_set(nm, &fn, &tv.vector, &sv.vector);
  int it = 0;
  for (; it < 20 * options.max_iterations; ++it) {
    if (gsl_multimin_fminimizer_iterate(nm) != GSL_SUCCESS) break;
    if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(nm), 1e-7) == GSL_SUCCESS) break;
  }
  Eigen::Vector3d x(std::exp(gsl_vector_get(nm->x, 0)), std::exp(gsl_vector_get(nm->x, 1)) - 1.0,
                    std::exp(gsl_vector_get(nm->x, 2)));
  gsl_multimin_fminimizer_free(nm);
  summary.iterations = it;
  summary.function_evaluations = it;
  // Nelder-Mead works in log(b + 1), so it can only approach b = -1; when it ends that close,
  // the likelihood was still rising toward the boundary and no maximum with b > -1 exists
  // (with a > 0, (f + a)^b e^(-c f) is integrable for any b: the data ask for b <= -1, a shape
  // more skewed than the family of force_pdf.h allows). b + 1 < 1e-3 is far below any g that
  // describes contact forces (the seed's Table 5.2 has b = 24 .. 89).
  if (x(1) + 1.0 < 1e-3)
    throw ComputationError(
        "fit_force_pdf (mle): the likelihood rises toward the boundary b = -1 "
        "(Nelder-Mead reached a = " +
        number_text(x(0)) + ", b = " + number_text(x(1)) + ", c = " + number_text(x(2)) +
        "): no maximum with b > -1 exists; the forces "
        "are more skewed than (f + a)^b exp(-c f), b > -1, allows");
  return x;
}

// Newton from x (updated in place) to the minimum of mean_nll: the cost there; counts its
// iterations and evaluations in summary and says why it stopped (converged: summary.converged).
double newton_mle(const MleData& m, Eigen::Vector3d& x, const ForceFitOptions& options,
                  ForceFitSummary& summary) {
  // Newton with backtracking: Nelder-Mead stalls in the long (a, b, c) valley of a gamma whose
  // shape and shift trade off; Newton on the curvature finishes it.
  double cost = mean_nll(m, x(0), x(1), x(2));
  bool converged = false;
  int newton = 0;
  for (; newton < options.max_iterations && !converged; ++newton) {
    const Eigen::Vector3d grad = mean_nll_gradient(m, x(0), x(1), x(2));
    const Eigen::Matrix3d H = mean_nll_hessian(m, x);
    ++summary.jacobian_evaluations;
    Eigen::Vector3d step = -H.ldlt().solve(grad);
    if (!step.allFinite() || grad.dot(step) >= 0.0) step = -grad;  // not a descent direction
    double lambda = 1.0;
    bool moved = false;
    for (int k = 0; k < 60; ++k, lambda *= 0.5) {
      const Eigen::Vector3d y = x + lambda * step;
      const double v = mean_nll(m, y(0), y(1), y(2));
      ++summary.function_evaluations;
      if (v <= cost) {
        const double rel = (lambda * step).cwiseQuotient(x.cwiseAbs()).cwiseAbs().maxCoeff();
        x = y;
        cost = v;
        moved = true;
        if (rel < options.relative_tolerance) {
          converged = true;
          summary.termination =
              "Newton step < relative tolerance " + number_text(options.relative_tolerance);
        }
        break;
      }
    }
    if (!moved) {
      // No step lowers -log L: at the optimum to rounding if the gradient is tiny.
      const double scaled = (grad.cwiseProduct(x)).cwiseAbs().maxCoeff();
      converged = scaled < 1e-7;
      summary.termination =
          converged ? "no further decrease of -log L (scaled gradient " + number_text(scaled) + ")"
                    : "line search failed with scaled gradient " + number_text(scaled);
      break;
    }
  }
  summary.iterations += newton;
  summary.converged = converged;
  summary.final_cost = cost;
  return cost;
}

// out.covariance and out.std_errors of (a, b, c, d) at the maximum x of the likelihood of m.
void set_mle_covariance(const MleData& m, const Eigen::Vector3d& x, ForceFitResult& out) {
  const double a = x(0), b = x(1), c = x(2);
  // Covariance of (a, b, c): inverse observed information (n * Hessian of the mean); d = log Z
  // by the delta method, with d log Z / d(a, b, c) = the log Z part of the gradient.
  const Eigen::Matrix3d info = static_cast<double>(m.f.size()) * mean_nll_hessian(m, x);
  const Eigen::Matrix3d cov3 = info.inverse();
  Eigen::Vector3d dz;
  {
    const double s1 = b + 1.0, ca = c * a;
    const double ratio =
        std::exp(b * std::log(ca) - ca - (boost::math::lgamma(s1) + log_gamma_q(s1, ca)));
    const double hs = std::min(1e-5 * std::max(1.0, s1), 0.5 * s1);
    dz(0) = c - c * ratio;
    dz(1) = -std::log(c) + boost::math::digamma(s1) +
            (log_gamma_q(s1 + hs, ca) - log_gamma_q(s1 - hs, ca)) / (2.0 * hs);
    dz(2) = a - s1 / c - a * ratio;
  }
  Eigen::Matrix4d cov4 = Eigen::Matrix4d::Zero();
  cov4.topLeftCorner<3, 3>() = cov3;
  cov4.block<3, 1>(0, 3) = cov3 * dz;
  cov4.block<1, 3>(3, 0) = (cov3 * dz).transpose();
  cov4(3, 3) = dz.dot(cov3 * dz);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) out.covariance[i][j] = cov4(i, j);
    out.std_errors[i] = cov4(i, i) >= 0.0 ? std::sqrt(cov4(i, i)) : kNaN;
  }
}

ForceFitResult fit_mle(std::span<const double> f, const ForceFitOptions& options) {
  ForceFitResult out;
  out.method = ForceFitMethod::mle;
  out.n = f.size();
  out.histogram = density_histogram(f, default_force_bins(f.size()));
  MleData m{f, std::accumulate(f.begin(), f.end(), 0.0) / static_cast<double>(f.size())};
  const Start s = linear_start(out.histogram);
  if (!std::isfinite(s.sse))
    throw ComputationError("fit_force_pdf (mle): no starting point from the histogram");
  out.summary.solver =
      "GSL nmsimplex2 on (log a, log(b+1), log c), then Newton (analytic "
      "gradient, finite-difference Hessian)";
  out.summary.start = "histogram start as for nls: a = " + number_text(s.a) +
                      ", b = " + number_text(s.b) + ", c = " + number_text(s.c);
  out.summary.initial_cost = mean_nll(m, s.a, s.b, s.c);

  Eigen::Vector3d x = nelder_mead_mle(m, s, options, out.summary);
  const double cost = newton_mle(m, x, options, out.summary);
  if (!out.summary.converged)
    throw ComputationError("fit_force_pdf (mle): did not converge: " +
                           (out.summary.termination.empty() ? std::string("iteration limit")
                                                            : out.summary.termination));
  const double a = x(0), b = x(1), c = x(2);
  const double d = log_z(a, b, c);
  out.pdf = ForcePdf(a, b, c, d);
  out.log_likelihood = -cost * static_cast<double>(f.size());

  set_mle_covariance(m, x, out);
  out.sse = histogram_sse(out.pdf, out.histogram);
  out.r_squared = r_squared_of(out.pdf, out.histogram);
  return out;
}

}  // namespace

std::string_view to_string(ForceFitMethod method) {
  return method == ForceFitMethod::mle ? "mle" : "nls";
}

ForceFitMethod parse_force_fit_method(std::string_view name) {
  if (name == "nls") return ForceFitMethod::nls;
  if (name == "mle") return ForceFitMethod::mle;
  throw InputError("parse_force_fit_method: method is '" + std::string(name) +
                   "', but must be 'nls' or 'mle'");
}

std::vector<double> normalize_by_stage_mean(std::span<const double> forces,
                                            std::span<const std::string> stages) {
  if (forces.empty()) throw InputError("normalize_by_stage_mean: no forces");
  if (!stages.empty() && stages.size() != forces.size())
    throw InputError("normalize_by_stage_mean: " + std::to_string(stages.size()) +
                     " stage labels for " + std::to_string(forces.size()) + " forces");
  check_forces(forces, "normalize_by_stage_mean", 1);
  std::map<std::string, std::pair<double, std::size_t>> sums;
  static const std::string kOne;
  for (std::size_t i = 0; i < forces.size(); ++i) {
    auto& s = sums[stages.empty() ? kOne : stages[i]];
    s.first += forces[i];
    ++s.second;
  }
  for (const auto& [label, s] : sums)
    if (!(s.first > 0.0))
      throw InputError("normalize_by_stage_mean: stage '" + label +
                       "' has mean force 0; cannot normalise by it");
  std::vector<double> out(forces.size());
  for (std::size_t i = 0; i < forces.size(); ++i) {
    const auto& s = sums[stages.empty() ? kOne : stages[i]];
    out[i] = forces[i] / (s.first / static_cast<double>(s.second));
  }
  return out;
}

std::size_t default_force_bins(std::size_t n) {
  const auto k = static_cast<std::size_t>(std::ceil(2.0 * std::cbrt(static_cast<double>(n))));
  return std::max<std::size_t>(5, k);
}

DensityHistogram density_histogram(std::span<const double> f, std::size_t bins) {
  check_forces(f, "density_histogram", 1);
  const double upper = *std::max_element(f.begin(), f.end());
  if (!(upper > 0.0)) throw InputError("density_histogram: every force is 0");
  return density_histogram(f, bins, upper);
}

double force_quantile(std::span<const double> f, double q) {
  if (f.empty()) throw InputError("force_quantile: no forces");
  if (!(q >= 0.0 && q <= 1.0))
    throw InputError("force_quantile: q is " + number_text(q) + ", but must be in [0, 1]");
  return stats::quantile_type7(std::vector<double>(f.begin(), f.end()), q);
}

DensityHistogram density_histogram(std::span<const double> f, std::size_t bins, double upper) {
  if (bins < 2)
    throw InputError("density_histogram: bins is " + std::to_string(bins) + ", but must be >= 2");
  check_forces(f, "density_histogram", 1);
  if (!std::isfinite(upper) || !(upper > 0.0))
    throw InputError("density_histogram: upper is " + number_text(upper) +
                     ", but must be finite and > 0");
  DensityHistogram h;
  h.n = f.size();
  h.upper = upper;
  // Edges as numpy.linspace(0, max, bins + 1): i * step, the last edge exactly max.
  const double step = h.upper / static_cast<double>(bins);
  std::vector<double> edges(bins + 1);
  for (std::size_t i = 0; i <= bins; ++i) edges[i] = static_cast<double>(i) * step;
  edges[bins] = h.upper;
  h.width = step;
  h.count.assign(bins, 0.0);
  const double norm = static_cast<double>(bins) / h.upper;
  for (double x : f) {
    if (x > h.upper) continue;  // beyond the range: counted in n only
    // numpy.histogram's index rule, including its correction against the edges.
    auto i = static_cast<std::size_t>(x * norm);
    if (i >= bins) i = bins - 1;
    if (x < edges[i] && i > 0) --i;
    if (i + 1 < bins && x >= edges[i + 1]) ++i;
    h.count[i] += 1.0;
  }
  h.centre.resize(bins);
  h.density.resize(bins);
  for (std::size_t i = 0; i < bins; ++i) {
    h.centre[i] = 0.5 * (edges[i] + edges[i + 1]);
    h.density[i] = h.count[i] / (static_cast<double>(h.n) * (edges[i + 1] - edges[i]));
  }
  return h;
}

double histogram_sse(const ForcePdf& g, const DensityHistogram& histogram) {
  double sse = 0.0;
  for (std::size_t i = 0; i < histogram.centre.size(); ++i) {
    const double e = g.pdf(histogram.centre[i]) - histogram.density[i];
    sse += e * e;
  }
  return sse;
}

ForceFitResult fit_force_pdf(std::span<const double> f, const ForceFitOptions& options) {
  check_forces(f, "fit_force_pdf", 10);
  if (!(options.fit_quantile > 0.0 && options.fit_quantile <= 1.0))
    throw InputError("fit_force_pdf: fit_quantile is " + number_text(options.fit_quantile) +
                     ", but must be in (0, 1]");
  const double mean = std::accumulate(f.begin(), f.end(), 0.0) / static_cast<double>(f.size());
  bool constant = true;
  for (double x : f) constant = constant && x == mean;
  if (constant)
    throw InputError("fit_force_pdf: all forces equal " + number_text(mean) + " (zero variance)");
  // The input is valid from here on: a domain error raised while iterating (an iterate reaching
  // b = -1 or c = 0, where g is no density) means the fit failed, not that the caller erred.
  try {
    return options.method == ForceFitMethod::mle ? fit_mle(f, options) : fit_nls(f, options);
  } catch (const InputError& e) {
    throw ComputationError(std::string("fit_force_pdf (") + std::string(to_string(options.method)) +
                           "): the iterations left the domain of g (" + e.what() +
                           "); the forces may not have the shape (f + a)^b exp(-c f) can take");
  } catch (const ComputationError&) {
    throw;
  } catch (const std::exception& e) {
    // Boost.Math's overflow and evaluation errors (lgamma, gamma_q at an iterate far out).
    throw ComputationError(std::string("fit_force_pdf (") + std::string(to_string(options.method)) +
                           "): evaluating g's normalising constant at an iterate failed (" +
                           detail::boost_reason(e) + ")");
  }
}

}  // namespace mixlab::prob
