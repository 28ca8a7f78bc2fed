// mixlab forcefit / crush / bench crush: the force PDF g of the normalised maximum
// contact force and the crushing probability P(Fbar) of seed chapter V. Strings from the command
// line become prob/stats types here; the libraries never print.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "appkit/atomic_file.h"
#include "appkit/csv_column.h"
#include "appkit/csv_text.h"
#include "appkit/key_values.h"
#include "appkit/number_list.h"
#include "appkit/output_folder.h"
#include "appkit/plot.h"
#include "appkit/run_info.h"
#include "commands.h"
#include "documents.h"
#include "mixlab/prob/crushing.h"
#include "mixlab/prob/force_fit.h"
#include "mixlab/prob/uncertainty.h"
#include "mixlab/stats/distribution.h"

namespace mixlab::apps {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- parsing at the edge ----------------------------------------------------------------

// "k1=v1,k2=v2" -> the numbers of `names`, in that order; every one must be given, no other.
std::vector<double> parse_coefficients(const std::string& option, const std::string& text,
                                       const std::vector<std::string>& names) {
  const KeyValues kv = parse_key_values(option, text, names);
  std::vector<double> out;
  for (const auto& n : names) out.push_back(kv.number(n));
  return out;
}

prob::ForcePdf parse_force_pdf(const std::string& text) {
  const auto k = parse_coefficients("--force-pdf", text, {"a", "b", "c", "d"});
  return prob::ForcePdf(k[0], k[1], k[2], k[3]);
}

// "normal:mean=149,sd=60" (FAMILY:PARAMS, names as in `mixlab fit --json`); without "FAMILY:"
// the family is normal.
stats::Distribution parse_strength(const std::string& text) {
  auto colon = text.find(':');
  const stats::Family family = colon == std::string::npos
                                   ? stats::Family::normal
                                   : stats::parse_family(text.substr(0, colon));
  if (colon == std::string::npos) colon = static_cast<std::size_t>(-1);  // parameters start at 0
  std::vector<std::string> names;
  for (auto n : stats::parameter_names(family)) names.emplace_back(n);
  return stats::Distribution(
      family, parse_coefficients("--strength " + std::string(stats::to_string(family)),
                                 text.substr(colon + 1), names));
}

std::pair<double, double> parse_range(const std::string& text) {
  const auto parts = parse_number_list("--strength-range", text);
  if (parts.size() != 2)
    throw std::invalid_argument(fmt::format("--strength-range: '{}' is not MIN,MAX (N)", text));
  const double lo = parts[0], hi = parts[1];
  if (!(lo < hi))
    throw std::invalid_argument(fmt::format("--strength-range: MIN {} must be < MAX {}", lo, hi));
  return {lo, hi};
}

// "20,40,60" or "FROM:TO:STEP" (N), at most 10^6 values; every value > 0.
std::vector<double> parse_fbar(const std::string& text) {
  const std::vector<double> out = parse_number_steps("--fbar", text, 1000000);
  for (double f : out)
    if (!(f > 0.0))
      throw std::invalid_argument(fmt::format(
          "--fbar: {} N is not > 0 (the mean maximum contact force must be positive)", f));
  return out;
}

json null_if_nan(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json force_pdf_json(const prob::ForcePdf& g, bool normalized) {
  return {{"a", g.a()},
          {"b", g.b()},
          {"c", g.c()},
          {"d", g.d()},
          {"area", g.area()},
          {"mean", g.mean()},
          {"normalized", normalized}};
}

// ---- forcefit ---------------------------------------------------------------------------

json forcefit_json(const prob::ForceFitResult& r, const ForcefitOptions& o, std::size_t stages) {
  const auto& g = r.pdf;
  json fp = force_pdf_json(g, g.is_normalized());
  const char* names[] = {"a", "b", "c", "d"};
  json se, cov = json::array();
  for (int i = 0; i < 4; ++i) {
    se[names[i]] = null_if_nan(r.std_errors[i]);
    json row = json::array();
    for (int j = 0; j < 4; ++j) row.push_back(null_if_nan(r.covariance[i][j]));
    cov.push_back(row);
  }
  fp["std_errors"] = se;
  fp["covariance"] = {{"parameters", {"a", "b", "c", "d"}}, {"matrix", cov}};
  json bins = json::array();
  for (std::size_t i = 0; i < r.histogram.centre.size(); ++i)
    bins.push_back({{"centre", r.histogram.centre[i]},
                    {"count", r.histogram.count[i]},
                    {"density", r.histogram.density[i]},
                    {"fitted", g.pdf(r.histogram.centre[i])}});
  const auto& s = r.summary;
  return {{"file", o.file},
          {"column", o.column},
          {"method", prob::to_string(r.method)},
          {"n", r.n},
          {"stages", stages},
          {"normalisation", "each force divided by the mean force of its stage, then pooled"},
          {"force_pdf", fp},
          {"r_squared", null_if_nan(r.r_squared)},
          {"sse", r.sse},
          {"log_likelihood", null_if_nan(r.log_likelihood)},
          {"bin_width", r.histogram.width},
          {"fit_quantile", o.fit_quantile},
          {"bins", bins},
          {"summary",
           {{"converged", s.converged},
            {"solver", s.solver},
            {"termination", s.termination},
            {"start", s.start},
            {"iterations", s.iterations},
            {"function_evaluations", s.function_evaluations},
            {"jacobian_evaluations", s.jacobian_evaluations},
            {"initial_cost", s.initial_cost},
            {"final_cost", s.final_cost}}}};
}

// The fit of `forcefit` on forces in memory (`where` names them in errors): the result and the
// number of stages.
std::pair<prob::ForceFitResult, std::size_t> forcefit_run(const std::vector<double>& values,
                                                          const std::vector<std::string>& groups,
                                                          const ForcefitOptions& o,
                                                          const std::string& where) {
  const prob::ForceFitMethod method = prob::parse_force_fit_method(o.method);
  if (!groups.empty() && groups.size() != values.size())
    throw std::invalid_argument(
        fmt::format("{}: {} stage labels for {} forces", where, groups.size(), values.size()));
  if (values.size() < 10)
    throw std::invalid_argument(
        fmt::format("{} has {} value(s); at least 10 forces are needed", where, values.size()));
  for (std::size_t i = 0; i < values.size(); ++i)
    if (values[i] < 0)
      throw std::invalid_argument(fmt::format("{}, value {} is {}: maximum contact forces are >= 0",
                                              where, i + 1, values[i]));
  const std::vector<double> f = prob::normalize_by_stage_mean(values, groups);
  std::size_t stages = 1;
  if (!groups.empty()) {
    std::vector<std::string> g = groups;
    std::sort(g.begin(), g.end());
    stages = static_cast<std::size_t>(std::unique(g.begin(), g.end()) - g.begin());
  }
  prob::ForceFitOptions fo;
  fo.method = method;
  if (o.bins < 0) throw std::invalid_argument(fmt::format("--bins: {} is not >= 2", o.bins));
  fo.bins = static_cast<std::size_t>(o.bins);
  fo.fit_quantile = o.fit_quantile;
  return {prob::fit_force_pdf(f, fo), stages};
}

void run_forcefit(const ForcefitOptions& o) {
  std::optional<OutputFolder> folder;  // checked before any work (appkit/output_folder.h)
  if (!o.out.empty()) folder.emplace(o.out);
  const prob::ForceFitMethod method = prob::parse_force_fit_method(o.method);
  CsvColumnOptions copt;
  if (!o.stage_column.empty()) copt.group_column = o.stage_column;
  const CsvColumn data = read_csv_column(o.file, o.column, copt);
  const auto [r, stages] =
      forcefit_run(data.values, data.groups, o, fmt::format("{}: column '{}'", o.file, o.column));
  const json doc = forcefit_json(r, o, stages);

  WritingFiles writing;
  if (!o.out.empty()) {
    const fs::path dir(o.out);
    CsvWriter bins({"centre", "count", "density", "fitted"});
    for (std::size_t i = 0; i < r.histogram.centre.size(); ++i)
      bins.cells(csv_number(r.histogram.centre[i], 17), csv_exact(r.histogram.count[i]),
                 csv_number(r.histogram.density[i], 17),
                 csv_number(r.pdf.pdf(r.histogram.centre[i]), 17));
    write_file_atomic(dir / "bins.csv", bins.text());
    Figure fig;
    fig.title = fmt::format("force PDF fit ({}): a={:.4g} b={:.4g} c={:.4g} d={:.4g}", o.method,
                            r.pdf.a(), r.pdf.b(), r.pdf.c(), r.pdf.d());
    fig.x_label = "normalised maximum contact force f = F / mean";
    fig.y_label = "probability density";
    Series bars{"histogram", SeriesStyle::boxes, r.histogram.centre, r.histogram.density,
                {},          r.histogram.width,  "#9ecae1",          1.0};
    Series line{"g(f)", SeriesStyle::line, {}, {}, {}, 0.0, "#d62728", 2.0};
    for (int i = 0; i <= 400; ++i) {
      const double x = r.histogram.upper * i / 400.0;
      line.x.push_back(x);
      line.y.push_back(r.pdf.pdf(x));
    }
    fig.series = {bars, line};
    render_figure(fig, dir / "forcefit");
    json info = run_info({{"file", o.file},
                          {"column", o.column},
                          {"stage_column", o.stage_column},
                          {"method", o.method},
                          {"bins", r.histogram.centre.size()},
                          {"fit_quantile", o.fit_quantile}});
    info["summary"] = doc;
    write_file_atomic(dir / "run.json", to_json_text(info));
  }
  if (o.json_out) {
    fmt::print("{}", to_json_text(doc));
    return;
  }
  const char* names[] = {"a", "b", "c", "d"};
  fmt::print(
      "force PDF g(f) = (f+a)^b exp(-c f - d) fitted by {} to {} forces ({} stage(s), each divided "
      "by its mean)\n",
      o.method, r.n, stages);
  const double values[] = {r.pdf.a(), r.pdf.b(), r.pdf.c(), r.pdf.d()};
  for (int i = 0; i < 4; ++i)
    fmt::print("  {} = {:>12.6g}   std. error {:.3g}\n", names[i], values[i], r.std_errors[i]);
  fmt::print("  area = {:.6g}, mean = {:.6g}, R^2 = {:.6f} on {} bins of width {:.4g}\n",
             r.pdf.area(), r.pdf.mean(), r.r_squared, r.histogram.centre.size(), r.histogram.width);
  if (method == prob::ForceFitMethod::mle)
    fmt::print("  log-likelihood = {:.6f}\n", r.log_likelihood);
  fmt::print("  solver: {}; {} after {} iterations\n", r.summary.solver, r.summary.termination,
             r.summary.iterations);
  if (!o.out.empty()) fmt::print("results written to {}\n", o.out);
}

// ---- crush ------------------------------------------------------------------------------

prob::CrushingOptions crushing_options(double tol) {
  prob::CrushingOptions c;
  if (!(tol >= 1.2e-14 && tol < 1.0))
    throw std::invalid_argument(fmt::format(
        "--tol: {} must be in [1.2e-14, 1) (QUADPACK's limit is 50 * DBL_EPSILON)", tol));
  c.outer.relative_tolerance = tol;
  return c;
}

std::vector<double> parse_levels(const std::string& text) {
  const std::vector<double> out = parse_number_list("--levels", text);
  for (double v : out)
    if (!(v > 0.0 && v < 1.0))
      throw std::invalid_argument(fmt::format("--levels: {} is not in (0, 1)", v));
  return out;
}

// Covariance for the band: the forcefit --json document (force_pdf.covariance, a b c d) plus
// --strength-se NAME=SE,... as independent variances of h's parameters.
std::vector<double> band_covariance(const CrushOptions& o, const stats::Distribution& h) {
  const std::size_t k = 4 + h.parameters().size();
  std::vector<double> cov(k * k, 0.0);
  if (!o.covariance.empty()) {
    std::ifstream in(o.covariance);
    if (!in)
      throw std::invalid_argument(fmt::format("--covariance: cannot open '{}'", o.covariance));
    json doc;
    try {
      doc = json::parse(in);
    } catch (const json::exception& e) {
      throw std::invalid_argument(
          fmt::format("--covariance {}: not JSON ({})", o.covariance, e.what()));
    }
    const json* c = doc.contains("force_pdf") ? &doc["force_pdf"] : &doc;
    if (!c->contains("covariance") || !(*c)["covariance"].contains("matrix"))
      throw std::invalid_argument(fmt::format(
          "--covariance {}: no force_pdf.covariance.matrix (write it with mixlab forcefit --json)",
          o.covariance));
    const json& m = (*c)["covariance"]["matrix"];
    if (!m.is_array() || m.size() != 4)
      throw std::invalid_argument(fmt::format(
          "--covariance {}: force_pdf.covariance.matrix must be 4 x 4 (a, b, c, d)", o.covariance));
    for (std::size_t i = 0; i < 4; ++i) {
      if (!m[i].is_array() || m[i].size() != 4)
        throw std::invalid_argument(fmt::format(
            "--covariance {}: row {} of the matrix is not 4 numbers", o.covariance, i + 1));
      for (std::size_t j = 0; j < 4; ++j) {
        if (!m[i][j].is_number())
          throw std::invalid_argument(fmt::format("--covariance {}: entry ({}, {}) is not a number",
                                                  o.covariance, i + 1, j + 1));
        cov[i * k + j] = m[i][j].get<double>();
      }
    }
  }
  if (!o.strength_se.empty()) {
    std::vector<std::string> names;
    for (auto n : stats::parameter_names(h.family())) names.emplace_back(n);
    const auto se = parse_coefficients("--strength-se", o.strength_se, names);
    for (std::size_t i = 0; i < names.size(); ++i) {
      const double s = se[i];
      if (s < 0)
        throw std::invalid_argument(fmt::format("--strength-se {}: {} is negative", names[i], s));
      cov[(4 + i) * k + 4 + i] = s * s;
    }
  }
  return cov;
}

struct CrushRun {
  prob::CrushingModel model;
  std::vector<prob::ProbabilityPoint> curve;
  std::vector<double> nested;  // --check-nested
  double limit = 0.0;
  std::vector<prob::BreakageLimit> limits;
  std::optional<prob::ProbabilityBand> band;
};

json crush_json(const CrushRun& r, const CrushOptions& o) {
  const auto& m = r.model;
  const auto& h = m.strength.distribution();
  json params;
  const auto names = stats::parameter_names(h.family());
  for (std::size_t i = 0; i < names.size(); ++i) params[std::string(names[i])] = h.parameters()[i];
  json doc;
  doc["force_pdf"] =
      force_pdf_json(m.force, m.force_convention == prob::ForcePdfConvention::normalized);
  doc["strength"] = {
      {"distribution", std::string(stats::to_string(h.family()))},
      {"parameters", params},
      {"range",
       {m.strength.min(),
        std::isfinite(m.strength.max()) ? json(m.strength.max()) : json(nullptr)}},
      {"mass", m.strength.mass()},
      {"renormalized", m.strength_convention == prob::StrengthConvention::renormalized}};
  json curve = json::array();
  for (std::size_t i = 0; i < r.curve.size(); ++i) {
    json p = {{"fbar", r.curve[i].fbar},
              {"probability", r.curve[i].probability},
              {"error_estimate", r.curve[i].error_estimate}};
    if (o.contacts > 0)
      p["grain_probability"] = prob::grain_probability(r.curve[i].probability, o.contacts);
    if (r.band) {
      p["band_lower"] = r.band->lower[i];
      p["band_upper"] = r.band->upper[i];
    }
    curve.push_back(p);
  }
  doc["curve"] = curve;
  doc["limit_probability"] = r.limit;
  json limits = json::array();
  for (const auto& l : r.limits)
    limits.push_back(
        {{"probability", l.probability}, {"fbar", l.fbar ? json(*l.fbar) : json(nullptr)}});
  doc["breakage_limits"] = limits;
  if (o.check_nested) {
    double worst = 0.0;
    for (std::size_t i = 0; i < r.curve.size(); ++i)
      if (r.curve[i].probability > 0)
        worst = std::max(worst,
                         std::fabs(r.nested[i] - r.curve[i].probability) / r.curve[i].probability);
    doc["nested_check"] = {{"max_relative_difference", worst}, {"points", r.curve.size()}};
  }
  if (o.contacts > 0)
    doc["grain"] = {{"contacts", o.contacts},
                    {"assumption", "1 - (1 - P)^N: the N contacts of a grain break independently"}};
  if (r.band)
    doc["band"] = {{"lower_level", r.band->lower_level},
                   {"upper_level", r.band->upper_level},
                   {"curves", r.band->curves},
                   {"rejected_draws", r.band->rejected},
                   {"source", "multivariate normal draws from the parameter covariance"},
                   {"seed", o.seed}};
  return doc;
}

std::string conventions_text(const prob::CrushingModel& m) {
  return fmt::format("g {} (area {:.6g}), h {} on [{}, {}] N (mass {:.6g})",
                     m.force_convention == prob::ForcePdfConvention::normalized
                         ? "divided by its area"
                         : "as given",
                     m.force.area(),
                     m.strength_convention == prob::StrengthConvention::renormalized
                         ? "renormalised"
                         : "truncated, not renormalised",
                     m.strength.min(), m.strength.max(), m.strength.mass());
}

CrushRun compute_crush(prob::CrushingModel model, const std::vector<double>& fbar,
                       const CrushOptions& o) {
  CrushRun r{model, {}, {}, 0.0, {}, std::nullopt};
  const prob::CrushingOptions copt = crushing_options(o.tol);
  prob::CrushingProbability p(model, copt);
  r.curve = p.curve(fbar);
  if (o.check_nested)
    for (double f : fbar) r.nested.push_back(p.probability_nested(f).probability);
  r.limit = p.limit();
  for (double level : parse_levels(o.levels)) r.limits.push_back(p.breakage_limit(level));
  if (!o.covariance.empty() || !o.strength_se.empty()) {
    stats::Engine engine(o.seed);
    prob::BandOptions bo;
    bo.draws = o.draws;
    bo.crushing = copt;
    r.band = prob::band_from_covariance(model, band_covariance(o, model.strength.distribution()),
                                        fbar, engine, bo);
  }
  return r;
}

std::string curve_csv(const CrushRun& r, const CrushOptions& o) {
  std::vector<std::string> header{"fbar_N", "probability", "error_estimate"};
  if (o.contacts > 0) header.emplace_back("grain_probability");
  if (r.band) header.insert(header.end(), {"band_lower", "band_upper"});
  CsvWriter csv(header);
  for (std::size_t i = 0; i < r.curve.size(); ++i) {
    std::vector<std::string> row{csv_number(r.curve[i].fbar, 17),
                                 csv_number(r.curve[i].probability, 17),
                                 csv_number(r.curve[i].error_estimate, 3)};
    if (o.contacts > 0)
      row.push_back(csv_number(prob::grain_probability(r.curve[i].probability, o.contacts), 17));
    if (r.band)
      row.insert(row.end(), {csv_number(r.band->lower[i], 17), csv_number(r.band->upper[i], 17)});
    csv.row(row);
  }
  return csv.text();
}

Series curve_series(const CrushRun& r, const std::string& title, const std::string& color) {
  Series s{title, SeriesStyle::line, {}, {}, {}, 0.0, color, 2.0};
  for (const auto& p : r.curve) {
    s.x.push_back(p.fbar);
    s.y.push_back(p.probability);
  }
  return s;
}

void run_crush_cases(const CrushOptions& o);

// One curve of `crush` (not --cases), computed.
CrushRun crush_run(const CrushOptions& o) {
  if (o.force_pdf.empty())
    throw std::invalid_argument("--force-pdf a=..,b=..,c=..,d=.. is required (or --cases FILE)");
  const prob::ForcePdf g = parse_force_pdf(o.force_pdf);
  if (o.strength.empty())
    throw std::invalid_argument(
        "--strength [FAMILY:]NAME=VALUE,... is required (e.g. normal:mean=149,sd=60; the family "
        "defaults to normal)");
  const stats::Distribution h = parse_strength(o.strength);
  std::optional<prob::StrengthModel> sm;
  if (o.range.empty()) {
    sm.emplace(h);
  } else {
    const auto [lo, hi] = parse_range(o.range);
    sm.emplace(h, lo, hi);
  }
  if (o.contacts < 0)
    throw std::invalid_argument(fmt::format("--contacts-per-grain: {} is not >= 1", o.contacts));
  const prob::CrushingModel model{
      g, *sm,
      o.normalize_force ? prob::ForcePdfConvention::normalized : prob::ForcePdfConvention::as_given,
      o.renormalize_strength ? prob::StrengthConvention::renormalized
                             : prob::StrengthConvention::truncated};
  // Default Fbar: 200 points up to the top of the strength range (or h's 99.9 % quantile).
  std::vector<double> fbar;
  if (o.fbar.empty()) {
    const double top = std::isfinite(sm->max()) ? sm->max() : h.quantile(0.999);
    for (int i = 1; i <= 200; ++i) fbar.push_back(top * i / 200.0);
  } else {
    fbar = parse_fbar(o.fbar);
  }
  return compute_crush(model, fbar, o);
}

void run_crush(const CrushOptions& o) {
  if (!o.cases.empty()) return run_crush_cases(o);
  std::optional<OutputFolder> folder;  // checked before any work (appkit/output_folder.h)
  if (!o.out.empty()) folder.emplace(o.out);
  const CrushRun r = crush_run(o);
  const json doc = crush_json(r, o);
  const prob::CrushingModel& model = r.model;
  const prob::StrengthModel* sm = &r.model.strength;
  const prob::ForcePdf& g = r.model.force;

  WritingFiles writing;
  if (!o.out.empty()) {
    const fs::path dir(o.out);
    write_file_atomic(dir / "curve.csv", curve_csv(r, o));
    Figure fig;
    fig.title = "crushing probability, " + conventions_text(model);
    fig.x_label = "mean maximum contact force Fbar (N)";
    fig.y_label = "probability of bond breakage P";
    if (r.band) {
      Series b{"5-95 % band", SeriesStyle::band, {}, {}, {}, 0.0, "#c6dbef", 1.0};
      b.x = r.band->fbar;
      b.y = r.band->upper;
      b.y_low = r.band->lower;
      fig.series.push_back(b);
    }
    fig.series.push_back(curve_series(r, "P(Fbar), seed eq. 5.8", "#1f77b4"));
    render_figure(fig, dir / "crush");
    json info = run_info({{"force_pdf", o.force_pdf},
                          {"strength", o.strength},
                          {"strength_range",
                           {sm->min(), std::isfinite(sm->max()) ? json(sm->max()) : json(nullptr)}},
                          {"fbar", o.fbar.empty() ? "200 points up to the range maximum" : o.fbar},
                          {"normalize_force_pdf", o.normalize_force},
                          {"renormalize_strength", o.renormalize_strength},
                          {"tol", o.tol},
                          {"levels", o.levels},
                          {"contacts_per_grain", o.contacts},
                          {"covariance", o.covariance},
                          {"strength_se", o.strength_se},
                          {"draws", o.draws},
                          {"seed", o.seed}});
    info["summary"] = doc;
    write_file_atomic(dir / "run.json", to_json_text(info));
  }
  if (o.json_out) {
    fmt::print("{}", to_json_text(doc));
    return;
  }
  fmt::print("crushing probability P(Fbar), seed eq. 5.8; conventions: {}\n",
             conventions_text(model));
  fmt::print("g: a={} b={} c={} d={}, area {:.6g}, mean {:.6g}\n", g.a(), g.b(), g.c(), g.d(),
             g.area(), g.mean());
  fmt::print("{:>12} {:>22} {:>10}{}{}\n", "Fbar (N)", "P", "error est",
             o.contacts > 0 ? fmt::format(" {:>14}", fmt::format("grain (N={})", o.contacts)) : "",
             r.band ? fmt::format(" {:>12} {:>12}", "band 5%", "band 95%") : "");
  for (std::size_t i = 0; i < r.curve.size(); ++i) {
    const auto& p = r.curve[i];
    fmt::print("{:>12.6g} {:>22.15g} {:>10.2g}", p.fbar, p.probability, p.error_estimate);
    if (o.contacts > 0)
      fmt::print(" {:>14.6g}", prob::grain_probability(p.probability, o.contacts));
    if (r.band) fmt::print(" {:>12.6g} {:>12.6g}", r.band->lower[i], r.band->upper[i]);
    fmt::print("\n");
  }
  fmt::print("limit of P as Fbar grows: {:.15g}\n", r.limit);
  for (const auto& l : r.limits) {
    if (l.fbar)
      fmt::print("breakage limit: P = {} at Fbar = {:.10g} N\n", l.probability, *l.fbar);
    else
      fmt::print("breakage limit: P = {} is never reached (limit {:.6g})\n", l.probability,
                 r.limit);
  }
  if (o.check_nested)
    fmt::print("nested quadrature check: max relative difference {:.3g}\n",
               doc["nested_check"]["max_relative_difference"].get<double>());
  if (o.contacts > 0)
    fmt::print("grain probability assumes the {} contacts of a grain break independently\n",
               o.contacts);
  if (!o.out.empty()) fmt::print("results written to {}\n", o.out);
}

// ---- crush --cases: the eight chapter-V cases and the seed's figure groupings -------------

void run_crush_cases(const CrushOptions& o) {
  const fs::path file(o.cases);
  auto col = [&](const char* name) { return read_csv_column(file, name).values; };
  CsvColumnOptions text;
  text.group_column = "case";
  const CsvColumn a = read_csv_column(file, "a", text);
  text.group_column = "groups";
  const CsvColumn groups_col = read_csv_column(file, "a", text);
  text.group_column = "label";
  const CsvColumn labels = read_csv_column(file, "a", text);
  const auto b = col("b"), c = col("c"), d = col("d"), mean = col("strength_mean_N"),
             sd = col("strength_sd_N"), lo = col("strength_min_N"), hi = col("strength_max_N");
  const fs::path groups_file = file.parent_path() / "chapter5-groups.csv";
  std::vector<double> fbar = o.fbar.empty() ? parse_fbar("2:600:2") : parse_fbar(o.fbar);
  const fs::path dir = o.out.empty() ? default_out_dir("crush-cases") : fs::path(o.out);
  const OutputFolder folder(dir);  // checked before any work (appkit/output_folder.h)

  const char* palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                           "#9467bd", "#8c564b", "#e377c2", "#17becf"};
  std::vector<CrushRun> runs;
  json cases = json::array();
  CsvWriter csv({"case", "fbar_N", "probability", "error_estimate"});
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    const std::string where = fmt::format("{}: case '{}'", o.cases, a.groups[i]);
    try {
      const prob::CrushingModel m{
          prob::ForcePdf(a.values[i], b[i], c[i], d[i]),
          prob::StrengthModel(stats::Distribution(stats::Family::normal, {mean[i], sd[i]}), lo[i],
                              hi[i]),
          o.normalize_force ? prob::ForcePdfConvention::normalized
                            : prob::ForcePdfConvention::as_given,
          o.renormalize_strength ? prob::StrengthConvention::renormalized
                                 : prob::StrengthConvention::truncated};
      CrushOptions co = o;
      co.covariance.clear();
      co.strength_se.clear();
      runs.push_back(compute_crush(m, fbar, co));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ": " + e.what());
    }
    json doc = crush_json(runs.back(), o);
    doc.erase("curve");
    doc["case"] = a.groups[i];
    doc["label"] = labels.groups[i];
    cases.push_back(doc);
    for (const auto& p : runs.back().curve)
      csv.cells(a.groups[i], csv_number(p.fbar, 17), csv_number(p.probability, 17),
                csv_number(p.error_estimate, 3));
  }
  write_file_atomic(dir / "curves.csv", csv.text());

  auto figure = [&](const std::string& stem, const std::string& title, auto keep) {
    Figure fig;
    fig.title = title;
    fig.x_label = "mean maximum contact force Fbar (N)";
    fig.y_label = "probability of bond breakage P";
    for (std::size_t i = 0; i < runs.size(); ++i)
      if (keep(i)) fig.series.push_back(curve_series(runs[i], labels.groups[i], palette[i % 8]));
    render_figure(fig, dir / stem);
    return stem;
  };
  const std::string conv = fmt::format("g {}, h {}", o.normalize_force ? "normalised" : "as given",
                                       o.renormalize_strength ? "renormalised" : "truncated");
  std::vector<std::string> figures{
      figure("all-cases", "crushing probability, eight chapter-V cases (" + conv + ")",
             [](std::size_t) { return true; })};
  const CsvColumn gnames = [&] {
    CsvColumnOptions t;
    t.group_column = "group";
    return read_csv_column(groups_file, "seed_figure", t);
  }();
  CsvColumnOptions tt;
  tt.group_column = "title";
  const CsvColumn gtitles = read_csv_column(groups_file, "seed_figure", tt);
  for (std::size_t k = 0; k < gnames.groups.size(); ++k) {
    const std::string name = gnames.groups[k];
    figures.push_back(figure(
        name, fmt::format("{} (seed fig. {}; {})", gtitles.groups[k], gnames.values[k], conv),
        [&](std::size_t i) {
          // the case's groups cell lists its figures as "name;name;..."
          return (";" + groups_col.groups[i] + ";").find(";" + name + ";") != std::string::npos;
        }));
  }
  json summary = {{"cases", cases}, {"figures", figures}, {"curves_csv", "curves.csv"}};
  json info = run_info({{"cases", o.cases},
                        {"groups", groups_file.string()},
                        {"fbar", o.fbar.empty() ? "2:600:2" : o.fbar},
                        {"normalize_force_pdf", o.normalize_force},
                        {"renormalize_strength", o.renormalize_strength},
                        {"tol", o.tol},
                        {"levels", o.levels}});
  info["summary"] = summary;
  write_file_atomic(dir / "run.json", to_json_text(info));
  if (o.json_out) {
    fmt::print("{}", to_json_text(summary));
    return;
  }
  fmt::print("{:<32} {:>9} {:>7} {:>9} {:>11} {:>11} {:>11}\n", "case", "area g", "mean g",
             "limit P", "Fbar@1% N", "Fbar@5% N", "Fbar@10% N");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    fmt::print("{:<32} {:>9.4f} {:>7.4f} {:>9.4f}", labels.groups[i], r.model.force.area(),
               r.model.force.mean(), r.limit);
    for (const auto& l : r.limits)
      fmt::print(" {:>11}", l.fbar ? fmt::format("{:.2f}", *l.fbar) : "never");
    fmt::print("\n");
  }
  fmt::print("conventions: {}; figures {} and curves.csv written to {}\n", conv,
             fmt::format("{}", fmt::join(figures, ", ")), dir.string());
}

