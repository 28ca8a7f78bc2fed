// Seed chapter V: the force PDF g fitted to the DEM's forces (table 5.2), the chi-square tests of
// the single-particle strengths (table 5.3), the bond-strength inputs (table 5.5), DEM against
// the crushing probability P (figure 5.15) and the breakage limits (figure 5.16).
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>
#include <boost/math/distributions/chi_squared.hpp>

#include "chapter_items.h"
#include "common.h"
#include "mixlab/analyses/blend_chart.h"
#include "mixlab/prob/force_fit.h"
#include "mixlab/prob/force_pdf.h"

namespace mixlab::reproduce::detail {

namespace {

// The chapter V cases (data/examples/chapter5-cases.csv), keyed by case id.
std::map<std::string, Row> chapter5_cases(const StepOutputs& steps) {
  std::map<std::string, Row> out;
  for (auto& r : read_rows(steps.data_dir() / "examples" / "chapter5-cases.csv"))
    out[r.at("case")] = r;
  return out;
}

// The verify report of a case: STEPS/verify-<case>/report.json.
nlohmann::json verify_report(const StepOutputs& steps, const std::string& id) {
  return read_json_file(steps.file(id, "report.json"));
}

// Mode of g: b/c - a when that is above 0 (an interior peak), else 0 (g falls from f = 0).
double g_mode(double a, double b, double c) {
  return std::max(0.0, b / c - a);
}

// Coefficient of variation of g as a density on f >= 0 (g divided by its area): the trapezoid
// rule on [0, 40] with 40,000 intervals (normalised forces above 40 carry no mass for the
// coefficients met here: their tails fall as exp(-c f) with c >= 0.5).
double g_cov(const prob::ForcePdf& g) {
  const int n = 40000;
  const double h = 40.0 / n;
  double m0 = 0.0, m1 = 0.0, m2 = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double f = k * h, w = (k == 0 || k == n ? 0.5 : 1.0) * g.pdf(f);
    m0 += w, m1 += w * f, m2 += w * f * f;
  }
  const double mean = m1 / m0;
  return std::sqrt(std::max(0.0, m2 / m0 - mean * mean)) / mean;
}

// The contact forces of a verify run (forces.csv: every initially bonded AA contact at the three
// stages of the unbreakable run) under one definition of the "maximum force" of a contact.
struct ForceDefinition {
  const char* name;
  double (*value)(double fn, double fs);  // fn > 0 compression, fs shear (N)
};
constexpr ForceDefinition definitions[] = {
    {"tension_or_shear", [](double fn, double fs) { return std::max(-fn, std::abs(fs)); }},
    {"resultant", [](double fn, double fs) { return std::hypot(fn, fs); }},
    {"compression", [](double fn, double) { return std::max(fn, 0.0); }},
};

// Sample coefficient of variation (sd with divisor n - 1, over the mean).
double cov_of(const std::vector<double>& v) {
  const analyses::MeanSd ms = analyses::mean_sd(v);
  return ms.sd / ms.mean;
}

struct ShapeFit {
  bool ok = false;
  double b = 0.0, mode = 0.0, r_squared = 0.0, cov = 0.0;
};

// g fitted (NLS on [0, 0.99 quantile], verify's rule) to the forces of `stage` ("" = all
// stages pooled, each normalised by its stage's mean) under `definition`.
ShapeFit shape_fit(const std::vector<Row>& forces, const ForceDefinition& definition,
                   const std::string& stage) {
  std::vector<double> f;
  std::vector<std::string> labels;
  for (const auto& r : forces) {
    if (!stage.empty() && r.at("stage") != stage) continue;
    f.push_back(definition.value(need(r, "fn_N"), need(r, "fs_N")));
    labels.push_back(r.at("stage"));
  }
  ShapeFit out;
  try {
    const auto normalised = prob::normalize_by_stage_mean(f, labels);
    prob::ForceFitOptions o;
    o.fit_quantile = 0.99;
    const auto fit = prob::fit_force_pdf(normalised, o);
    out = {true, fit.pdf.b(), g_mode(fit.pdf.a(), fit.pdf.b(), fit.pdf.c()), fit.r_squared,
           cov_of(normalised)};
  } catch (const std::exception&) {
    out.ok = false;
  }
  return out;
}

}  // namespace

