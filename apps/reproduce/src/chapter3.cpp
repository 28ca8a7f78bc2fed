// Seed chapter III: strengths of the calibrated mixtures, the aggregate's share of them, internal
// forces at the load stages, the aggregate ranking and the strength scatter.
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include <fmt/format.h>

#include "chapter_items.h"
#include "common.h"
#include "mixlab/analyses/forces.h"

namespace mixlab::reproduce::detail {

namespace {

using Key = std::pair<std::string, std::string>;  // aggregate, mixture (table 3.3 spelling)

std::map<Key, double> lab_strengths(const StepOutputs& steps) {
  std::map<Key, double> out;
  for (const auto& r : read_rows(steps.seed_table("table_3_3_mixture_idt.csv")))
    out[{r.at("aggregate"), r.at("mixture")}] = need(r, "idt_tensile_strength_kPa");
  return out;
}

std::string key_text(const Key& k) {
  return k.first + " " + k.second;
}

// The stage entries of a forces row, in table 3.4's order.
constexpr const char* stage_names[] = {"case_I_peak", "case_II_half_peak", "case_III_2kN"};

// Each row's values in descending order give the same permutation for seed and model.
bool same_order(const std::vector<double>& seed, const std::vector<double>& model) {
  return analyses::competition_rank(seed, false) == analyses::competition_rank(model, false);
}

}  // namespace

Item table_3_3(const StepOutputs& steps) {
  Item item;
  constexpr double tolerance_pct = 2.0;
  item.rule = fmt::format(
      "reproduced when every table 3.3 mixture has a preset and its strength is within {} % (the "
      "presets' calibration tolerance) of the lab's; partly when every mixture run is within it "
      "but some have no preset; else not_reproduced.",
      tolerance_pct);
  item.csv_name = "table_3_3.csv";
  item.table.header = {"aggregate", "mixture", "seed kPa", "mixlab kPa", "difference %"};
  const auto lab = lab_strengths(steps);
  std::map<Key, double> model;
  for (const auto& m : mixture_rows(steps, "cracks-"))
    model[{m.aggregate, m.mixture}] = m.row.at("strength_kPa").get<double>();
  std::vector<std::string> missing, outside;
  double worst = 0.0;
  for (const auto& [k, seed] : lab) {
    const auto it = model.find(k);
    if (it == model.end()) {
      missing.push_back(key_text(k));
      add_row(item, {k.first, k.second, fixed(seed, 0), "-", "-"});
      continue;
    }
    const double d = 100.0 * (it->second - seed) / seed;
    worst = std::max(worst, std::abs(d));
    if (std::abs(d) > tolerance_pct) outside.push_back(key_text(k));
    add_row(item, {k.first, k.second, fixed(seed, 0), fixed(it->second, 1),
                   percent_difference(it->second, seed)});
  }
  item.data["largest_difference_pct"] = worst;
  item.data["without_preset"] = missing;
  if (!outside.empty()) {
    item.verdict = Verdict::not_reproduced;
    item.reason = fmt::format("outside {} %: {}", tolerance_pct, fmt::join(outside, ", "));
  } else if (!missing.empty()) {
    item.verdict = Verdict::partly;
    item.reason = fmt::format(
        "{} of {} mixtures have no preset at this pixel size ({}); the calibration did not reach "
        "their lab strength (docs/mixture-model.md, `mixlab calibrate matrix`). The {} run are "
        "within {:.2f} %.",
        missing.size(), lab.size(), fmt::join(missing, ", "), model.size(), worst);
  } else {
    item.verdict = Verdict::reproduced;
  }
  return item;
}

Item table_3_3_predicted(const StepOutputs& steps) {
  Item item;
  constexpr double tolerance_pct = 10.0;
  item.rule = fmt::format(
      "The matrix calibrated once on hard-limestone Superpave-C; each other aggregate's "
      "Superpave-C strength predicted by swapping in its aggregate alone. reproduced when every "
      "prediction is within {} % of table 3.3; partly when the predictions rank the aggregates "
      "as the lab does; else not_reproduced. explained = 1 - sum (lab - predicted)^2 / sum (lab - "
      "mean lab)^2, the share of the lab's differences between aggregates the aggregate explains.",
      tolerance_pct);
  item.csv_name = "table_3_3_predicted.csv";
  item.table.header = {"aggregate", "lab kPa", "predicted kPa", "difference %"};
  const auto lab = lab_strengths(steps);
  std::vector<std::string> names;
  std::vector<double> l, p;
  for (const auto& m : mixture_rows(steps, "cracks-hard_limestone"))
    if (m.mixture == "Superpave-C") {
      names.push_back("hard_limestone");
      l.push_back(lab.at({"hard_limestone", "Superpave-C"}));
      p.push_back(m.row.at("strength_kPa").get<double>());
    }
  for (const auto& id : steps.finished_with("predicted-")) {
    const std::string aggregate = id.substr(10);
    const auto it = lab.find({aggregate, "Superpave-C"});
    if (it == lab.end()) continue;
    names.push_back(aggregate);
    l.push_back(it->second);
    p.push_back(steps.document(id).at("strength_Pa").get<double>() * 1e-3);
  }
  if (names.size() < 2) return not_run_item("", "", "fewer than two aggregates were run");
  double worst = 0.0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    worst = std::max(worst, std::abs(100.0 * (p[i] - l[i]) / l[i]));
    add_row(item, {names[i], fixed(l[i], 0), fixed(p[i], 1), percent_difference(p[i], l[i])});
  }
  const double mean = std::accumulate(l.begin(), l.end(), 0.0) / static_cast<double>(l.size());
  double ss_res = 0.0, ss_tot = 0.0;
  for (std::size_t i = 0; i < l.size(); ++i) {
    ss_res += (l[i] - p[i]) * (l[i] - p[i]);
    ss_tot += (l[i] - mean) * (l[i] - mean);
  }
  const double explained = 1.0 - ss_res / ss_tot;
  const auto agree =
      rank_agreement(analyses::competition_rank(l, false), analyses::competition_rank(p, false));
  item.data["explained"] = explained;
  item.data["spearman"] = agree.spearman;
  item.data["largest_difference_pct"] = worst;
  item.notes.push_back(fmt::format(
      "explained = {:.2f}; Spearman rank correlation of predicted and lab strengths {:.2f} ({} of "
      "{} ranks equal).",
      explained, agree.spearman, agree.equal, agree.count));
  if (worst <= tolerance_pct) {
    item.verdict = Verdict::reproduced;
  } else {
    item.verdict = agree.equal == agree.count ? Verdict::partly : Verdict::not_reproduced;
    item.reason = fmt::format(
        "largest difference {:.1f} %; the swapped aggregate explains {:.0f} % of the lab's "
        "differences between aggregates{}",
        worst, 100.0 * explained,
        agree.equal == agree.count
            ? " and ranks them as the lab does"
            : fmt::format(" and ranks {} of {} as the lab does", agree.equal, agree.count));
  }
  return item;
}

