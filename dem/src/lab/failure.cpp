#include "mixlab/dem/lab/failure.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "../text.h"
#include "mixlab/dem/errors.h"

namespace mixlab::dem::lab {

std::string_view to_string(FailurePattern pattern) {
  switch (pattern) {
    case FailurePattern::none:
      return "none";
    case FailurePattern::axial_split:
      return "axial_split";
    case FailurePattern::platen_crushing:
      return "platen_crushing";
    case FailurePattern::distributed:
      return "distributed";
  }
  return "?";
}

FailureRegions regions_for(double half_height) {
  if (!(std::isfinite(half_height) && half_height > 0.0))
    throw DemInputError(detail::format(
        "regions_for: half_height is {} m, but must be finite and > 0", half_height));
  return {half_height, 0.25 * half_height, 0.5 * half_height, 0.1 * half_height};
}

namespace {
void add(BreakCounts& c, BondOutcome how) {
  if (how == BondOutcome::broken_tension) ++c.tension;
  if (how == BondOutcome::broken_shear) ++c.shear;
}
}  // namespace

FailureMode classify_failure(const Model& model, const Snapshot& snapshot,
                             const FailureRegions& regions) {
  FailureMode mode;
  if (snapshot.disks.size() != model.disks.size())
    throw DemInputError(
        detail::format("classify_failure: the snapshot has {} disks, but the model {}",
                       snapshot.disks.size(), model.disks.size()));
  // The snapshot's ball-ball contacts by disk pair (i < j), for the bonds still listed.
  std::map<std::pair<std::size_t, std::size_t>, const ContactSnapshot*> listed;
  for (const ContactSnapshot& c : snapshot.contacts)
    if (!c.wall) listed[{std::min(c.i, c.j), std::max(c.i, c.j)}] = &c;
  for (const Bond& b : model.bonds) {
    const auto type = static_cast<std::size_t>(model.type_of(b.i, b.j));
    if (type >= 3) continue;
    // An AA bond between two grains glues touching stones: counted apart, not as aggregate.
    const bool stone = type == static_cast<std::size_t>(ContactType::aggregate_aggregate) &&
                       model.disks[b.i].grain != model.disks[b.j].grain;
    if (stone)
      ++mode.initial_stone_bonds;
    else
      ++mode.initial_bonds[type];
    const auto it = listed.find({std::min(b.i, b.j), std::max(b.i, b.j)});
    if (it != listed.end() && it->second->bonded) continue;
    const BondOutcome how = it != listed.end() ? it->second->broke : BondOutcome::intact;
    const Vec2 a = snapshot.disks[b.i].position, c = snapshot.disks[b.j].position;
    const Vec2 mid{0.5 * (a.x + c.x), 0.5 * (a.y + c.y)};
    auto count = [&](BreakCounts& k) {
      if (how == BondOutcome::intact)
        ++k.separated;  // broke, then the disks separated
      else
        add(k, how);
    };
    count(stone ? mode.stone_contacts : mode.by_type[type]);
    count(mode.all);
    if (std::abs(mid.y) > regions.half_height - regions.near_platen_depth) count(mode.near_platens);
    if (std::abs(mid.y) < regions.central_half_height) count(mode.central);
    if (std::abs(mid.x) < regions.band_half_width) count(mode.axial_band);
  }
  const double n = static_cast<double>(mode.all.total());
  if (n == 0.0) {
    mode.pattern = FailurePattern::none;
  } else if (static_cast<double>(mode.near_platens.total()) >= 0.5 * n) {
    mode.pattern = FailurePattern::platen_crushing;
  } else if (static_cast<double>(mode.axial_band.total()) >= 0.5 * n) {
    mode.pattern = FailurePattern::axial_split;
  } else {
    mode.pattern = FailurePattern::distributed;
  }
  return mode;
}

double central_horizontal_stress(const Snapshot& snapshot, double pixel_m, double thickness_m,
                                 double half_window_m) {
  if (!(pixel_m > 0.0) || !(thickness_m > 0.0) || !(half_window_m > 0.0))
    throw DemInputError(detail::format(
        "central_horizontal_stress: pixel {} m, thickness {} m, half window {} m, but all must be "
        "> 0",
        pixel_m, thickness_m, half_window_m));
  const double cos25 = std::cos(25.0 * 3.14159265358979323846 / 180.0);
  double sum = 0.0;
  std::size_t count = 0;
  for (const ContactSnapshot& c : snapshot.contacts) {
    if (c.wall || !c.bonded) continue;
    if (std::abs(c.point.x) >= 0.5 * pixel_m || std::abs(c.point.y) >= half_window_m) continue;
    if (std::abs(c.normal.x) < cos25) continue;
    sum += -c.fn;
    ++count;
  }
  if (count == 0)
    throw DemInputError(
        detail::format("central_horizontal_stress: no intact bond crosses x = 0 within |y| < {} m",
                       half_window_m));
  return sum / static_cast<double>(count) / (pixel_m * thickness_m);
}

}  // namespace mixlab::dem::lab