// ---- bench crush ------------------------------------------------------------------------

struct BenchOptions {
  int repeats = 5;
  int scipy_points = 20;
  std::string python;
};

std::optional<std::string> python_with_scipy(const std::string& preferred) {
  std::vector<std::string> candidates;
  if (!preferred.empty()) candidates.push_back(preferred);
  candidates.push_back("python3");
  candidates.push_back("/usr/bin/python3");
  for (const auto& p : candidates)
    if (std::system((p + " -c 'import scipy' >/dev/null 2>&1").c_str()) == 0) return p;
  return std::nullopt;
}

void run_bench_crush(const BenchOptions& b) {
  // Hard limestone Superpave (Tables 5.2 and 5.5), g as given, h truncated; 1,000 points.
  const prob::CrushingModel model{
      prob::ForcePdf(2.03, 64, 24, 49),
      prob::StrengthModel(stats::Distribution(stats::Family::normal, {149, 60}), 0, 349)};
  std::vector<double> fbar;
  for (int i = 1; i <= 1000; ++i) fbar.push_back(0.4 * i);
  prob::CrushingProbability p(model);
  std::vector<double> ms;
  std::size_t evaluations = 0;
  double checksum = 0.0;
  for (int r = 0; r < std::max(1, b.repeats); ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto curve = p.curve(fbar);
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    evaluations = 0;
    checksum = 0.0;
    for (const auto& q : curve) {
      evaluations += q.evaluations;
      checksum += q.probability;
    }
  }
  std::sort(ms.begin(), ms.end());
  const double median = ms[ms.size() / 2];
  fmt::print(
      "bench crush: hard limestone Superpave, 1000 points Fbar = 0.4..400 N, tol 1e-10 relative\n");
  fmt::print(
      "  mixlab (closed-form tail, GK41 outer): median {:.3f} ms, best {:.3f} ms over {} runs "
      "({:.1f} us/point, {} integrand evaluations; goal < 10 ms); sum P = {:.15g}\n",
      median, ms.front(), ms.size(), median, evaluations, checksum);
  const auto py = python_with_scipy(b.python);
  if (!py) {
    fmt::print("  SciPy: not available (no python3 with scipy found); ratio not measured\n");
    return;
  }
  const fs::path script = data_dir().parent_path() / "apps" / "bench" / "crush_scipy.py";
  const std::string cmd =
      fmt::format("{} '{}' --points {} 2>&1", *py, script.string(), b.scipy_points);
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  if (!pipe) throw std::runtime_error("bench crush: cannot run " + cmd);
  std::string output;
  char buf[512];
  while (std::fgets(buf, sizeof buf, pipe.get())) output += buf;
  double per_point = 0.0;
  const auto pos = output.find("seconds_per_point ");
  if (pos == std::string::npos)
    throw std::runtime_error("bench crush: unexpected SciPy output: " + output);
  per_point = std::stod(output.substr(pos + 18));
  const double scipy_ms = per_point * 1000.0 * 1000.0;
  fmt::print(
      "  SciPy nested quad (epsrel 1e-10), {} of the same points: {:.2f} ms/point, {:.0f} ms "
      "extrapolated to 1000 points\n",
      b.scipy_points, per_point * 1e3, scipy_ms);
  fmt::print("  ratio SciPy / mixlab: {:.0f}x (goal >= 100x)\n", scipy_ms / median);
}

}  // namespace

