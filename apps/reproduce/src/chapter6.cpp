// Seed chapter VI: crack shares by contact type at the peak, their rankings (table 6.2) and the
// energy to the peak (table 6.3).
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "chapter_items.h"
#include "common.h"
#include "mixlab/analyses/forces.h"

namespace mixlab::reproduce::detail {

namespace {

// Bond types of the crack split: the seed's names and the JSON keys of `mixlab cracks`.
struct Share {
  const char* seed_column;
  const char* model_key;
};
constexpr Share shares[] = {{"matrix_pct", "MM"}, {"interface_pct", "AM"}, {"aggregate_pct", "AA"}};

std::optional<double> peak_share(const nlohmann::json& row, const char* key) {
  if (!row.contains("stages") || !row.at("stages").contains("case_I_peak")) return std::nullopt;
  return row.at("stages").at("case_I_peak").at("percent").at(key).get<double>();
}

int peak_breaks(const nlohmann::json& row) {
  if (!row.contains("stages") || !row.at("stages").contains("case_I_peak")) return 0;
  return row.at("stages").at("case_I_peak").at("total").get<int>();
}

}  // namespace

Item table_6_2(const StepOutputs& steps) {
  Item item;
  item.rule =
      "Mixtures ranked within each aggregate (1 = the highest) by the matrix and interface shares "
      "of the bonds broken at the peak and by strength, beside table 6.2's ranks re-ranked among "
      "the same mixtures. reproduced when every rank is equal; partly when more ranks agree than "
      "chance gives (1/m for m mixtures); else not_reproduced.";
  item.csv_name = "table_6_2.csv";
  item.table.header = {"aggregate",
                       "mixture",
                       "bonds broken at peak",
                       "matrix rank (seed)",
                       "interface rank (seed)",
                       "strength rank (seed)"};
  std::map<std::string, int> group_size;
  const auto rows = mixture_rows(steps, "cracks-");
  for (const auto& m : rows) ++group_size[m.aggregate];
  int ranks = 0, equal = 0, min_breaks = 1 << 30;
  double chance = 0.0;
  std::map<std::string, std::pair<int, int>> by_kind;  // equal, compared
  for (const auto& m : rows) {
    if (!m.row.contains("seed_ranks")) continue;
    const auto& mine = m.row.at("ranks");
    const auto& seed = m.row.at("seed_ranks");
    std::vector<std::string> cells{m.aggregate, m.mixture, std::to_string(peak_breaks(m.row))};
    min_breaks = std::min(min_breaks, peak_breaks(m.row));
    for (const char* kind : {"matrix_cracking", "interface_cracking", "strength"}) {
      const int a = mine.at(kind).get<int>(), b = seed.at(kind).get<int>();
      cells.push_back(fmt::format("{} ({})", a, b));
      ++ranks;
      equal += a == b ? 1 : 0;
      chance += 1.0 / group_size[m.aggregate];
      by_kind[kind].first += a == b ? 1 : 0;
      ++by_kind[kind].second;
    }
    add_row(item, cells);
  }
  if (ranks == 0) return not_run_item("", "", "no aggregate has two mixtures with seed ranks");
  for (const auto& [kind, c] : by_kind) {
    item.data["agree"][kind] = c.first;
    item.notes.push_back(fmt::format("{}: {} of {} ranks agree.", kind, c.first, c.second));
  }
  item.data["ranks"] = ranks;
  item.data["equal"] = equal;
  item.data["chance_expectation"] = chance;
  if (equal == ranks) {
    item.verdict = Verdict::reproduced;
  } else {
    item.verdict = equal > chance ? Verdict::partly : Verdict::not_reproduced;
    item.reason = fmt::format(
        "{} of {} ranks agree, against {:.1f} by chance. The fewest bonds broken at a peak is {}: "
        "one break moves that mixture's shares by {:.0f} points, and each mixture is one specimen.",
        equal, ranks, chance, min_breaks, 100.0 / std::max(1, min_breaks));
  }
  return item;
}

Item table_6_3(const StepOutputs& steps) {
  Item item;
  constexpr double tolerance_pct = 25.0;
  item.rule = fmt::format(
      "Energy to the peak = area under 2P/(pi D t) against u/D up to the peak. reproduced when "
      "every energy is within {} % of table 6.3 and the ranks within each aggregate are equal; "
      "partly when the ranks are equal; else not_reproduced.",
      tolerance_pct);
  item.csv_name = "table_6_3.csv";
  item.table.header = {"aggregate",
                       "mixture",
                       "seed kJ/m^3",
                       "mixlab kJ/m^3",
                       "difference %",
                       "rank (seed)",
                       "interface rank (mixlab)"};
  std::map<std::pair<std::string, std::string>, Row> seed;
  for (const auto& r : read_rows(steps.seed_table("table_6_3_total_energy.csv")))
    seed[{r.at("aggregate"), r.at("mixture")}] = r;
  const auto rows = mixture_rows(steps, "cracks-");
  std::map<std::string, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (seed.count({rows[i].aggregate, rows[i].mixture})) groups[rows[i].aggregate].push_back(i);
  int compared = 0, within = 0, rank_equal = 0, energy_is_interface = 0;
  for (const auto& [aggregate, idx] : groups) {
    std::vector<double> seed_e, model_e;
    for (std::size_t i : idx) {
      seed_e.push_back(need(seed.at({aggregate, rows[i].mixture}), "total_energy_kJ_per_m3"));
      model_e.push_back(rows[i].row.at("energy_to_peak_kJ_per_m3").get<double>());
    }
    const auto seed_rank = analyses::competition_rank(seed_e, false);
    const auto model_rank = analyses::competition_rank(model_e, false);
    for (std::size_t j = 0; j < idx.size(); ++j) {
      const auto& m = rows[idx[j]];
      const int interface = m.row.at("ranks").at("interface_cracking").get<int>();
      ++compared;
      within += std::abs(model_e[j] - seed_e[j]) <= tolerance_pct / 100.0 * seed_e[j] ? 1 : 0;
      rank_equal += seed_rank[j] == model_rank[j] ? 1 : 0;
      energy_is_interface += model_rank[j] == interface ? 1 : 0;
      add_row(item,
              {aggregate, m.mixture, fixed(seed_e[j], 3), fixed(model_e[j], 3),
               percent_difference(model_e[j], seed_e[j]),
               fmt::format("{} ({})", model_rank[j], seed_rank[j]), std::to_string(interface)});
    }
  }
  if (compared == 0) return not_run_item("", "", "no mixture of table 6.3 was run");
  int seed_same = 0, seed_rows = 0;
  for (const auto& [k, r] : seed) {
    ++seed_rows;
    seed_same += r.at("rank_energy") == r.at("rank_interface_cracking") ? 1 : 0;
  }
  item.notes.push_back(fmt::format(
      "In table 6.3 the energy rank equals the interface-cracking rank in {} of {} rows; in mixlab "
      "in {} of {} (ranks within each aggregate among the mixtures run).",
      seed_same, seed_rows, energy_is_interface, compared));
  item.data["within_tolerance"] = within;
  item.data["ranks_equal"] = rank_equal;
  item.data["compared"] = compared;
  if (within == compared && rank_equal == compared) {
    item.verdict = Verdict::reproduced;
  } else {
    item.verdict = rank_equal == compared ? Verdict::partly : Verdict::not_reproduced;
    item.reason = fmt::format("{} of {} energies within {} %, {} of {} ranks equal.", within,
                              compared, tolerance_pct, rank_equal, compared);
  }
  return item;
}

Item crack_split(const StepOutputs& steps) {
  Item item;
  constexpr double points = 5.0;
  item.rule = fmt::format(
      "Shares of the bonds broken at the peak (Case I) by type, beside those the seed's chapter VI "
      "text states. reproduced when every stated share is within {} points; partly when, in each "
      "row with two or more stated shares, their order is the seed's; else not_reproduced.",
      points);
  item.csv_name = "crack_split.csv";
  item.table.header = {"aggregate", "mixture", "seed MM / AM / AA %", "mixlab MM / AM / AA %",
                       "bonds broken at peak"};
  std::map<std::pair<std::string, std::string>, nlohmann::json> runs;
  for (const auto& m : mixture_rows(steps, "cracks-")) runs[{m.aggregate, m.mixture}] = m.row;
  int stated = 0, within = 0, ordered_rows = 0, order_rows = 0;
  std::vector<std::string> not_run;
  for (const auto& r : read_rows(steps.seed_table("table_6_hard_limestone_crack_split_pct.csv"))) {
    const auto it = runs.find({r.at("aggregate"), r.at("mixture")});
    if (it == runs.end()) {
      not_run.push_back(r.at("aggregate") + " " + r.at("mixture"));
      continue;
    }
    std::vector<double> seed_v, model_v;
    std::string seed_text, model_text;
    for (const auto& s : shares) {
      const auto sv = number(r.at(s.seed_column));
      const auto mv = peak_share(it->second, s.model_key);
      seed_text += (seed_text.empty() ? "" : " / ") + fixed(sv, 0);
      model_text += (model_text.empty() ? "" : " / ") + fixed(mv, 1);
      if (!sv || !mv) continue;
      ++stated;
      within += std::abs(*mv - *sv) <= points ? 1 : 0;
      seed_v.push_back(*sv), model_v.push_back(*mv);
    }
    if (seed_v.size() >= 2) {
      ++order_rows;
      ordered_rows +=
          analyses::competition_rank(seed_v, false) == analyses::competition_rank(model_v, false)
              ? 1
              : 0;
    }
    add_row(item, {r.at("aggregate"), r.at("mixture"), seed_text, model_text,
                   std::to_string(peak_breaks(it->second))});
  }
  if (stated == 0) return not_run_item("", "", "no mixture with a stated split was run");
  if (!not_run.empty())
    item.notes.push_back(fmt::format("Not run (no preset): {}.", fmt::join(not_run, ", ")));
  if (within == stated && not_run.empty()) {
    item.verdict = Verdict::reproduced;
  } else {
    item.verdict = ordered_rows == order_rows ? Verdict::partly : Verdict::not_reproduced;
    item.reason = fmt::format(
        "{} of {} stated shares within {} points; {} of {} rows in the "
        "seed's order; {} rows not run.",
        within, stated, points, ordered_rows, order_rows, not_run.size());
  }
  return item;
}

}  // namespace mixlab::reproduce::detail