Item table_5_2(const StepOutputs& steps) {
  Item item;
  constexpr double min_r2 = 0.95, mode_tolerance = 0.25;
  item.rule = fmt::format(
      "g(f) = (f+a)^b exp(-cf-d) fitted by nonlinear least squares (the seed's method) to the "
      "DEM's normalised maximum contact forces of each case's verify run. reproduced when every "
      "fit has R^2 >= {} and g peaks inside f > 0 within {:.0f} % of the seed's mode b/c - a; "
      "partly when every fit has R^2 >= {} (g fits, its shape differs); else not_reproduced.",
      min_r2, 100.0 * mode_tolerance, min_r2);
  item.csv_name = "table_5_2.csv";
  item.table.header = {"case",       "seed a, b, c, d", "seed R^2",
                       "seed mode",  "seed CoV",        "mixlab a, b, c, d",
                       "mixlab R^2", "mixlab mode",     "forces CoV"};
  const auto cases = chapter5_cases(steps);
  int n = 0, fits = 0, shaped = 0, seed_peaked = 0;
  double area_lo = 1e300, area_hi = 0.0;
  std::map<std::string, std::map<std::string, int>> peaked;  // definition: stage: cases peaked
  int studied = 0;
  for (const auto& id : steps.finished_with("verify-")) {
    const std::string c = id.substr(7);
    if (!cases.count(c)) continue;
    const Row& seed = cases.at(c);
    const double sa = need(seed, "a"), sb = need(seed, "b"), sc = need(seed, "c"),
                 sd = need(seed, "d");
    const auto table = read_rows(steps.seed_table("table_5_2_force_pdf_coefficients.csv"));
    double seed_r2 = std::nan("");
    for (const auto& t : table)
      if (t.at("aggregate") == seed.at("aggregate") && t.at("mixture") == seed.at("mixture"))
        seed_r2 = need(t, "r_squared");
    const auto report = verify_report(steps, id);
    const auto& nls = report.at("force_fit").at("nls");
    const double a = nls.at("a").get<double>(), b = nls.at("b").get<double>(),
                 cc = nls.at("c").get<double>(), d = nls.at("d").get<double>();
    const double r2 = nls.at("r_squared").get<double>();
    const double seed_mode = g_mode(sa, sb, sc), mode = g_mode(a, b, cc);
    const prob::ForcePdf seed_g(sa, sb, sc, sd);
    seed_peaked += seed_mode > 0.0 ? 1 : 0;
    area_lo = std::min(area_lo, seed_g.area()), area_hi = std::max(area_hi, seed_g.area());
    const auto forces = read_rows(steps.file(id, "forces.csv"));
    const ShapeFit pooled = shape_fit(forces, definitions[0], "");
    ++n;
    fits += r2 >= min_r2 ? 1 : 0;
    shaped +=
        r2 >= min_r2 && mode > 0.0 && std::abs(mode - seed_mode) <= mode_tolerance * seed_mode;
    add_row(item, {c, fmt::format("{}, {}, {}, {}", sa, sb, sc, sd), fixed(seed_r2, 3),
                   fixed(seed_mode, 2), fixed(g_cov(seed_g), 2),
                   fmt::format("{:.3g}, {:.3g}, {:.3g}, {:.3g}", a, b, cc, d), fixed(r2, 3),
                   fixed(mode, 2), fixed(pooled.cov, 2)});
    // What decides the shape: the force definition and the stage, on the same contacts.
    ++studied;
    for (const auto& def : definitions)
      for (const std::string stage : {"", "case_I_peak", "case_II_half_peak", "case_III_2kN"}) {
        const ShapeFit s = shape_fit(forces, def, stage);
        peaked[def.name][stage.empty() ? "pooled" : stage] += s.ok && s.mode > 0.0 ? 1 : 0;
      }
  }
  if (n == 0) return not_run_item("", "", "no verify step finished");
  for (const auto& [def, by_stage] : peaked) {
    std::string parts;
    for (const auto& [stage, count] : by_stage)
      parts += fmt::format("{}{} {}", parts.empty() ? "" : ", ", stage, count);
    item.notes.push_back(fmt::format(
        "Cases (of {}) whose fitted g peaks inside f > 0 with the maximum force defined as {}: {}.",
        studied, def, parts));
  }
  item.data["peaked_by_definition_and_stage"] = peaked;
  item.notes.push_back(fmt::format(
      "The seed's g peaks inside f > 0 (b/c - a > 0) in {} of these {} cases; its areas are {:.3f} "
      "to {:.3f}, not 1, so its mode and CoV here are of g divided by its area. The element size "
      "is the report's --pixel-mm: compare the reports made at 2 and 1 mm.",
      seed_peaked, n, area_lo, area_hi));
  if (shaped == n) {
    item.verdict = Verdict::reproduced;
  } else {
    item.verdict = fits == n ? Verdict::partly : Verdict::not_reproduced;
    item.reason = fmt::format(
        "{} of {} fits have R^2 >= {}; {} of {} peak within {:.0f} % of the seed's mode (see the "
        "shape study below the table).",
        fits, n, min_r2, shaped, n, 100.0 * mode_tolerance);
  }
  return item;
}