nlohmann::json forcefit_document(const std::vector<double>& forces,
                                 const std::vector<std::string>& stages, const ForcefitOptions& o,
                                 const std::string& where) {
  const auto [r, count] = forcefit_run(forces, stages, o, where);
  return forcefit_json(r, o, count);
}

nlohmann::json crush_document(const CrushOptions& o) {
  if (!o.cases.empty())
    throw std::invalid_argument("--cases runs a table of cases; it has no single document here");
  return crush_json(crush_run(o), o);
}

void add_forcefit_options(CLI::App& app, ForcefitOptions& options) {
  CLI::App* f = &app;
  ForcefitOptions* ff = &options;
  f->add_option("FORCES.csv", ff->file, "CSV file of maximum contact forces (N), one per contact")
      ->required();
  f->add_option("--column", ff->column, "column of forces")->required();
  f->add_option("--stage-column", ff->stage_column,
                "column of load-stage labels; forces are divided by their stage's mean");
  f->add_option("--method", ff->method,
                "nls (least squares on the histogram, the seed's) | mle (raw forces)")
      ->capture_default_str();
  f->add_option("--bins", ff->bins, "histogram bins, at least 2 (default: ceil(2 n^(1/3)))")
      ->check(CLI::Range(2, 1000000));
  f->add_option(
       "--fit-quantile", ff->fit_quantile,
       "nls: the histogram spans [0, this quantile of the forces] (default 1 = the maximum; "
       "mixlab verify uses 0.99 for heavy-tailed DEM forces)")
      ->check(CLI::Range(0.5, 1.0));
  f->add_flag("--json", ff->json_out, "print one JSON document on stdout");
  f->add_option("--out", ff->out, "write bins.csv, forcefit.svg/png and run.json here");
}

