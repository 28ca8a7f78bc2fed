#pragma once
// Parameter estimation for the families of distribution.h, or for any family given as a
// FamilyTraits record (family.h): the estimators are the record's mle and moments.
//
// Maximum likelihood (the default): closed form where one exists (normal: sd divides by n, not
// n - 1; lognormal; exponential; rayleigh; inverse Gaussian; uniform = sample min and max),
// otherwise a solver converged to `relative_tolerance` in the parameters. A solver that does not
// converge is reported in FitSummary, never as a number presented as an estimate.
// Method of moments: the parameters that reproduce the sample mean and variance (and skewness
// for the three-parameter families).
// Standard errors: square roots of the diagonal of the inverse observed information matrix
// (the Hessian of -log L at the estimate). NaN where the information matrix is singular or the
// regularity conditions fail (uniform, shifted families at the boundary); the summary says so.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "mixlab/stats/distribution.h"
#include "mixlab/stats/random.h"

namespace mixlab::stats {

enum class FitMethod { mle, moments };
std::string_view to_string(FitMethod method);
FitMethod parse_fit_method(std::string_view name);  // "mle" | "moments"

struct FitOptions {
  FitMethod method = FitMethod::mle;
  double relative_tolerance = 1e-10;  // on the parameters, for iterative MLE
  int max_iterations = 500;
};

// FitSummary (why the estimator stopped) is in family.h, next to the estimators that fill it.
struct FitResult {
  Distribution distribution;
  std::vector<double> std_errors;  // one per parameter, NaN where undefined
  double log_likelihood = 0.0;
  double aic = 0.0;  // 2k - 2 log L
  double bic = 0.0;  // k log n - 2 log L
  FitSummary summary;
};

/// Why `family` cannot be fitted to `data`, or nullopt when it can (for example "data has values
/// <= 0, the lognormal support is x > 0").
std::optional<std::string> why_not_applicable(Family family, std::span<const double> data);

/// Fits one family. Throws InputError when why_not_applicable() gives a reason, or for fewer than
/// 3 values or zero variance; throws ComputationError when the solver fails to converge.
FitResult fit(Family family, std::span<const double> data, const FitOptions& options = {});

/// Parametric-bootstrap percentile confidence intervals for the parameters of `fitted`:
/// `replicates` samples of size n drawn from fitted.distribution, each refitted with `options`.
struct ParameterInterval {
  double lower = 0.0;
  double upper = 0.0;
};
struct BootstrapIntervals {
  std::vector<ParameterInterval> intervals;  // one per parameter
  double level = 0.95;
  int replicates = 0;
  int failed = 0;  // replicates whose refit did not converge (left out)
};
BootstrapIntervals bootstrap_intervals(const FitResult& fitted, std::size_t n, int replicates,
                                       Engine& engine, double level = 0.95,
                                       const FitOptions& options = {});

}  // namespace mixlab::stats