Item table_5_3(const StepOutputs& steps) {
  Item item;
  item.rule =
      "The chi-square statistics of the single-particle strengths cannot be recomputed: the seed "
      "gives their moments (table 5.4), not the samples. What can be checked: each critical "
      "value against the chi-square quantiles (Boost.Math), and each decision against its own "
      "critical value.";
  item.csv_name = "table_5_3.csv";
  item.table.header = {"aggregate",
                       "chi-square",
                       "critical value",
                       "rejected",
                       "consistent",
                       "nearest 0.95 quantile (df)",
                       "nearest 0.05 quantile (df)"};
  int consistent = 0, rows = 0, matched = 0;
  for (const auto& r : read_rows(steps.seed_table("table_5_3_chi_square_normal.csv"))) {
    const double chi = need(r, "chi_square"), crit = need(r, "critical_value");
    const bool rejected = r.at("rejected") == "yes";
    const bool ok = rejected == (chi > crit);
    ++rows;
    consistent += ok ? 1 : 0;
    auto nearest = [&](double p) {
      int best = 1;
      double best_q = 0.0;
      for (int df = 1; df <= 60; ++df) {
        const double q = boost::math::quantile(boost::math::chi_squared(df), p);
        if (df == 1 || std::abs(q - crit) < std::abs(best_q - crit)) best = df, best_q = q;
      }
      return std::make_pair(best, best_q);
    };
    const auto [df95, q95] = nearest(0.95);
    const auto [df05, q05] = nearest(0.05);
    matched += std::abs(q95 - crit) <= 0.005 * crit ? 1 : 0;
    add_row(item,
            {r.at("aggregate"), fixed(chi, 2), fixed(crit, 2), r.at("rejected"), ok ? "yes" : "no",
             fmt::format("{:.2f} ({})", q95, df95), fmt::format("{:.2f} ({})", q05, df05)});
  }
  item.data["decisions_consistent"] = consistent;
  item.data["critical_values_matching_0_95_quantile"] = matched;
  item.verdict = Verdict::not_run;
  item.reason = fmt::format(
      "the seed's single-particle strength samples are not published, so the statistics cannot "
      "be recomputed. Of its {} critical values, {} equal (within 0.5 %) the upper 5 % quantile "
      "of a chi-square at any df from 1 to 60; {} of {} decisions follow from its own critical "
      "values.",
      rows, matched, consistent, rows);
  return item;
}