void add_crush_options(CLI::App& app, CrushOptions& options) {
  CLI::App* c = &app;
  CrushOptions* co = &options;
  c->add_option("--force-pdf", co->force_pdf, "a=..,b=..,c=..,d=.. (seed Table 5.2)");
  c->add_option("--strength", co->strength,
                "bond strength PDF h, FAMILY:NAME=VALUE,... in N (e.g. normal:mean=149,sd=60)");
  c->add_option("--strength-range", co->range, "MIN,MAX (N); default: h's support above 0");
  c->add_option("--fbar", co->fbar, "mean maximum contact forces (N): LIST or FROM:TO:STEP");
  c->add_flag("--normalize-force-pdf", co->normalize_force, "divide g by its area");
  c->add_flag("--renormalize-strength", co->renormalize_strength,
              "divide h by its mass on the range");
  c->add_option("--tol", co->tol, "relative tolerance of the outer quadrature")
      ->capture_default_str();
  c->add_flag("--check-nested", co->check_nested,
              "also integrate the inner tail numerically and report the largest difference");
  c->add_option("--levels", co->levels, "probabilities whose breakage force limits are found")
      ->capture_default_str();
  c->add_option("--contacts-per-grain", co->contacts,
                "N: also report 1 - (1 - P)^N (assumes independent contacts)");
  c->add_option("--covariance", co->covariance,
                "forcefit --json document whose force_pdf covariance gives a 5-95 % band");
  c->add_option("--strength-se", co->strength_se,
                "standard errors of h's parameters, NAME=SE,... (band)");
  c->add_option("--draws", co->draws, "parameter sets drawn for the band")->capture_default_str();
  c->add_option("--seed", co->seed, "seed of the band's draws")->capture_default_str();
  c->add_option(
      "--cases", co->cases,
      "CSV of cases (data/examples/chapter5-cases.csv): all curves and the seed's groupings");
  c->add_flag("--json", co->json_out, "print one JSON document on stdout");
  c->add_option("--out", co->out, "write curve.csv, crush.svg/png and run.json here");
}