// Tables 3.4 to 3.6 share one rule: sizes within `tolerance_pct`, else the order within each row.
Item stage_force_table(
    const StepOutputs& steps, const std::string& table,
    const std::vector<std::string>& seed_columns,
    const std::function<std::optional<double>(const MixtureRow&, std::size_t)>& model,
    const std::string& what) {
  Item item;
  constexpr double tolerance_pct = 25.0;
  item.rule = fmt::format(
      "reproduced when every {} is within {} % of the seed's; partly when in every row the "
      "order of the columns is the seed's; else not_reproduced.",
      what, tolerance_pct);
  item.table.header = {"aggregate", "mixture"};
  for (const auto& c : seed_columns) {
    item.table.header.push_back("seed " + c);
    item.table.header.push_back("mixlab " + c);
  }
  std::map<Key, MixtureRow> runs;
  for (auto& m : mixture_rows(steps, "forces-")) runs[{m.aggregate, m.mixture}] = m;
  int rows = 0, within = 0, ordered = 0;
  std::vector<double> ratios;  // model / seed over every cell
  std::vector<std::string> not_run;
  for (const auto& r : read_rows(steps.seed_table(table))) {
    const Key k{r.at("aggregate"), r.at("mixture")};
    std::vector<std::string> cells{k.first, k.second};
    const auto it = runs.find(k);
    if (it == runs.end()) {
      not_run.push_back(key_text(k));
      continue;
    }
    std::vector<double> seed, mine;
    bool all = true, close = true;
    for (std::size_t c = 0; c < seed_columns.size(); ++c) {
      const double s = need(r, seed_columns[c]);
      const auto m = model(it->second, c);
      cells.push_back(fixed(s, 0));
      cells.push_back(m ? fixed(*m, 1) + " (" + percent_difference(*m, s) + ")" : "-");
      seed.push_back(s);
      mine.push_back(m.value_or(std::nan("")));
      all = all && m.has_value();
      if (m && s > 0.0) ratios.push_back(*m / s);
      close = close && m && std::abs(*m - s) <= tolerance_pct / 100.0 * s;
    }
    ++rows;
    within += close ? 1 : 0;
    ordered += all && same_order(seed, mine) ? 1 : 0;
    add_row(item, cells);
  }
  item.data["rows"] = rows;
  item.data["rows_within_tolerance"] = within;
  item.data["rows_in_seed_order"] = ordered;
  item.data["not_run"] = not_run;
  if (!ratios.empty()) {
    std::sort(ratios.begin(), ratios.end());
    const double median = ratios[ratios.size() / 2];
    item.data["median_model_over_seed"] = median;
    item.notes.push_back(fmt::format(
        "mixlab / seed over all cells: median {:.2f} (from {:.2f} to {:.2f}). At a given stress a "
        "contact force scales with the contact width d and the thickness t (docs/design.md); the "
        "seed's d and t are not those of these specimens, so a common factor is expected and the "
        "order within each row is the comparable part.",
        median, ratios.front(), ratios.back()));
  }
  const std::string missing =
      not_run.empty() ? "" : fmt::format(" Not run (no preset): {}.", fmt::join(not_run, ", "));
  if (rows == 0) return not_run_item("", "", "no row of the seed's table was run." + missing);
  if (within == rows && not_run.empty()) {
    item.verdict = Verdict::reproduced;
  } else {
    item.verdict = ordered == rows ? Verdict::partly : Verdict::not_reproduced;
    item.reason = fmt::format("{} of {} rows within {} %, {} of {} in the seed's order.{}", within,
                              rows, tolerance_pct, ordered, rows, missing);
  }
  return item;
}