Item table_5_5(const StepOutputs& steps) {
  Item item;
  constexpr double tolerance_pct = 5.0;
  item.rule = fmt::format(
      "Each case's AA bond strengths are drawn from table 5.5's normal, truncated to its [min, "
      "max], and scaled by the preset's AA bond / the aggregate's crushing load. reproduced "
      "when every drawn sample, scaled back, has the table's mean and sd within {} % and lies in "
      "[min, max]; partly when the means are within {} %; else not_reproduced. Beside them, "
      "table 5.4's normal fit of the single-particle strengths the inputs stand for.",
      tolerance_pct, tolerance_pct);
  item.csv_name = "table_5_5.csv";
  item.table.header = {"case", "table 5.5 mean / sd / min / max N", "drawn mean / sd / min / max N",
                       "factor", "table 5.4 normal fit mean / sd N"};
  std::map<std::string, Row> fit54;
  for (const auto& r : read_rows(steps.seed_table("table_5_4_single_particle_strength.csv")))
    fit54[r.at("aggregate")] = r;
  const auto cases = chapter5_cases(steps);
  int n = 0, close = 0, means = 0;
  std::string nearest_case, widest_case;
  double nearest_bound_sd = 1e300, widest_gap_pct = 0.0;
  for (const auto& id : steps.finished_with("verify-")) {
    const std::string c = id.substr(7);
    if (!cases.count(c)) continue;
    const Row& seed = cases.at(c);
    const auto report = verify_report(steps, id);
    const double factor = report.at("strength").at("conversion_factor").get<double>();
    std::vector<double> drawn;
    for (const auto& r : read_rows(steps.file(id, "strengths.csv")))
      if (r.at("source") == "drawn") drawn.push_back(need(r, "strength_N") / factor);
    if (drawn.size() < 2) continue;
    const analyses::MeanSd ms = analyses::mean_sd(drawn);
    const double mean = ms.mean, sd = ms.sd;
    const auto [lo, hi] = std::minmax_element(drawn.begin(), drawn.end());
    const double sm = need(seed, "strength_mean_N"), ss = need(seed, "strength_sd_N"),
                 smin = need(seed, "strength_min_N"), smax = need(seed, "strength_max_N");
    const double bound_sd = std::min(sm - smin, smax - sm) / ss;
    if (bound_sd < nearest_bound_sd) nearest_bound_sd = bound_sd, nearest_case = c;
    const bool mean_ok = std::abs(mean - sm) <= tolerance_pct / 100.0 * sm;
    const bool all_ok = mean_ok && std::abs(sd - ss) <= tolerance_pct / 100.0 * ss &&
                        *lo >= smin - 1e-9 && *hi <= smax + 1e-9;
    ++n;
    means += mean_ok ? 1 : 0;
    close += all_ok ? 1 : 0;
    const auto f = fit54.find(seed.at("aggregate"));
    if (f != fit54.end()) {
      const double fit_mean = need(f->second, "normal_fit_mean");
      const double gap = 100.0 * std::abs(sm - fit_mean) / fit_mean;
      if (gap > widest_gap_pct) widest_gap_pct = gap, widest_case = c;
    }
    add_row(item,
            {c, fmt::format("{:.0f} / {:.0f} / {:.0f} / {:.0f}", sm, ss, smin, smax),
             fmt::format("{:.1f} / {:.1f} / {:.1f} / {:.1f}", mean, sd, *lo, *hi), fixed(factor, 3),
             f == fit54.end() ? "-"
                              : fmt::format("{:.0f} / {:.0f}", need(f->second, "normal_fit_mean"),
                                            need(f->second, "normal_fit_sd"))});
  }
  if (n == 0) return not_run_item("", "", "no verify step finished");
  if (!widest_case.empty())
    item.notes.push_back(fmt::format(
        "Table 5.5's means differ from table 5.4's normal fits of the same aggregates by up to "
        "{:.0f} % ({}); the seed does not say how one was made from the other.",
        widest_gap_pct, widest_case));
  if (close == n) {
    item.verdict = Verdict::reproduced;
  } else {
    item.verdict = means == n ? Verdict::partly : Verdict::not_reproduced;
    item.reason = fmt::format(
        "{} of {} samples match mean, sd and range; {} of {} the mean. mixlab draws from the "
        "normal with table 5.5's mean and sd truncated to its [min, max]; the truncation moves "
        "the sample's moments from the normal's where a bound is near the mean (nearest: {}, "
        "{:.2f} sd from the mean).",
        close, n, means, n, nearest_case, nearest_bound_sd);
  }
  return item;
}

