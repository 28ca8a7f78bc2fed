#pragma once
// Internal-force statistics of a load stage (seed chapter III, tables 3.4 to 3.7, figures 3.6 to
// 3.9), computed from a snapshot (mixlab/dem/measure.h) of a run whose bonds do not break (the
// seed multiplies every bond strength by 10 for the force analysis).
//
// Only disk-disk contacts count (wall contacts are the loads, not internal forces). Per contact:
//   compression = Fn        where Fn > 0  (N, normal force, compression positive)
//   tension     = -Fn       where Fn < 0  (only an intact bond carries tension)
//   shear       = |Fs|      every contact
// A component's statistics are over the contacts where it is present: count, maximum, mean and
// third quartile (Q3: the 0.75 quantile with linear interpolation between order statistics,
// Hyndman & Fan 1996 type 7, R's default quantile()). Groups: AA, MM, AM and all contacts.
// The "maximum internal force" of a stage (table 3.4) is the largest of these three components
// over all contacts, i.e. max over contacts of max(|Fn|, |Fs|) (the seed's force magnitude).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "mixlab/dem/measure.h"

namespace mixlab::analyses {

enum class ForceComponent : std::uint8_t { compression = 0, shear = 1, tension = 2 };
inline constexpr std::array<ForceComponent, 3> all_force_components{
    ForceComponent::compression, ForceComponent::shear, ForceComponent::tension};
std::string_view to_string(ForceComponent component);  // "compression", "shear", "tension"

/// Contact groups of the tables: the three ball-ball contact types and all of them together.
enum class ContactGroup : std::uint8_t { aa = 0, mm = 1, am = 2, all = 3 };
inline constexpr std::array<ContactGroup, 4> all_contact_groups{
    ContactGroup::aa, ContactGroup::mm, ContactGroup::am, ContactGroup::all};
std::string_view to_string(ContactGroup group);  // "AA", "MM", "AM", "all"

struct ForceSummary {
  std::size_t count = 0;
  double max = 0.0;   // N (0 when count is 0)
  double mean = 0.0;  // N
  double q3 = 0.0;    // N
};

/// The type-7 quantile of `values` at probability p in [0, 1] (stats::quantile_type7,
/// mixlab/stats/quantile.h), in the unit of the values. Throws AnalysisInputError for an empty
/// sample or p outside [0, 1].
double quantile_type7(std::vector<double> values, double p);

/// count, max, mean, Q3 of `values` (all zero for an empty sample).
ForceSummary summarise(const std::vector<double>& values);

/// The component's values over the group's disk-disk contacts, in snapshot order.
std::vector<double> component_values(const dem::Snapshot& snapshot, ContactGroup group,
                                     ForceComponent component);

struct StageForces {
  /// [group][component], indexed by ContactGroup and ForceComponent.
  std::array<std::array<ForceSummary, 3>, 4> table{};
  double max_internal = 0.0;  // N, max over contacts of max(|Fn|, |Fs|)
  const ForceSummary& at(ContactGroup g, ForceComponent c) const {
    return table[static_cast<std::size_t>(g)][static_cast<std::size_t>(c)];
  }
};

StageForces stage_forces(const dem::Snapshot& snapshot);

/// Normalised compression forces (seed section 3.6, figure 3.9): the compression of every
/// disk-disk contact that touches aggregate (AA and AM), divided by the force the aggregate's
/// compressive strength sigma_c allows over the contact's area, sigma_c * d * t (d the contact
/// width = the pixel size, t the thickness; docs/design.md "Units and conventions": a contact
/// carries a stress over d t). Dimensionless; 1 means the contact is at the aggregate's compressive
/// strength. The seed divides the force by the strength without stating the area; with a fixed d
/// and t the ranking of aggregates is the same.
struct GrainForce {
  std::int32_t grain = -1;
  std::size_t contacts = 0;  // compressed AA/AM contacts touching the grain
  double max_normalised = 0.0;
  double mean_normalised = 0.0;
};

struct NormalisedCompression {
  std::vector<double> values;  // one per compressed AA/AM contact, snapshot order
  ForceSummary summary;        // of `values` (dimensionless)
  std::vector<GrainForce>
      grains;  // ascending grain id; grains without a compressed contact omitted
};

/// Throws AnalysisInputError when strength_pa, pixel_m or thickness_m is not finite and > 0.
NormalisedCompression normalised_compression(const dem::Snapshot& snapshot, double strength_pa,
                                             double pixel_m, double thickness_m);

/// Competition ranking ("1224"): rank 1 for the smallest value when `ascending`, for the largest
/// otherwise; equal values share the best rank. Throws AnalysisInputError for a NaN.
std::vector<int> competition_rank(const std::vector<double>& values, bool ascending);

}  // namespace mixlab::analyses
