#pragma once
// Comparison of the DEM broken-bond curve with the analytic crushing probability (step 6 of
// verify.h).
//
// Both curves are sampled at the same abscissae, the DEM's recorded Fbar values (N, ascending):
// dem[i] = broken AA bonds / initial AA bonds, analytic[i] = P(Fbar_i) (prob/crushing.h).
//   difference d_i   = dem[i] - analytic[i]
//   parting index    = the first i with |d_i| > tolerance (the curves part there: the seed's
//                      finding that the independence assumption of eq. 5.8 fails at high force)
//   largest agreement difference = max |d_i| over i < parting index (all i if they never part)
// A DEM breakage limit at level q is the Fbar where the DEM curve first reaches q, by linear
// interpolation between the recorded points around the crossing (nullopt if it never reaches q).
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace mixlab::workflows {

struct CurveComparison {
  std::size_t points = 0;
  double tolerance = 0.0;
  std::optional<std::size_t> parting_index;   // into the abscissae
  std::optional<double> parting_fbar;         // N
  double largest_agreement_difference = 0.0;  // max |d| before parting (signed value below)
  double largest_agreement_signed = 0.0;
  std::optional<double> agreement_upto_fbar;  // N, last abscissa before parting
  double largest_difference = 0.0;            // max |d| over all points
  double largest_difference_fbar = 0.0;       // N, where
  double largest_difference_signed = 0.0;
};

/// Throws std::invalid_argument when the three spans differ in length, are empty, fbar is not
/// strictly ascending, or tolerance is not > 0.
CurveComparison compare_curves(std::span<const double> fbar, std::span<const double> dem,
                               std::span<const double> analytic, double tolerance);

/// The abscissa where `y` (over ascending `x`) first reaches `level`, linearly interpolated; the
/// first x if y[0] >= level already; nullopt if it never does. Throws std::invalid_argument for
/// spans of different or zero length.
std::optional<double> first_crossing(std::span<const double> x, std::span<const double> y,
                                     double level);

}  // namespace mixlab::workflows
