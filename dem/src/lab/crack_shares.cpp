// The crack-shares calibration (crack_shares.h).
#include "mixlab/dem/lab/crack_shares.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "../text.h"
#include "mixlab/dem/lab/specimen_model.h"

namespace mixlab::dem::lab {

CrackShares crack_shares(const std::array<std::size_t, 3>& broken) {
  CrackShares s;
  s.total = broken[0] + broken[1] + broken[2];
  if (s.total == 0) return s;
  const double n = static_cast<double>(s.total);
  const auto share = [&](ContactType t) {
    return 100.0 * static_cast<double>(broken[static_cast<std::size_t>(t)]) / n;
  };
  s.aggregate = share(ContactType::aggregate_aggregate);
  s.matrix = share(ContactType::matrix_matrix);
  s.interface = share(ContactType::aggregate_matrix);
  return s;
}

double shares_rms(const CrackShares& shares, const ShareTargets& targets) {
  double sum = 0.0;
  int stated = 0;
  for (const auto& [achieved, target] :
       {std::pair{shares.matrix, targets.matrix}, std::pair{shares.interface, targets.interface},
        std::pair{shares.aggregate, targets.aggregate}}) {
    if (!target) continue;
    sum += (achieved - *target) * (achieved - *target);
    ++stated;
  }
  if (stated == 0) throw CalibrationInputError("shares_rms: no share target is stated");
  if (shares.total == 0) return std::numeric_limits<double>::infinity();
  return std::sqrt(sum / stated);
}

Materials with_interface_ratio(const Materials& start, double ratio) {
  if (!(std::isfinite(ratio) && ratio >= 1.0))
    throw CalibrationInputError(detail::format(
        "with_interface_ratio: the AM/MM bond ratio is {}, but must be >= 1 (the seed's interface "
        "bonds are stronger than its matrix bonds)",
        ratio));
  Materials out = start;
  const ContactParams& mm = start.contacts[ContactType::matrix_matrix];
  ContactParams& am = out.contacts[ContactType::aggregate_matrix];
  am.bond_normal = ratio * mm.bond_normal;
  am.bond_shear = ratio * mm.bond_shear;
  return out;
}

namespace {

void check_grid(const SharesCalibrationOptions& o, const ShareTargets& targets) {
  if (o.aggregate_multiples.empty() || o.interface_ratios.empty())
    throw CalibrationInputError(detail::format(
        "calibrate_shares: the grid is empty ({} aggregate multiples, {} interface ratios)",
        o.aggregate_multiples.size(), o.interface_ratios.size()));
  for (double k : o.aggregate_multiples)
    if (!(std::isfinite(k) && k > 0.0))
      throw CalibrationInputError(
          detail::format("calibrate_shares: aggregate multiple {} must be finite and > 0", k));
  for (double r : o.interface_ratios) (void)with_interface_ratio(Materials{}, r);
  (void)shares_rms(CrackShares{}, targets);  // throws when no target is stated
}

// The first converged point of the smallest finite rms.
std::optional<std::size_t> choose(const std::vector<SharesPoint>& points) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const SharesPoint& p = points[i];
    if (p.calibration.status != SearchStatus::converged || !std::isfinite(p.rms)) continue;
    if (!best || p.rms < points[*best].rms) best = i;
  }
  return best;
}

}  // namespace

SharesCalibration calibrate_shares(const specimen::Raster& mixture, const Materials& start,
                                   const std::function<Materials(double)>& aggregate_of,
                                   double target_strength, const ShareTargets& targets,
                                   const SharesCalibrationOptions& options) {
  check_grid(options, targets);
  const double d = mixture.pixel_size_m(), t = options.matrix.thickness_m;
  SharesCalibration out;
  for (double k : options.aggregate_multiples) {
    const Materials aggregate = aggregate_of(k);
    for (double r : options.interface_ratios) {
      if (options.on_point_start) options.on_point_start(k, r);
      const Materials point_start =
          with_aggregate(at_resolution(with_interface_ratio(start, r), d, t), aggregate);
      SharesPoint p;
      p.aggregate_multiple = k, p.interface_ratio = r;
      p.calibration = calibrate_matrix(mixture, point_start, target_strength, options.matrix);
      if (!p.calibration.specimen_broken_at_peak.empty())
        p.broken = p.calibration.specimen_broken_at_peak.front();
      p.shares = crack_shares(p.broken);
      p.rms = shares_rms(p.shares, targets);
      if (options.on_point) options.on_point(p);
      out.points.push_back(std::move(p));
    }
  }
  out.chosen = choose(out.points);
  const auto converged = std::count_if(out.points.begin(), out.points.end(), [](const auto& p) {
    return p.calibration.status == SearchStatus::converged;
  });
  out.status = out.chosen ? SearchStatus::converged : SearchStatus::max_iterations;
  out.reason = out.chosen ? detail::format("the smallest rms of the {} converged of {} points",
                                           converged, out.points.size())
                          : detail::format(
                                "none of the {} points has a converged strength "
                                "calibration with bonds broken at its peak",
                                out.points.size());
  return out;
}

}  // namespace mixlab::dem::lab