Item table_3_4(const StepOutputs& steps) {
  Item item = stage_force_table(
      steps, "table_3_4_max_internal_force.csv",
      {"case_I_peak_N", "case_II_half_peak_N", "case_III_2kN_N"},
      [](const MixtureRow& m, std::size_t c) -> std::optional<double> {
        if (!m.row.contains(stage_names[c])) return std::nullopt;
        return m.row.at(stage_names[c]).at("max_internal_N").get<double>();
      },
      "maximum internal force (max over disk-disk contacts of max(|Fn|, |Fs|), strong bonds)");
  item.csv_name = "table_3_4.csv";
  return item;
}

Item table_3_5(const StepOutputs& steps) {
  Item item = stage_force_table(
      steps, "table_3_5_mean_internal_force_case_III.csv",
      {"compression_N", "shear_N", "tension_N"},
      [](const MixtureRow& m, std::size_t c) -> std::optional<double> {
        static const char* keys[] = {"mean_compression_N", "mean_shear_N", "mean_tension_N"};
        if (!m.row.contains("case_III_2kN")) return std::nullopt;
        return m.row.at("case_III_2kN").at(keys[c]).get<double>();
      },
      "Case III (2 kN) mean force");
  item.csv_name = "table_3_5.csv";
  return item;
}

Item table_3_6(const StepOutputs& steps) {
  // The third quartiles by component are in each forces step's stage_statistics.csv.
  std::map<std::string, std::vector<Row>> stats;
  for (const auto& id : steps.finished_with("forces-"))
    stats[id.substr(7)] = read_rows(steps.file(id, "stage_statistics.csv"));
  Item item = stage_force_table(
      steps, "table_3_6_q3_internal_force_case_III.csv", {"compression_N", "shear_N", "tension_N"},
      [&stats](const MixtureRow& m, std::size_t c) -> std::optional<double> {
        static const char* components[] = {"compression", "shear", "tension"};
        for (const auto& r : stats[m.aggregate])
          if (table_mixture(r.at("mixture")) == m.mixture && r.at("stage") == "case_III_2kN" &&
              r.at("group") == "all" && r.at("component") == components[c])
            return number(r.at("q3_N"));
        return std::nullopt;
      },
      "Case III (2 kN) third quartile (type 7) of the force");
  item.csv_name = "table_3_6.csv";
  return item;
}

