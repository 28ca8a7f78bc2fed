#include "mixlab/analyses/forces.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <fmt/core.h>

#include "mixlab/analyses/errors.h"
#include "mixlab/stats/quantile.h"

namespace mixlab::analyses {

std::string_view to_string(ForceComponent component) {
  switch (component) {
    case ForceComponent::compression:
      return "compression";
    case ForceComponent::shear:
      return "shear";
    case ForceComponent::tension:
      return "tension";
  }
  return "?";
}

std::string_view to_string(ContactGroup group) {
  switch (group) {
    case ContactGroup::aa:
      return "AA";
    case ContactGroup::mm:
      return "MM";
    case ContactGroup::am:
      return "AM";
    case ContactGroup::all:
      return "all";
  }
  return "?";
}

double quantile_type7(std::vector<double> values, double p) {
  if (values.empty())
    throw AnalysisInputError("quantile_type7: values is empty, but needs >= 1 value");
  if (!(p >= 0.0 && p <= 1.0))
    throw AnalysisInputError(fmt::format("quantile_type7: p is {}, but must be in [0, 1]", p));
  return stats::quantile_type7(std::move(values), p);
}

ForceSummary summarise(const std::vector<double>& values) {
  ForceSummary s;
  s.count = values.size();
  if (values.empty()) return s;
  double sum = 0.0;
  s.max = values.front();
  for (double v : values) sum += v, s.max = std::max(s.max, v);
  s.mean = sum / static_cast<double>(values.size());
  s.q3 = quantile_type7(values, 0.75);
  return s;
}

namespace {

bool in_group(const dem::ContactSnapshot& c, ContactGroup group) {
  if (c.wall) return false;
  if (c.type != dem::ContactType::aggregate_aggregate &&
      c.type != dem::ContactType::matrix_matrix && c.type != dem::ContactType::aggregate_matrix)
    return false;
  return group == ContactGroup::all ||
         static_cast<std::size_t>(c.type) == static_cast<std::size_t>(group);
}

// The component of one contact, or a negative number when it is absent (no compression in a
// contact under tension and vice versa).
double component_of(const dem::ContactSnapshot& c, ForceComponent component) {
  switch (component) {
    case ForceComponent::compression:
      return c.fn > 0.0 ? c.fn : -1.0;
    case ForceComponent::tension:
      return c.fn < 0.0 ? -c.fn : -1.0;
    case ForceComponent::shear:
      return std::abs(c.fs);
  }
  return -1.0;
}

void require_positive(const char* function, const char* name, double value) {
  if (!(std::isfinite(value) && value > 0.0))
    throw AnalysisInputError(
        fmt::format("{}: {} is {}, but must be finite and > 0", function, name, value));
}

}  // namespace

std::vector<double> component_values(const dem::Snapshot& snapshot, ContactGroup group,
                                     ForceComponent component) {
  std::vector<double> out;
  for (const auto& c : snapshot.contacts) {
    if (!in_group(c, group)) continue;
    const double v = component_of(c, component);
    if (v >= 0.0) out.push_back(v);
  }
  return out;
}

StageForces stage_forces(const dem::Snapshot& snapshot) {
  StageForces s;
  for (ContactGroup g : all_contact_groups)
    for (ForceComponent c : all_force_components)
      s.table[static_cast<std::size_t>(g)][static_cast<std::size_t>(c)] =
          summarise(component_values(snapshot, g, c));
  for (const auto& c : snapshot.contacts)
    if (in_group(c, ContactGroup::all))
      s.max_internal = std::max(s.max_internal, std::max(std::abs(c.fn), std::abs(c.fs)));
  return s;
}

NormalisedCompression normalised_compression(const dem::Snapshot& snapshot, double strength_pa,
                                             double pixel_m, double thickness_m) {
  require_positive("normalised_compression", "strength_pa", strength_pa);
  require_positive("normalised_compression", "pixel_m", pixel_m);
  require_positive("normalised_compression", "thickness_m", thickness_m);
  const double allowed = strength_pa * pixel_m * thickness_m;  // N over one contact's area d t
  NormalisedCompression out;
  std::map<std::int32_t, std::pair<std::size_t, std::pair<double, double>>>
      per_grain;  // n, (max, sum)
  auto add = [&](std::int32_t grain, double v) {
    if (grain < 0) return;
    auto& e = per_grain[grain];
    e.first += 1;
    e.second.first = std::max(e.second.first, v);
    e.second.second += v;
  };
  for (const auto& c : snapshot.contacts) {
    if (c.wall || c.fn <= 0.0) continue;
    if (c.type != dem::ContactType::aggregate_aggregate &&
        c.type != dem::ContactType::aggregate_matrix)
      continue;
    if (c.i >= snapshot.disks.size() || c.j >= snapshot.disks.size())
      throw AnalysisInputError(fmt::format(
          "normalised_compression: contact ({}, {}) names a disk outside the snapshot's {} disks",
          c.i, c.j, snapshot.disks.size()));
    const double v = c.fn / allowed;
    out.values.push_back(v);
    const auto gi = snapshot.disks[c.i].grain, gj = snapshot.disks[c.j].grain;
    add(gi, v);
    if (gj != gi) add(gj, v);
  }
  out.summary = summarise(out.values);
  for (const auto& [grain, e] : per_grain)
    out.grains.push_back(
        {grain, e.first, e.second.first, e.second.second / static_cast<double>(e.first)});
  return out;
}

std::vector<int> competition_rank(const std::vector<double>& values, bool ascending) {
  for (std::size_t k = 0; k < values.size(); ++k)
    if (std::isnan(values[k]))
      throw AnalysisInputError(fmt::format("competition_rank: values[{}] is NaN", k));
  std::vector<int> rank(values.size(), 1);
  for (std::size_t a = 0; a < values.size(); ++a)
    for (std::size_t b = 0; b < values.size(); ++b)
      if (ascending ? values[b] < values[a] : values[b] > values[a]) ++rank[a];
  return rank;
}

}  // namespace mixlab::analyses
