#include "mixlab/analyses/cracks.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <fmt/core.h>

#include "mixlab/analyses/errors.h"

namespace mixlab::analyses {

CrackCounts count_cracks(const dem::Model& model, const dem::Snapshot& snapshot) {
  std::vector<std::pair<std::size_t, std::size_t>> intact;
  for (const auto& c : snapshot.contacts)
    if (!c.wall && c.bonded) intact.emplace_back(std::min(c.i, c.j), std::max(c.i, c.j));
  std::sort(intact.begin(), intact.end());
  CrackCounts out;
  for (std::size_t k = 0; k < model.bonds.size(); ++k) {
    const auto& b = model.bonds[k];
    if (b.i >= snapshot.disks.size() || b.j >= snapshot.disks.size())
      throw AnalysisInputError(fmt::format(
          "count_cracks: model bond {} joins disks {} and {}, but the snapshot has {} disks", k,
          b.i, b.j, snapshot.disks.size()));
    const auto type = static_cast<std::size_t>(model.type_of(b.i, b.j));
    if (type >= 3) continue;  // ball-ball bonds only
    ++out.initial[type];
    const std::pair key{std::min(b.i, b.j), std::max(b.i, b.j)};
    if (!std::binary_search(intact.begin(), intact.end(), key)) ++out.broken[type];
  }
  out.total_broken = out.broken[0] + out.broken[1] + out.broken[2];
  for (std::size_t t = 0; t < 3; ++t) {
    if (out.total_broken > 0)
      out.percent[t] =
          100.0 * static_cast<double>(out.broken[t]) / static_cast<double>(out.total_broken);
    if (out.initial[t] > 0)
      out.percent_of_initial[t] =
          100.0 * static_cast<double>(out.broken[t]) / static_cast<double>(out.initial[t]);
  }
  return out;
}

double energy_to_peak(const std::vector<dem::lab::LoadPoint>& curve, std::size_t peak_index,
                      dem::lab::LabTest test, double size_m, double width_m, double thickness_m) {
  if (curve.empty()) throw AnalysisInputError("energy_to_peak: curve is empty");
  if (peak_index >= curve.size())
    throw AnalysisInputError(fmt::format(
        "energy_to_peak: peak_index is {}, but the curve has {} points", peak_index, curve.size()));
  if (!(size_m > 0.0) || !std::isfinite(size_m))
    throw AnalysisInputError(fmt::format("energy_to_peak: size_m is {}, but must be > 0", size_m));
  double energy = 0.0;
  for (std::size_t k = 1; k <= peak_index; ++k) {
    const double s0 =
        dem::lab::strength_from_load(test, curve[k - 1].load, size_m, width_m, thickness_m);
    const double s1 =
        dem::lab::strength_from_load(test, curve[k].load, size_m, width_m, thickness_m);
    const double de = (curve[k].displacement - curve[k - 1].displacement) / size_m;
    energy += 0.5 * (s0 + s1) * de;
  }
  return energy;
}

}  // namespace mixlab::analyses