Item figure_5_15(const StepOutputs& steps) {
  Item item;
  item.rule =
      "For each case, the DEM's broken fraction of AA bonds against P(Fbar) from g fitted to the "
      "same run's forces and h (verify). reproduced when in every case they agree within the "
      "config's parting tolerance up to at least the analytic 5 % breakage limit (P(Fbar) = "
      "0.05); partly when they do in at least half of the cases; else not_reproduced.";
  item.csv_name = "figure_5_15.csv";
  item.table.header = {"case",
                       "agree up to Fbar N",
                       "part at Fbar N",
                       "DEM run ends at Fbar N",
                       "P = 0.05 at Fbar N",
                       "DEM 0.05 at Fbar N",
                       "largest difference (at Fbar N)"};
  nlohmann::json cases = nlohmann::json::array();
  int n = 0, agree = 0, short_range = 0;
  for (const auto& id : steps.finished_with("verify-")) {
    const auto report = verify_report(steps, id);
    const auto& cmp = report.at("comparison");
    const auto& c = cmp.contains("as_given") ? cmp.at("as_given") : cmp.at("empirical");
    auto opt = [](const nlohmann::json& v) {
      return v.is_null() ? std::optional<double>() : std::optional<double>(v.get<double>());
    };
    std::optional<double> limit, dem_limit;
    for (const auto& l : report.at("breakage_limits"))
      if (std::abs(l.at("level").get<double>() - 0.05) < 1e-12) {
        limit = opt(l.at("analytic_as_given_N"));
        if (!limit) limit = opt(l.at("analytic_empirical_N"));
        dem_limit = opt(l.at("dem_N"));
      }
    const auto upto = opt(c.at("agreement_upto_fbar_N"));
    const auto parting = opt(c.at("parting_fbar_N"));
    const double dem_end = cmp.at("fbar_range_N").at(1).get<double>();
    const bool ok = limit && upto && *upto >= *limit;
    ++n;
    agree += ok ? 1 : 0;
    // Not agreeing to the limit: the curves part before it, or the DEM's loading ends first.
    if (!ok && limit && !(parting && *parting < *limit) && dem_end < *limit) ++short_range;
    const std::string name = id.substr(7);
    add_row(item, {name, fixed(upto, 1), fixed(parting, 1), fixed(dem_end, 1), fixed(limit, 1),
                   fixed(dem_limit, 1),
                   fmt::format("{:+.3f} ({:.1f})", c.at("largest_difference_signed").get<double>(),
                               c.at("largest_difference_fbar_N").get<double>())});
    cases.push_back(
        {{"case", name},
         {"agreement_upto_fbar_N", c.at("agreement_upto_fbar_N")},
         {"parting_fbar_N", c.at("parting_fbar_N")},
         {"analytic_limit_0_05_N", limit ? nlohmann::json(*limit) : nlohmann::json()},
         {"dem_limit_0_05_N", dem_limit ? nlohmann::json(*dem_limit) : nlohmann::json()},
         {"agrees_to_limit", ok}});
  }
  if (n == 0) return not_run_item("", "", "no verify step finished");
  item.data["cases"] = cases;
  item.data["cases_agreeing_to_limit"] = agree;
  if (agree == n) {
    item.verdict = Verdict::reproduced;
  } else {
    item.verdict = 2 * agree >= n ? Verdict::partly : Verdict::not_reproduced;
    item.reason = fmt::format(
        "in {} of {} cases DEM and P part before the analytic 5 % breakage limit; in {} more the "
        "DEM run ends (its last rising Fbar) below that limit, so the agreement there is untested",
        n - agree - short_range, n, short_range);
  }
  return item;
}

