#include "mixlab/analyses/strength_field.h"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include "mixlab/analyses/errors.h"

namespace mixlab::analyses {

namespace {

bool is_soft(const std::vector<std::int32_t>& soft, std::int32_t grain) {
  return grain >= 0 && std::binary_search(soft.begin(), soft.end(), grain);
}

bool is_aa(const dem::Model& model, const dem::Bond& b) {
  return model.type_of(b.i, b.j) == dem::ContactType::aggregate_aggregate;
}

}  // namespace

std::size_t draw_aggregate_bond_strengths(dem::Model& model, const stats::Distribution& multiplier,
                                          double lower_bound, stats::Engine& engine) {
  if (!std::isfinite(lower_bound))
    throw AnalysisInputError(fmt::format(
        "draw_aggregate_bond_strengths: lower_bound is {}, but must be finite", lower_bound));
  const double f_low =
      lower_bound <= multiplier.support_lower() ? 0.0 : multiplier.cdf(lower_bound);
  if (!(f_low < 1.0))
    throw AnalysisInputError(fmt::format(
        "draw_aggregate_bond_strengths: lower_bound {} leaves no probability (cdf = {})",
        lower_bound, f_low));
  std::size_t changed = 0;
  for (auto& b : model.bonds) {
    if (!is_aa(model, b)) continue;
    const double u = f_low + stats::uniform_open01(engine) * (1.0 - f_low);
    const double x = std::max(multiplier.quantile(std::min(u, 1.0)), lower_bound);
    b.n_strength *= x;
    b.s_strength *= x;
    ++changed;
  }
  return changed;
}

std::vector<std::int32_t> grain_ids(const dem::Model& model) {
  std::vector<std::int32_t> out;
  for (const auto& d : model.disks)
    if (d.grain >= 0) out.push_back(d.grain);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::int32_t> choose_soft_grains(const std::vector<std::int32_t>& grains,
                                             double percent, stats::Engine& engine) {
  if (!(percent >= 0.0 && percent <= 100.0))
    throw AnalysisInputError(
        fmt::format("choose_soft_grains: percent is {}, but must be in [0, 100]", percent));
  const auto n = grains.size();
  const auto s = static_cast<std::size_t>(std::lround(static_cast<double>(n) * percent / 100.0));
  std::vector<std::int32_t> pool = grains;
  for (std::size_t k = 0; k < s; ++k) {
    // Index uniform in [k, n): floor(U (n - k)) with U in (0, 1), clamped against round-up.
    const auto span = static_cast<double>(n - k);
    const auto offset =
        std::min(static_cast<std::size_t>(stats::uniform_open01(engine) * span), n - k - 1);
    std::swap(pool[k], pool[k + offset]);
  }
  pool.resize(s);
  std::sort(pool.begin(), pool.end());
  return pool;
}

std::size_t soften_grains(dem::Model& model, const std::vector<std::int32_t>& soft,
                          double normal_factor, double shear_factor) {
  for (const auto& [name, f] :
       {std::pair{"normal_factor", normal_factor}, std::pair{"shear_factor", shear_factor}})
    if (!(std::isfinite(f) && f > 0.0))
      throw AnalysisInputError(
          fmt::format("soften_grains: {} is {}, but must be finite and > 0", name, f));
  std::size_t changed = 0;
  for (auto& b : model.bonds) {
    if (!is_aa(model, b)) continue;
    if (!is_soft(soft, model.disks[b.i].grain) && !is_soft(soft, model.disks[b.j].grain)) continue;
    b.n_strength *= normal_factor;
    b.s_strength *= shear_factor;
    ++changed;
  }
  return changed;
}

double central_soft_share(const dem::Model& model, const std::vector<std::int32_t>& soft,
                          double radius_m) {
  if (!(std::isfinite(radius_m) && radius_m > 0.0))
    throw AnalysisInputError(
        fmt::format("central_soft_share: radius_m is {}, but must be > 0", radius_m));
  std::size_t inside = 0, soft_inside = 0;
  for (const auto& d : model.disks) {
    if (d.grain < 0) continue;
    if (std::hypot(d.position.x, d.position.y) > radius_m) continue;
    ++inside;
    if (is_soft(soft, d.grain)) ++soft_inside;
  }
  if (inside == 0)
    throw AnalysisInputError(fmt::format(
        "central_soft_share: no aggregate disk lies within radius_m = {} of the centre", radius_m));
  return static_cast<double>(soft_inside) / static_cast<double>(inside);
}

double soft_area_share(const dem::Model& model, const std::vector<std::int32_t>& soft) {
  std::size_t aggregate = 0, soft_disks = 0;
  for (const auto& d : model.disks) {
    if (d.grain < 0) continue;
    ++aggregate;
    if (is_soft(soft, d.grain)) ++soft_disks;
  }
  return aggregate == 0 ? 0.0 : static_cast<double>(soft_disks) / static_cast<double>(aggregate);
}

}  // namespace mixlab::analyses
