#pragma once
// Summaries of repeated runs: mean and sample standard deviation, strength reduction against a
// reference, percent change (lab comparison, seed table 4.2), and the iso-reduction lines of a
// blending chart (seed figure 4.21).
#include <cstddef>
#include <optional>
#include <vector>

namespace mixlab::analyses {

struct MeanSd {
  std::size_t n = 0;
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation (divisor n - 1); 0 for n < 2
};

/// Throws AnalysisInputError for an empty sample or a non-finite value.
MeanSd mean_sd(const std::vector<double>& values);

/// 100 (1 - value / reference): the strength reduction of seed table 4.1 (positive = weaker).
/// Throws AnalysisInputError when reference is not finite and > 0.
double reduction_percent(double value, double reference);

/// 100 (value - reference) / reference: the percent change of seed table 4.2 against the 0 % soft
/// blend (negative = weaker). Throws AnalysisInputError when reference is not finite and > 0.
double percent_change(double value, double reference);

/// The smallest x at which the piecewise-linear curve through (x[k], y[k]) (x ascending) first
/// reaches `level` (y[k] < level <= y[k+1], linearly interpolated; x[0] if y[0] >= level); empty
/// when the curve never reaches it. One point of an iso-line of the blending chart: the soft
/// percentage at which a hard/soft ratio's reduction reaches the level. Throws
/// AnalysisInputError when the sizes differ or x is not strictly ascending.
std::optional<double> first_crossing(const std::vector<double>& x, const std::vector<double>& y,
                                     double level);

}  // namespace mixlab::analyses
