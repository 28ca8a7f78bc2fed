#pragma once
// The crack-shares calibration (docs/calibration.md "Crack shares"): a grid over the aggregate's
// bond multiple k and the interface/matrix bond ratio r, the matrix recalibrated to the mixture's
// IDT strength at every grid point (calibrate_matrix), and the split of the bonds broken at the
// IDT peak compared with a lab split (the seed's chapter VI: matrix / interface / aggregate %).
//
//   shares      s_MM = 100 n_MM / n, s_AM = 100 n_AM / n, s_AA = 100 n_AA / n,
//               n = n_MM + n_AM + n_AA, the bonds broken at the peak
//   misfit      rms = sqrt( sum_i (s_i - s_i*)^2 / m ), over the m shares the lab states (points)
//   choice      the converged grid point of the smallest rms (the first in grid order on a tie)
//
// Nothing here prints; progress goes through the callbacks.
#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mixlab/dem/lab/calibration.h"
#include "mixlab/dem/materials.h"
#include "mixlab/dem/specimen/raster.h"

namespace mixlab::dem::lab {

/// Percent of the bonds broken at the IDT peak by type.
struct CrackShares {
  double matrix = 0.0;     // %, MM
  double interface = 0.0;  // %, AM
  double aggregate = 0.0;  // %, AA
  std::size_t total = 0;   // bonds broken at the peak; 0 gives all shares 0
};

/// From broken-bond counts indexed like ContactType (AA, MM, AM).
CrackShares crack_shares(const std::array<std::size_t, 3>& broken);

/// A lab split in %; an empty one is not stated and is no target.
struct ShareTargets {
  std::optional<double> matrix, interface, aggregate;
};

/// The misfit above in percentage points; +infinity when shares.total is 0 (no split to compare).
/// Throws CalibrationInputError when no target is stated.
double shares_rms(const CrackShares& shares, const ShareTargets& targets);

/// `start` with the AM bond strengths (normal and shear) set to `ratio` x the MM ones. Throws
/// CalibrationInputError for a ratio below 1 or not finite: the seed states its interface bonds
/// are stronger than its matrix bonds.
Materials with_interface_ratio(const Materials& start, double ratio);

struct SharesPoint {
  double aggregate_multiple = 0.0;      // k
  double interface_ratio = 0.0;         // r
  MatrixCalibration calibration;        // the MM scale of this point (its materials: the preset)
  std::array<std::size_t, 3> broken{};  // AA, MM, AM broken at the peak (of the first specimen)
  CrackShares shares;
  double rms = 0.0;  // percentage points
};

struct SharesCalibrationOptions {
  std::vector<double> aggregate_multiples{1.5, 2.0, 3.0};  // k, each > 0
  std::vector<double> interface_ratios{1.0, 1.5, 2.0};     // r, each >= 1
  MatrixCalibrationOptions matrix;                         // the strength search of every point
  std::function<void(double k, double r)> on_point_start;
  std::function<void(const SharesPoint&)> on_point;
};

struct SharesCalibration {
  /// converged when a point was chosen; max_iterations when none (each point's calibration
  /// status says why).
  SearchStatus status = SearchStatus::max_iterations;
  std::vector<SharesPoint> points;    // k major, r minor, in the given order
  std::optional<std::size_t> chosen;  // into points
  std::string reason;
};

/// For every (k, r): `start` (the mixture start with its own calibration record) with AM = r x MM
/// (with_interface_ratio), converted to the raster's resolution (at_resolution), with the aggregate
/// `aggregate_of(k)` (with_aggregate); its MM and AM bonds scaled by calibrate_matrix to
/// `target_strength` (Pa); the shares read from the search's evaluation at the factor found (no
/// second IDT). Throws CalibrationInputError for an empty grid, a k not finite and > 0, an r below
/// 1, or no stated target; the errors of calibrate_matrix otherwise.
SharesCalibration calibrate_shares(const specimen::Raster& mixture, const Materials& start,
                                   const std::function<Materials(double)>& aggregate_of,
                                   double target_strength, const ShareTargets& targets,
                                   const SharesCalibrationOptions& options);

}  // namespace mixlab::dem::lab