Item figure_5_16(const StepOutputs& steps) {
  Item item;
  item.rule =
      "The force at which P(Fbar) reaches 5 %, by case: once from the seed's coefficients (g of "
      "table 5.2, h of table 5.5; mixlab crush), once from each case's own DEM run (g fitted to "
      "its forces; verify). The seed says aggregate type moves the limits more than mixture "
      "type: the range over the Superpave-C aggregates should exceed the range over the "
      "mixtures of hard limestone and of sandstone. reproduced when it does for both sources; "
      "partly when for one; else not_reproduced.";
  item.csv_name = "figure_5_16.csv";
  item.table.header = {"case", "aggregate", "mixture", "seed coefficients: 5 % limit N",
                       "mixlab DEM fit: 5 % limit N"};
  const auto cases = chapter5_cases(steps);
  std::map<std::string, std::optional<double>> seed_limit, model_limit;
  const nlohmann::json crush = steps.finished("crush")
                                   ? steps.document("crush")
                                   : nlohmann::json{{"cases", nlohmann::json::array()}};
  for (const auto& c : crush.at("cases"))
    for (const auto& l : c.at("breakage_limits"))
      if (std::abs(l.at("probability").get<double>() - 0.05) < 1e-12 && !l.at("fbar").is_null())
        seed_limit[c.at("case").get<std::string>()] = l.at("fbar").get<double>();
  for (const auto& id : steps.finished_with("verify-")) {
    const nlohmann::json report = verify_report(steps, id);
    for (const auto& l : report.at("breakage_limits"))
      if (std::abs(l.at("level").get<double>() - 0.05) < 1e-12 &&
          !l.at("analytic_as_given_N").is_null())
        model_limit[id.substr(7)] = l.at("analytic_as_given_N").get<double>();
  }
  // Range of the limits over the cases whose column `key` equals `value`.
  auto range = [&](const std::map<std::string, std::optional<double>>& limits,
                   const std::string& key, const std::string& value) -> std::optional<double> {
    std::vector<double> v;
    for (const auto& [name, row] : cases)
      if (row.at(key) == value && limits.count(name) && limits.at(name))
        v.push_back(*limits.at(name));
    if (v.size() < 2) return std::nullopt;
    return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
  };
  for (const auto& [name, row] : cases) {
    auto cell = [&](const std::map<std::string, std::optional<double>>& m) {
      return m.count(name) ? fixed(m.at(name), 1) : std::string("-");
    };
    add_row(item,
            {name, row.at("aggregate"), row.at("mixture"), cell(seed_limit), cell(model_limit)});
  }
  int holds = 0, sources = 0;
  for (const auto* limits : {&seed_limit, &model_limit}) {
    const auto by_aggregate = range(*limits, "mixture", "Superpave-C");
    const auto hard = range(*limits, "aggregate", "hard_limestone");
    const auto sand = range(*limits, "aggregate", "sandstone");
    const std::string source = limits == &seed_limit ? "seed coefficients" : "mixlab DEM fits";
    if (!by_aggregate || (!hard && !sand)) {
      item.notes.push_back(source + ": too few limits to compare.");
      continue;
    }
    ++sources;
    const bool ok = *by_aggregate > hard.value_or(0.0) && *by_aggregate > sand.value_or(0.0);
    holds += ok ? 1 : 0;
    item.notes.push_back(fmt::format(
        "{}: range over the Superpave-C aggregates {:.1f} N; over hard-limestone mixtures {} N, "
        "over sandstone mixtures {} N.",
        source, *by_aggregate, fixed(hard, 1), fixed(sand, 1)));
  }
  if (sources == 0) return not_run_item("", "", "too few breakage limits to compare");
  for (const char* group : {"superpave", "hard_limestone", "sandstone"})
    item.figures.push_back(steps.file("crush", std::string(group) + ".svg"));
  if (holds == 2) {
    item.verdict = Verdict::reproduced;
  } else {
    item.verdict = holds == 1 ? Verdict::partly : Verdict::not_reproduced;
    item.reason = fmt::format(
        "the aggregate range exceeds the mixture ranges for {} of {} "
        "sources (see the ranges above)",
        holds, sources);
  }
  return item;
}

}  // namespace mixlab::reproduce::detail
