#include "mixlab/prob/uncertainty.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <boost/math/special_functions/erf.hpp>

#include "mixlab/prob/errors.h"
#include "mixlab/stats/quantile.h"

namespace mixlab::prob {
namespace {

// Lower Cholesky factor of a PSD matrix; a pivot <= 1e-14 of the diagonal scale is a zero column.
std::vector<double> cholesky_psd(std::span<const double> m, std::size_t k) {
  double scale = 0.0;
  for (std::size_t i = 0; i < k; ++i) scale = std::max(scale, std::fabs(m[i * k + i]));
  std::vector<double> L(k * k, 0.0);
  for (std::size_t j = 0; j < k; ++j) {
    double diag = m[j * k + j];
    for (std::size_t p = 0; p < j; ++p) diag -= L[j * k + p] * L[j * k + p];
    if (diag < -1e-10 * scale)
      throw InputError("band_from_covariance: covariance is not positive semi-definite (pivot " +
                       std::to_string(j) + " is " + std::to_string(diag) + ")");
    if (diag <= 1e-14 * scale) continue;  // zero-variance direction
    const double ljj = std::sqrt(diag);
    L[j * k + j] = ljj;
    for (std::size_t i = j + 1; i < k; ++i) {
      double s = m[i * k + j];
      for (std::size_t p = 0; p < j; ++p) s -= L[i * k + p] * L[j * k + p];
      L[i * k + j] = s / ljj;
    }
  }
  return L;
}

CrushingModel with_parameters(const CrushingModel& centre, const std::vector<double>& x) {
  const auto& h = centre.strength.distribution();
  std::vector<double> hp(x.begin() + 4, x.end());
  return {ForcePdf(x[0], x[1], x[2], x[3]),
          StrengthModel(stats::Distribution(h.family(), hp), centre.strength.min(),
                        centre.strength.max()),
          centre.force_convention, centre.strength_convention};
}

ProbabilityBand band_of(const std::vector<std::vector<double>>& curves,
                        std::span<const double> fbar, const BandOptions& o) {
  ProbabilityBand band;
  band.fbar.assign(fbar.begin(), fbar.end());
  band.lower_level = o.lower_level;
  band.upper_level = o.upper_level;
  band.curves = static_cast<int>(curves.size());
  std::vector<double> column(curves.size());
  for (std::size_t j = 0; j < fbar.size(); ++j) {
    for (std::size_t i = 0; i < curves.size(); ++i) column[i] = curves[i][j];
    std::sort(column.begin(), column.end());
    band.lower.push_back(stats::quantile_type7_sorted(column, o.lower_level));
    band.median.push_back(stats::quantile_type7_sorted(column, 0.5));
    band.upper.push_back(stats::quantile_type7_sorted(column, o.upper_level));
  }
  return band;
}

std::vector<double> curve_values(const CrushingModel& m, std::span<const double> fbar,
                                 const CrushingOptions& o) {
  CrushingProbability p(m, o);
  std::vector<double> v;
  v.reserve(fbar.size());
  for (double f : fbar) v.push_back(p.probability(f).probability);
  return v;
}

void check_levels(const BandOptions& o) {
  if (!(o.lower_level > 0.0 && o.lower_level < o.upper_level && o.upper_level < 1.0))
    throw InputError("band: levels must satisfy 0 < lower < upper < 1 (got " +
                     std::to_string(o.lower_level) + ", " + std::to_string(o.upper_level) + ")");
}

}  // namespace

std::vector<double> parameter_vector(const CrushingModel& model) {
  const auto& k = model.force.coefficients();
  std::vector<double> x{k.a, k.b, k.c, k.d};
  for (double p : model.strength.distribution().parameters()) x.push_back(p);
  return x;
}

ProbabilityBand band_from_covariance(const CrushingModel& centre,
                                     std::span<const double> covariance,
                                     std::span<const double> fbar, stats::Engine& engine,
                                     const BandOptions& options) {
  check_levels(options);
  if (options.draws < 2)
    throw InputError("band_from_covariance: draws is " + std::to_string(options.draws) +
                     ", but must be >= 2");
  const std::vector<double> mu = parameter_vector(centre);
  const std::size_t k = mu.size();
  if (covariance.size() != k * k)
    throw InputError("band_from_covariance: covariance has " + std::to_string(covariance.size()) +
                     " entries, but the model has " + std::to_string(k) +
                     " parameters (a, b, c, "
                     "d and the strength distribution's), so " +
                     std::to_string(k * k) + " are needed");
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j) {
      const double x = covariance[i * k + j], y = covariance[j * k + i];
      if (!std::isfinite(x) || std::fabs(x - y) > 1e-9 * (std::fabs(x) + std::fabs(y)))
        throw InputError("band_from_covariance: covariance is not finite and symmetric at (" +
                         std::to_string(i) + ", " + std::to_string(j) + ")");
    }
  const std::vector<double> L = cholesky_psd(covariance, k);
  std::vector<std::vector<double>> curves;
  int rejected = 0;
  std::vector<double> z(k), x(k);
  while (static_cast<int>(curves.size()) < options.draws) {
    for (std::size_t i = 0; i < k; ++i)
      z[i] = -std::sqrt(2.0) * boost::math::erfc_inv(2.0 * stats::uniform_open01(engine));
    for (std::size_t i = 0; i < k; ++i) {
      x[i] = mu[i];
      for (std::size_t j = 0; j <= i; ++j) x[i] += L[i * k + j] * z[j];
    }
    try {
      curves.push_back(curve_values(with_parameters(centre, x), fbar, options.crushing));
    } catch (const std::invalid_argument&) {
      if (++rejected > 9 * options.draws)
        throw ComputationError("band_from_covariance: " + std::to_string(rejected) +
                               " of the draws left the valid parameter range; the covariance is "
                               "too wide for a normal approximation");
    }
  }
  ProbabilityBand band = band_of(curves, fbar, options);
  band.rejected = rejected;
  return band;
}

ProbabilityBand band_from_replicates(std::span<const CrushingModel> replicates,
                                     std::span<const double> fbar, const BandOptions& options) {
  check_levels(options);
  if (replicates.size() < 2)
    throw InputError("band_from_replicates: " + std::to_string(replicates.size()) +
                     " replicate(s), but at least 2 are needed");
  std::vector<std::vector<double>> curves;
  for (const auto& m : replicates) curves.push_back(curve_values(m, fbar, options.crushing));
  return band_of(curves, fbar, options);
}

}  // namespace mixlab::prob