void add_prob_commands(CLI::App& app) {
  auto ff = std::make_shared<ForcefitOptions>();
  CLI::App* f = app.add_subcommand(
      "forcefit", "fit the force PDF g(f) = (f+a)^b exp(-c f - d) to maximum contact forces");
  add_forcefit_options(*f, *ff);
  f->callback([ff] { run_forcefit(*ff); });

  auto co = std::make_shared<CrushOptions>();
  CLI::App* c =
      app.add_subcommand("crush", "crushing probability P(Fbar) of aggregate bonds (seed eq. 5.8)");
  add_crush_options(*c, *co);
  c->callback([co] { run_crush(*co); });
}

void add_bench_prob_commands(CLI::App& bench) {
  auto bo = std::make_shared<BenchOptions>();
  CLI::App* b = bench.add_subcommand(
      "crush", "time a 1,000-point crushing-probability curve (and SciPy's nested quad)");
  b->add_option("--repeats", bo->repeats, "timed runs (median reported)")->capture_default_str();
  b->add_option("--scipy-points", bo->scipy_points,
                "points SciPy integrates (its time is extrapolated to 1000)")
      ->capture_default_str();
  b->add_option("--python", bo->python,
                "python interpreter with SciPy (default: python3, then /usr/bin/python3)");
  b->callback([bo] { run_bench_crush(*bo); });
}

}  // namespace mixlab::apps
