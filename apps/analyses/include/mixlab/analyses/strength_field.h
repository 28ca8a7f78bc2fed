#pragma once
// Aggregate bond strengths that vary over a specimen: drawn per contact from a distribution
// (strength variability, seed figure 3.10) or set per grain from two aggregates (blending of a
// hard and a soft aggregate, seed chapter IV).
//
// Both act on the AA (aggregate-aggregate) bonds of a Model, which stand for the aggregate's own
// strength (a bond inside a grain) in the seed's model; MM and AM bonds are left as they are.
// Randomness: only from the passed engine, through stats::uniform_open01 and quantiles
// (inversion), so a seed gives the same bits on every platform.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mixlab/dem/model.h"
#include "mixlab/stats/distribution.h"
#include "mixlab/stats/random.h"

namespace mixlab::analyses {

/// Multiplies the normal and shear strength of every AA bond, in Model::bonds order, by one draw
/// X of `multiplier` truncated below at `lower_bound` (by inversion of the truncated CDF:
/// X = Q(F(lb) + U (1 - F(lb))), U = uniform_open01), so a normal law of mean 1 and CoV c never
/// gives a strength <= lower_bound. Returns the number of bonds changed. Throws
/// AnalysisInputError when lower_bound is not finite or leaves no probability (F(lb) = 1).
std::size_t draw_aggregate_bond_strengths(dem::Model& model, const stats::Distribution& multiplier,
                                          double lower_bound, stats::Engine& engine);

/// The aggregate grain ids of a model (disks with grain >= 0), ascending and unique.
std::vector<std::int32_t> grain_ids(const dem::Model& model);

/// s = round(n p / 100) of the n grains (half away from zero), chosen uniformly at random without
/// replacement (partial Fisher-Yates over `grains` in the given order), returned ascending.
/// Throws AnalysisInputError when percent is outside [0, 100].
std::vector<std::int32_t> choose_soft_grains(const std::vector<std::int32_t>& grains,
                                             double percent, stats::Engine& engine);

/// Makes the grains in `soft` (ascending, as from choose_soft_grains) soft: every AA bond with at
/// least one disk in a soft grain gets its normal strength times normal_factor and its shear
/// strength times shear_factor (a bond between a hard and a soft grain is as weak as the soft
/// aggregate). Returns the number of bonds changed. Throws AnalysisInputError for a factor that is
/// not finite and > 0.
std::size_t soften_grains(dem::Model& model, const std::vector<std::int32_t>& soft,
                          double normal_factor, double shear_factor);

/// Segregation measure (seed figure 4.9: the IDT's largest tensile stress is at the centre, so a
/// soft centre weakens the specimen): the share of aggregate disks within `radius_m` of the origin
/// (the specimen centre) that belong to soft grains, in [0, 1]. Throws AnalysisInputError when the
/// radius is not > 0 or no aggregate disk lies inside it.
double central_soft_share(const dem::Model& model, const std::vector<std::int32_t>& soft,
                          double radius_m);

/// The share of all aggregate disks that belong to soft grains (the blend's achieved soft
/// percentage by area / 100). 0 for a model without aggregate.
double soft_area_share(const dem::Model& model, const std::vector<std::int32_t>& soft);

}  // namespace mixlab::analyses
