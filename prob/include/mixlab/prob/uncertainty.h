#pragma once
// A 5-95 % band on the crushing probability curve from the uncertainty of the fitted g and h.
//
// Two sources:
//  - a covariance matrix of the parameters (a, b, c, d, then h's parameters in stats order):
//    parameter sets are drawn from the multivariate normal N(centre, covariance) as
//    centre + L z, L the Cholesky factor (a zero-variance parameter gets a zero column), z
//    standard normals by inversion of a seeded engine (z = -sqrt(2) erfc^-1(2u)); a draw that
//    leaves the valid range (b <= -1, c <= 0, a < 0, sd <= 0, no mass on the range ...) is
//    rejected and counted;
//  - replicate models (for example bootstrap refits from forcefit and fit).
// Each set gives a curve with the centre's range and conventions; the band at each Fbar is the
// empirical quantile (linear interpolation, R type 7) of the curves there.
#include <span>
#include <vector>

#include "mixlab/prob/crushing.h"
#include "mixlab/stats/random.h"

namespace mixlab::prob {

struct BandOptions {
  int draws = 200;  // parameter sets drawn (covariance source)
  double lower_level = 0.05;
  double upper_level = 0.95;
  CrushingOptions crushing;
};

struct ProbabilityBand {
  std::vector<double> fbar;
  std::vector<double> lower;
  std::vector<double> median;
  std::vector<double> upper;
  double lower_level = 0.05;
  double upper_level = 0.95;
  int curves = 0;    // parameter sets used
  int rejected = 0;  // draws outside the valid parameter range (covariance source)
};

/// Parameter vector of a model: a, b, c, d, then h's parameters.
std::vector<double> parameter_vector(const CrushingModel& model);

/// `covariance` is k x k row-major, k = 4 + h's parameter count; symmetric positive
/// semi-definite. Throws InputError for a wrong size, asymmetry, or a matrix that is not
/// positive semi-definite; ComputationError when more than 90 % of the draws are rejected.
ProbabilityBand band_from_covariance(const CrushingModel& centre,
                                     std::span<const double> covariance,
                                     std::span<const double> fbar, stats::Engine& engine,
                                     const BandOptions& options = {});

/// Band over the curves of given replicate models (at least 2).
ProbabilityBand band_from_replicates(std::span<const CrushingModel> replicates,
                                     std::span<const double> fbar, const BandOptions& options = {});

}  // namespace mixlab::prob
