#pragma once
// Fitting the force PDF g(f) = (f + a)^b exp(-c f - d) (force_pdf.h) to maximum contact forces.
//
// Input: forces normalised by the mean of their load stage and pooled (seed figs. 5.5 and 5.6;
// normalize_by_stage_mean()). Two estimators:
//
// NLS (the seed's method, SPSS nonlinear regression): least squares of g against the density
// histogram (count / (n * width), equal-width bins on [0, max f], or on [0, a high quantile]
// with fit_quantile; numpy.histogram's convention: the last bin is closed). Levenberg-Marquardt
// (GSL multifit_nlinear, trust region "lm") with the analytic Jacobian, started from a robust
// guess: for fixed a, log g = b log(f+a) - c f - d is linear in (b, c, d), so each a of a
// log-spaced grid gets a count-weighted linear least squares fit of log density on the non-empty
// bins, and the a whose (b, c, d) give the smallest SSE in density space starts LM. Standard
// errors: sqrt(diag(s^2 (J'J)^-1)), s^2 = SSE/(m - 4) with m bins; R^2 = 1 - SSE / sum (y - mean
// y)^2 (the regression R^2 SPSS reports).
//
// MLE: g treated as a proper density on f >= 0, i.e. f + a ~ Gamma(shape b+1, rate c)
// truncated below at a, fitted to the raw (normalised) forces with no binning:
//   log L = sum_i [b log(f_i + a) - c f_i] - n log Z(a, b, c),
//   log Z = c a - (b+1) log c + lgamma(b+1) + log Q(b+1, c a),
// and d = log Z (so the fitted g has area 1). Maximised over (log a, log(b+1), log c) by
// Nelder-Mead (GSL nmsimplex2) then Newton steps on a finite-difference Hessian; standard
// errors from the inverse observed information in (a, b, c), d's by the delta method.
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mixlab/prob/force_pdf.h"

namespace mixlab::prob {

enum class ForceFitMethod { nls, mle };
std::string_view to_string(ForceFitMethod method);             // "nls" | "mle"
ForceFitMethod parse_force_fit_method(std::string_view name);  // throws InputError

/// Divides each force by the mean force of its stage (labels parallel to forces; empty labels =
/// one stage). Throws InputError for an empty input, mismatched lengths, a negative or
/// non-finite force, or a stage whose mean is 0.
std::vector<double> normalize_by_stage_mean(std::span<const double> forces,
                                            std::span<const std::string> stages = {});

struct DensityHistogram {
  std::vector<double> centre;   // bin centres
  std::vector<double> count;    // values per bin
  std::vector<double> density;  // count / (n * width)
  double lower = 0.0;           // 0
  double upper = 0.0;           // max f, or the given upper edge
  double width = 0.0;
  std::size_t n = 0;
};

/// Rice's rule, ceil(2 n^(1/3)), at least 5: enough bins to see g's shape, few empty ones.
std::size_t default_force_bins(std::size_t n);

/// Equal-width histogram on [0, max f]. Throws InputError for fewer than 2 bins, an empty
/// input or a negative / non-finite value, or max f == 0.
DensityHistogram density_histogram(std::span<const double> f, std::size_t bins);

/// Equal-width histogram on [0, upper]: values above upper are not binned but still count in
/// n, so density = count / (n * width) is the density of the whole sample on [0, upper] (the
/// same as numpy.histogram(f[f <= upper], bins, range=(0, upper)) counts / (len(f) * width)).
/// Throws InputError as above, and for upper <= 0 or non-finite.
DensityHistogram density_histogram(std::span<const double> f, std::size_t bins, double upper);

/// The q-quantile of f by linear interpolation between order statistics (Hyndman & Fan type 7,
/// numpy.quantile's default; stats::quantile_type7). Throws InputError for an empty input or q
/// outside [0, 1].
double force_quantile(std::span<const double> f, double q);

struct ForceFitOptions {
  ForceFitMethod method = ForceFitMethod::nls;
  std::size_t bins = 0;  // NLS only; 0: default_force_bins(forces binned)
  // NLS only: the histogram spans [0, force_quantile(f, fit_quantile)] instead of [0, max f].
  // With a heavy tail (DEM forces reach 10-15x their mean) equal-width bins up to max f put the
  // body of the distribution into two or three bins and the regression is underdetermined; a
  // high quantile keeps the bins on the body. 1 = [0, max f].
  double fit_quantile = 1.0;
  double relative_tolerance = 1e-10;  // on the parameters (LM xtol; MLE Newton step)
  int max_iterations = 500;
};

/// Why the solver stopped, in the manner of Ceres' Solver::Summary.
struct ForceFitSummary {
  bool converged = false;
  std::string solver;       // "GSL multifit_nlinear lm" | "nmsimplex2 + Newton"
  std::string termination;  // e.g. "small step (xtol)", "Newton step < tolerance"
  std::string start;        // how the initial guess was made
  int iterations = 0;
  int function_evaluations = 0;
  int jacobian_evaluations = 0;
  double initial_cost = 0.0;  // NLS: SSE / 2 at the start; MLE: -log L / n at the start
  double final_cost = 0.0;
  bool a_at_bound = false;  // NLS: the optimum lies on the bound a = 0 (see fit_force_pdf)
};

struct ForceFitResult {
  ForceFitMethod method = ForceFitMethod::nls;
  ForcePdf pdf{1.0, 1.0, 1.0, 0.0};
  std::array<double, 4> std_errors{};                 // a, b, c, d; NaN where undefined
  std::array<std::array<double, 4>, 4> covariance{};  // a, b, c, d
  std::size_t n = 0;                                  // forces used
  double r_squared = 0.0;       // NLS: on the histogram; MLE: of the same histogram, for comparison
  double sse = 0.0;             // NLS: sum of squared density residuals
  double log_likelihood = 0.0;  // MLE: at the estimate; NLS: NaN
  DensityHistogram histogram;   // the bins used (NLS), or the default bins (MLE, for plots)
  ForceFitSummary summary;
};

/// Fits g to normalised forces (values >= 0). Throws InputError for fewer than 10 values, a
/// negative or non-finite value, zero variance, or fit_quantile outside (0, 1];
/// ComputationError when the solver fails or ends outside b > -1, c > 0.
///
/// The bound a >= 0 is enforced as a constraint: when the unconstrained least-squares optimum
/// has a < 0, the constrained optimum lies on the bound, so (b, c, d) are refitted with a = 0
/// (summary.a_at_bound; the standard error and covariance of a are then NaN, those of b, c, d
/// are of the 3-coefficient fit). The MLE reports a ComputationError when the likelihood rises
/// toward b = -1 (b + 1 < 1e-3 at the Nelder-Mead optimum): then no maximum with b > -1 exists.
ForceFitResult fit_force_pdf(std::span<const double> f, const ForceFitOptions& options = {});

/// NLS objective pieces, exposed for tests: SSE of g against a histogram.
double histogram_sse(const ForcePdf& g, const DensityHistogram& histogram);

}  // namespace mixlab::prob