Item table_3_7(const StepOutputs& steps) {
  Item item;
  item.rule =
      "Aggregates ranked within each mixture by the mean normalised compression at Case III "
      "(compression of AA/AM contacts / (aggregate compressive strength x d x t); 1 = the lowest, "
      "the least likely to crush), the seed's ranks re-ranked among the same aggregates. "
      "reproduced when every mixture's ranking is the seed's; partly when each has a positive "
      "Spearman correlation with it; else not_reproduced.";
  item.csv_name = "table_3_7.csv";
  item.table.header = {"mixture", "aggregate", "mean normalised", "mixlab rank", "seed rank"};
  std::map<std::string, std::map<std::string, int>> seed;  // mixture: aggregate: rank
  for (const auto& r : read_rows(steps.seed_table("table_3_7_aggregate_ranking.csv")))
    for (const auto& [col, cell] : r)
      if (col != "aggregate" && number(cell))
        seed[col][r.at("aggregate")] = static_cast<int>(*number(cell));
  std::map<std::string, std::vector<std::pair<std::string, double>>> model;
  std::set<std::string> unranked;
  for (const auto& m : mixture_rows(steps, "forces-")) {
    if (m.row.contains("normalised_case_III"))
      model[m.mixture].emplace_back(m.aggregate,
                                    m.row.at("normalised_case_III").at("mean").get<double>());
    else
      unranked.insert(m.aggregate + " " + m.mixture);
  }
  int mixtures = 0, equal = 0, positive = 0;
  for (const auto& [mixture, entries] : model) {
    const auto s = seed.find(mixture);
    std::vector<double> values, seed_values;
    std::vector<std::string> names;
    for (const auto& [aggregate, v] : entries)
      if (s != seed.end() && s->second.count(aggregate)) {
        names.push_back(aggregate);
        values.push_back(v);
        seed_values.push_back(s->second.at(aggregate));
      }
    if (names.size() < 2) continue;
    const auto mine = analyses::competition_rank(values, true);
    const auto theirs = analyses::competition_rank(seed_values, true);
    for (std::size_t i = 0; i < names.size(); ++i)
      add_row(item, {mixture, names[i], fixed(values[i], 4), std::to_string(mine[i]),
                     std::to_string(theirs[i])});
    const auto a = rank_agreement(mine, theirs);
    ++mixtures;
    equal += a.equal == a.count ? 1 : 0;
    positive += a.spearman > 0.0 ? 1 : 0;
    item.notes.push_back(fmt::format("{}: {} of {} ranks equal, Spearman {:.2f}.", mixture, a.equal,
                                     a.count, a.spearman));
  }
  if (!unranked.empty())
    item.notes.push_back(
        fmt::format("Not ranked (no compressive strength in seed table 3.2, or no Case III): {}.",
                    fmt::join(unranked, ", ")));
  if (mixtures == 0) return not_run_item("", "", "no mixture has two ranked aggregates");
  item.data["mixtures_ranked"] = mixtures;
  item.data["mixtures_equal"] = equal;
  if (equal == mixtures) {
    item.verdict = Verdict::reproduced;
  } else {
    item.verdict = positive == mixtures ? Verdict::partly : Verdict::not_reproduced;
    item.reason = fmt::format(
        "{} of {} mixtures rank as the seed, {} with a positive Spearman "
        "correlation; gravel is not ranked (no compressive strength).",
        equal, mixtures, positive);
  }
  return item;
}

Item figure_3_10(const StepOutputs& steps) {
  Item item;
  constexpr double mean_tolerance_pct = 5.0, min_cov_pct = 1.0;
  item.rule = fmt::format(
      "Figure 3.10 shows the strengths of mixtures whose aggregate bond strengths scatter; it "
      "tabulates no values. reproduced when every mixture scatters (CoV at least {} %) and its "
      "mean is within {} % of table 3.3; partly when every mixture scatters; else not_reproduced.",
      min_cov_pct, mean_tolerance_pct);
  item.csv_name = "figure_3_10.csv";
  item.table.header = {"aggregate", "mixture",       "n",           "mean kPa", "sd kPa",
                       "CoV %",     "table 3.3 kPa", "difference %"};
  const auto lab = lab_strengths(steps);
  int rows = 0, scatter = 0, close = 0;
  for (const auto& m : mixture_rows(steps, "variability-")) {
    const double mean = m.row.at("mean_kPa").get<double>(), cov = m.row.at("cov_pct").get<double>();
    const auto it = lab.find({m.aggregate, m.mixture});
    ++rows;
    scatter += cov >= min_cov_pct ? 1 : 0;
    const bool near =
        it != lab.end() && std::abs(mean - it->second) <= mean_tolerance_pct / 100.0 * it->second;
    close += near ? 1 : 0;
    add_row(item, {m.aggregate, m.mixture, std::to_string(m.row.at("n").get<int>()), fixed(mean, 1),
                   fixed(m.row.at("sd_kPa").get<double>(), 1), fixed(cov, 2),
                   it == lab.end() ? "-" : fixed(it->second, 0),
                   it == lab.end() ? "-" : percent_difference(mean, it->second)});
  }
  if (rows == 0) return not_run_item("", "", "no variability step finished");
  for (const auto& id : steps.finished_with("variability-"))
    item.figures.push_back(steps.file(id, "variability.svg"));
  if (scatter == rows && close == rows) {
    item.verdict = Verdict::reproduced;
  } else {
    item.verdict = scatter == rows ? Verdict::partly : Verdict::not_reproduced;
    item.reason = fmt::format(
        "{} of {} mixtures scatter by at least {} %, {} of {} have a mean "
        "within {} % of table 3.3.",
        scatter, rows, min_cov_pct, close, rows, mean_tolerance_pct);
  }
  return item;
}

}  // namespace mixlab::reproduce::detail
