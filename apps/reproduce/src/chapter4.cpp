// Seed chapter IV: strength lost by blending a soft aggregate into a hard one (table 4.1, the
// DEM study) and the lab's blends (table 4.2).
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "chapter_items.h"
#include "common.h"

namespace mixlab::reproduce::detail {

namespace {

constexpr double points_tolerance = 5.0;  // percentage points
constexpr double sign_share = 0.75;

// A cell compared: seed and model change or reduction in %.
struct Cell {
  double seed = 0.0, model = 0.0;
};

void decide(Item& item, const std::vector<Cell>& cells, const std::string& what) {
  int within = 0, same_sign = 0;
  double mad = 0.0, seed_sum = 0.0, model_sum = 0.0;
  for (const auto& c : cells) {
    within += std::abs(c.model - c.seed) <= points_tolerance ? 1 : 0;
    same_sign += (c.model > 0.0) == (c.seed > 0.0) ? 1 : 0;
    mad += std::abs(c.model - c.seed);
    seed_sum += c.seed, model_sum += c.model;
  }
  const auto n = static_cast<double>(cells.size());
  mad /= n;
  item.data["cells"] = cells.size();
  item.data["cells_within_tolerance"] = within;
  item.data["cells_with_seed_sign"] = same_sign;
  item.data["mean_absolute_difference_points"] = mad;
  item.data["model_over_seed_mean"] = model_sum / seed_sum;
  item.notes.push_back(fmt::format(
      "{} cells: mean absolute difference {:.1f} points; {} within {} points; {} with the seed's "
      "sign; the model's mean {} is {:.0f} % of the seed's.",
      cells.size(), mad, within, points_tolerance, same_sign, what, 100.0 * model_sum / seed_sum));
  if (within == static_cast<int>(cells.size())) {
    item.verdict = Verdict::reproduced;
    return;
  }
  item.verdict = same_sign >= sign_share * n ? Verdict::partly : Verdict::not_reproduced;
  item.reason = fmt::format(
      "{} of {} cells within {} points (mean absolute difference {:.1f}); {} of {} have the seed's "
      "sign; the model's mean {} is {:.0f} % of the seed's.",
      within, cells.size(), points_tolerance, mad, same_sign, cells.size(), what,
      100.0 * model_sum / seed_sum);
}

std::string rule_text(const std::string& what) {
  return fmt::format(
      "reproduced when every {} is within {} percentage points of the seed's; partly when at "
      "least {:.0f} % of them have the seed's sign; else not_reproduced.",
      what, points_tolerance, 100.0 * sign_share);
}

}  // namespace

Item table_4_1(const StepOutputs& steps) {
  Item item;
  item.rule = rule_text("strength reduction against 0 % soft") +
              " Hard limestone mixtures; soft grains' AA bonds = hard / ratio (cases I: 1.70, II: "
              "2.13).";
  item.csv_name = "table_4_1.csv";
  item.table.header = {"mixture",       "ratio", "soft %", "seed reduction %", "mixlab reduction %",
                       "mixlab sd kPa", "n"};
  std::vector<Cell> cells;
  for (const auto& r : read_rows(steps.seed_table("table_4_1_blend_strength_reduction_pct.csv"))) {
    const std::string id = "blend-4.1-" + r.at("hard_to_soft_strength_ratio");
    if (!steps.finished(id)) continue;
    const auto doc = steps.document(id);
    for (const auto& [label, series] : doc.at("mixtures").items()) {
      const std::string mixture = table_mixture(label);
      const auto seed = r.count(mixture) ? number(r.at(mixture)) : std::nullopt;
      if (!seed) continue;
      for (const auto& point : series)
        if (point.at("soft_pct").get<double>() == need(r, "soft_pct")) {
          const double red = point.at("reduction_pct").get<double>();
          cells.push_back({*seed, red});
          add_row(item, {mixture, r.at("hard_to_soft_strength_ratio"), r.at("soft_pct"),
                         fixed(*seed, 2), fixed(red, 1), fixed(point.at("sd_kPa").get<double>(), 1),
                         std::to_string(point.at("n").get<int>())});
        }
    }
  }
  if (cells.empty()) return not_run_item("", "", "no blend cell of table 4.1 was run");
  decide(item, cells, "reduction");
  for (const auto& id : steps.finished_with("blend-4.1-"))
    item.figures.push_back(steps.file(id, "blend_strength.svg"));
  item.notes.push_back(
      "Seed table 4.1's PFC and Type-D columns have no hard-limestone preset "
      "(docs/mixture-model.md).");
  return item;
}

Item table_4_2(const StepOutputs& steps) {
  Item item;
  item.rule = rule_text("change against the 0 % blend") +
              " Soft limestone into the sandstone mixtures, the soft grains' AA bonds from the "
              "soft-limestone aggregate preset.";
  item.csv_name = "table_4_2.csv";
  item.table.header = {"mixture", "soft %", "lab change %", "mixlab change %"};
  if (!steps.finished("blend-4.2"))
    return not_run_item("", "", "the blend-4.2 step did not finish");
  std::vector<Cell> cells;
  const nlohmann::json doc = steps.document("blend-4.2");
  for (const auto& [label, series] : doc.at("lab_comparison").items())
    for (const auto& p : series) {
      if (p.at("soft_pct").get<double>() == 0.0 || p.at("model_change_pct").is_null()) continue;
      const double lab = p.at("lab_change_pct").get<double>();
      const double model = p.at("model_change_pct").get<double>();
      cells.push_back({lab, model});
      add_row(item, {table_mixture(label), fixed(p.at("soft_pct").get<double>(), 0), fixed(lab, 1),
                     fixed(model, 1)});
    }
  if (cells.empty()) return not_run_item("", "", "no mixture of table 4.2 has a sandstone preset");
  decide(item, cells, "change");
  item.figures.push_back(steps.file("blend-4.2", "lab_comparison.svg"));
  return item;
}

}  // namespace mixlab::reproduce::detail
