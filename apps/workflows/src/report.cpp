#include "mixlab/workflows/report.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/core.h>

#include "appkit/atomic_file.h"
#include "appkit/csv_column.h"
#include "appkit/html.h"
#include "appkit/plot.h"
#include "appkit/run_info.h"
#include "mixlab/prob/force_pdf.h"
#include "mixlab/stats/distribution.h"

namespace mixlab::workflows {
namespace {

namespace fs = std::filesystem;
using apps::Figure;
using apps::Series;
using apps::SeriesStyle;
using nlohmann::json;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in)
    throw std::invalid_argument(
        fmt::format("{}: cannot read (is this a verify output folder?)", p.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) |
                       (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out += table[(v >> (6 * k)) & 63u];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += table[(v >> 18) & 63u];
    out += table[(v >> 12) & 63u];
    out += i + 1 < bytes.size() ? table[(v >> 6) & 63u] : '=';
    out += '=';
  }
  return out;
}

const json& section(const json& doc, const char* key, const fs::path& file) {
  if (!doc.contains(key))
    throw std::invalid_argument(fmt::format("{}: missing section \"{}\"", file.string(), key));
  return doc.at(key);
}

std::string n3(const json& v) {
  return v.is_number() ? fmt::format("{:.4g}", v.get<double>()) : std::string("n/a");
}
std::string pct(const json& v) {
  return v.is_number() ? fmt::format("{:.2f} %", 100.0 * v.get<double>()) : std::string("n/a");
}

Series line(std::string title, std::vector<double> x, std::vector<double> y, std::string color,
            SeriesStyle style = SeriesStyle::line) {
  Series s = apps::make_series(std::move(title), style);
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = std::move(color);
  return s;
}

}  // namespace

json config_json(const VerifyConfig& c) {
  json s = {{"kind", c.specimen.kind == SpecimenConfig::Kind::synthetic ? "synthetic" : "image"},
            {"pixel_mm", c.specimen.pixel_m * 1e3},
            {"geometry", c.specimen.geometry},
            {"seed", c.specimen.seed}};
  if (c.specimen.kind == SpecimenConfig::Kind::synthetic) {
    s["gradation"] = c.specimen.gradation.string();
    s["area_fraction"] = c.specimen.area_fraction;
    s["void_fraction"] = c.specimen.void_fraction;
    s["touch_probability"] = c.specimen.touch_probability;
  } else {
    s["image"] = c.specimen.image.string();
    s["aggregate_dark"] = c.specimen.aggregate_dark;
  }
  json st = {{"seed", c.strength.seed}};
  if (c.strength.lab_csv) {
    st["lab_csv"] = c.strength.lab_csv->string();
    st["column"] = c.strength.column;
  } else {
    st["mean_N"] = c.strength.mean_n;
    st["sd_N"] = c.strength.sd_n;
    if (c.strength.particle_load_n) st["particle_load_N"] = *c.strength.particle_load_n;
  }
  if (c.strength.min_n) st["min_N"] = *c.strength.min_n;
  if (c.strength.max_n) st["max_N"] = *c.strength.max_n;
  return {{"source", c.source},
          {"specimen", s},
          {"materials", {{"file", c.materials.string()}, {"thickness_mm", c.thickness_m * 1e3}}},
          {"strength", st},
          {"loading",
           {{"velocity_mm_s", c.loading.velocity_m_s * 1e3},
            {"stop_fraction", c.loading.stop_fraction},
            {"max_displacement_mm", c.loading.max_displacement_m * 1e3},
            {"max_steps", c.loading.max_steps},
            {"record_every", c.loading.record_every},
            {"snapshot_every", c.loading.snapshot_every},
            {"unbreakable_factor", c.loading.unbreakable_factor},
            {"threads", c.loading.threads}}},
          {"analysis",
           {{"max_force", std::string(dem::to_string(c.analysis.max_force))},
            {"force_bins", c.analysis.force_bins},
            {"force_fit_quantile", c.analysis.force_fit_quantile},
            {"parting_tolerance", c.analysis.parting_tolerance},
            {"breakage_levels", c.analysis.breakage_levels}}}};
}

void write_verification(const fs::path& dir, VerifyData data, const json& provenance) {
  data.report["provenance"] = provenance;
  apps::write_file_atomic(dir / "load_curve.csv", data.load_curve_csv);
  apps::write_file_atomic(dir / "forces.csv", data.forces_csv);
  apps::write_file_atomic(dir / "breakage.csv", data.breakage_csv);
  apps::write_file_atomic(dir / "analytic.csv", data.analytic_csv);
  apps::write_file_atomic(dir / "strengths.csv", data.strengths_csv);
  apps::write_file_atomic(dir / "specimen.png",
                          std::string_view(reinterpret_cast<const char*>(data.specimen_png.data()),
                                           data.specimen_png.size()));
  // report.json last: its presence means the folder is complete.
  apps::write_file_atomic(dir / "report.json", apps::to_json_text(data.report));
}

namespace {

// The sections of report.json a report is built from (each one required).
struct ReportSections {
  const json& doc;
  const fs::path& file;
  const json& specimen = section(doc, "specimen", file);
  const json& materials = section(doc, "materials", file);
  const json& run1 = section(doc, "unbreakable_run", file);
  const json& ff = section(doc, "force_fit", file);
  const json& st = section(doc, "strength", file);
  const json& run2 = section(doc, "breakable_run", file);
  const json& an = section(doc, "analytic", file);
  const json& cmp = section(doc, "comparison", file);
  const json& limits = section(doc, "breakage_limits", file);
  const json& inputs = section(doc, "inputs", file);
  const json& prov = section(doc, "provenance", file);
  // The comparison the summary leads with: the fitted g as given when a fit converged, else the
  // empirical force distribution.
  const std::string primary = cmp.contains("as_given") ? "as_given" : "empirical";
};

using apps::html_escape;
using apps::html_table;

// Force-displacement with the stages.
void figure_force_displacement(const fs::path& dir, const fs::path& fig,
                               const ReportSections& sec) {
  const json& run1 = sec.run1;
  const json& run2 = sec.run2;
  apps::CsvColumnOptions g;
  g.group_column = "run";
  const auto u = apps::read_csv_column(dir / "load_curve.csv", "displacement_mm", g);
  const auto p = apps::read_csv_column(dir / "load_curve.csv", "load_N", g);
  Figure f = apps::make_figure("IDT force-displacement", "strip closure (mm)", "load P (N)");
  Series a = line("unbreakable bonds (x" + n3(run1.at("strength_factor")) + ")", {}, {}, "#1f77b4");
  Series b =
      line("AA bonds from h, MM/AM x" + n3(run2.at("MM_AM_strength_factor")), {}, {}, "#d62728");
  for (std::size_t i = 0; i < u.values.size(); ++i)
    (u.groups[i] == "unbreakable" ? a : b).x.push_back(u.values[i]),
        (u.groups[i] == "unbreakable" ? a : b).y.push_back(p.values[i]);
  Series s = line("load stages (I peak, II 50 % of peak, III 2 kN)", {}, {}, "#000000",
                  SeriesStyle::points);
  for (const auto& stg : run1.at("stages")) {
    s.x.push_back(stg.at("displacement_mm").get<double>());
    s.y.push_back(stg.at("load_N").get<double>());
  }
  f.series = {a, b};
  if (!s.x.empty()) f.series.push_back(s);
  f.x_min = 0.0;
  apps::render_figure(f, fig / "force_displacement");
}

// Histogram of normalised forces with g.
void figure_force_histogram(const fs::path& fig, const ReportSections& sec) {
  const json& ff = sec.ff;
  Figure f = apps::make_figure("Normalised maximum AA contact forces, all stages pooled",
                               "f = max contact force / stage mean (-)", "probability density (-)");
  Series h = line("DEM (n = " + std::to_string(ff.at("n").get<std::size_t>()) + ")",
                  ff.at("histogram").at("centre").get<std::vector<double>>(),
                  ff.at("histogram").at("density").get<std::vector<double>>(), "#999999",
                  SeriesStyle::boxes);
  h.box_width = ff.at("histogram").at("width").get<double>();
  f.series.push_back(h);
  const double top = h.x.empty() ? 4.0 : h.x.back() + h.box_width;
  for (const char* m : {"nls", "mle"}) {
    const json& k = ff.at(m);
    if (k.contains("failed")) continue;
    const prob::ForcePdf g(k.at("a").get<double>(), k.at("b").get<double>(),
                           k.at("c").get<double>(), k.at("d").get<double>());
    Series s = line(fmt::format("g, {} (area {:.3f})", m, g.area()), {}, {},
                    std::string(m) == "nls" ? "#1f77b4" : "#ff7f0e");
    for (int i = 0; i <= 300; ++i) {
      const double x = top * i / 300.0;
      s.x.push_back(x);
      s.y.push_back(g.pdf(x));
    }
    f.series.push_back(s);
  }
  f.x_min = 0.0;
  apps::render_figure(f, fig / "force_histogram");
}

// Strength distribution.
void figure_strength(const fs::path& dir, const fs::path& fig, const ReportSections& sec) {
  const json& st = sec.st;
  apps::CsvColumnOptions g;
  g.group_column = "source";
  const auto v = apps::read_csv_column(dir / "strengths.csv", "strength_N", g);
  const double lo = st.at("min_N").get<double>();
  const double hi = st.at("max_N").is_number()
                        ? st.at("max_N").get<double>()
                        : *std::max_element(v.values.begin(), v.values.end());
  Figure f = apps::make_figure("Aggregate bond strength h (normal, truncated)", "bond strength (N)",
                               "probability density (1/N)");
  const bool lab = st.at("source") == "lab_csv";
  std::vector<double> sample;
  for (std::size_t i = 0; i < v.values.size(); ++i)
    if (v.groups[i] == (lab ? "lab" : "drawn")) sample.push_back(v.values[i]);
  const int bins = 20;
  const double w = (hi - lo) / bins;
  Series hist = line(lab ? "lab sample" : "strengths drawn for the AA bonds", {}, {}, "#bbbbbb",
                     SeriesStyle::boxes);
  hist.box_width = w;
  std::vector<double> count(bins, 0.0);
  for (double x : sample) {
    const int k = std::clamp(static_cast<int>((x - lo) / w), 0, bins - 1);
    count[static_cast<std::size_t>(k)] += 1.0;
  }
  for (int k = 0; k < bins; ++k) {
    hist.x.push_back(lo + (k + 0.5) * w);
    hist.y.push_back(count[static_cast<std::size_t>(k)] / (static_cast<double>(sample.size()) * w));
  }
  const stats::Distribution h(stats::Family::normal,
                              {st.at("mean_N").get<double>(), st.at("sd_N").get<double>()});
  Series pdf = line(fmt::format("h: normal mean {:.1f} N, sd {:.1f} N on [{:.0f}, {:.0f}] N",
                                h.parameter("mean"), h.parameter("sd"), lo, hi),
                    {}, {}, "#2ca02c");
  for (int i = 0; i <= 200; ++i) {
    const double x = lo + (hi - lo) * i / 200.0;
    pdf.x.push_back(x);
    pdf.y.push_back(h.pdf(x));
  }
  f.series = {hist, pdf};
  apps::render_figure(f, fig / "strength");
}

// P(Fbar) against the DEM.
void figure_probability(const fs::path& dir, const fs::path& fig, const ReportSections& sec) {
  const json& ff = sec.ff;
  const json& cmp = sec.cmp;
  const std::string& primary = sec.primary;
  const fs::path a = dir / "analytic.csv";
  const auto fb = apps::read_csv_column(a, "fbar_N").values;
  Figure f = apps::make_figure("Fracture probability: DEM against analytic (seed eq. 5.8)",
                               "mean max AA contact force Fbar (N)",
                               "broken AA bonds / initial AA bonds, P(Fbar) (-)");
  f.series = {
      line("DEM: broken AA fraction", fb, apps::read_csv_column(a, "dem_broken_fraction").values,
           "#d62728", SeriesStyle::points),
      line("P, empirical force distribution, h truncated", fb,
           apps::read_csv_column(a, "P_empirical").values, "#9467bd")};
  if (cmp.contains("as_given")) {
    // Drawn first so that, when g's area is ~1 and the two coincide, the normalised one is on
    // top.
    const std::string used = ff.at("used_for_P").get<std::string>();
    f.series.push_back(line(fmt::format("P, g as fitted (as given, area {:.3f}), h truncated",
                                        ff.at(used).at("area").get<double>()),
                            fb, apps::read_csv_column(a, "P_as_given").values, "#1f77b4"));
    f.series.push_back(line("P, g normalised, h truncated", fb,
                            apps::read_csv_column(a, "P_normalized").values, "#2ca02c"));
  }
  const json& part = cmp.at(primary).at("parting_fbar_N");
  if (part.is_number()) {
    double top = 0.0;
    for (const auto& s : f.series) top = std::max(top, *std::max_element(s.y.begin(), s.y.end()));
    f.series.push_back(
        line(fmt::format("curves part ({}): Fbar = {:.1f} N", primary, part.get<double>()),
             {part.get<double>(), part.get<double>()}, {0.0, top}, "#555555"));
  }
  f.x_min = 0.0;
  f.y_min = 0.0;
  // Head room for the five-entry legend (gnuplot puts it top left/right, over the data
  // otherwise).
  double y_top = 0.0;
  for (const auto& s : f.series)
    for (double y : s.y) y_top = std::max(y_top, y);
  if (y_top > 0.0) f.y_max = 1.5 * y_top;
  apps::render_figure(f, fig / "probability");
}

// The page's heading and summary.
std::string html_summary(const ReportSections& sec) {
  const json& cmp = sec.cmp;
  const json& ff = sec.ff;
  const std::string& primary = sec.primary;
  std::string b;
  b += "<h1>mixlab verify: DEM against the analytic fracture probability</h1>\n";
  const json& ca = cmp.at(primary);
  const json& ce = cmp.at("empirical");
  const std::string source =
      primary == "as_given"
          ? "the fitted g (" + ff.at("used_for_P").get<std::string>() + ", as given)"
          : std::string("the empirical force distribution (no fit of g converged)");
  const bool low_known = ca.contains("low_force_upto_fbar_N");
  b += "<p class=\"note\"><b>Summary.</b> " +
       fmt::format(
           "DEM broken-AA fraction against P(Fbar) from {}. {}They stay within {} of each other up "
           "to "
           "Fbar = {} N (largest difference {}); {}. Largest DEM - P over the run: {} at Fbar = {} "
           "N, "
           "where the DEM breaks more bonds than independent breakage predicts (the seed's finding "
           "at "
           "high force). With the empirical force distribution instead of g: within {} up to {} N, "
           "parting at {} N.",
           source,
           low_known
               ? fmt::format("At low force (Fbar ≤ {} N) they differ by at most {} (DEM - P). ",
                             n3(ca.at("low_force_upto_fbar_N")),
                             pct(ca.at("low_force_largest_difference_signed")))
               : std::string(),
           pct(ca.at("tolerance")), n3(ca.at("agreement_upto_fbar_N")),
           pct(ca.at("largest_agreement_difference")),
           ca.at("parting_fbar_N").is_number()
               ? "the curves part at Fbar = " + n3(ca.at("parting_fbar_N")) + " N"
               : std::string("they do not part over the recorded range"),
           pct(ca.at("largest_difference_signed")), n3(ca.at("largest_difference_fbar_N")),
           pct(ce.at("largest_agreement_difference")), n3(ce.at("agreement_upto_fbar_N")),
           n3(ce.at("parting_fbar_N"))) +
       "</p>\n";
  return b;
}

std::string html_inputs(const ReportSections& sec) {
  const json& inputs = sec.inputs;
  const json& run1 = sec.run1;
  const json& run2 = sec.run2;
  const json& st = sec.st;
  const json& ff = sec.ff;
  const json& an = sec.an;
  const json& materials = sec.materials;
  std::string b;
  b += "<h2>Inputs and conventions</h2>\n";
  std::vector<std::vector<std::string>> rows;
  for (const auto& [table, values] : inputs.items()) {
    if (!values.is_object()) {
      rows.push_back({table, "", values.dump()});
      continue;
    }
    for (const auto& [k, v] : values.items())
      rows.push_back({table, k, v.is_string() ? v.get<std::string>() : v.dump()});
  }
  b += html_table({"section", "key", "value"}, rows);
  b +=
      "<ul>"
      "<li>Maximum contact force: <code>" +
      html_escape(inputs.at("analysis").at("max_force").get<std::string>()) +
      "</code> (docs/design.md: tension_or_shear = max(max(-Fn, 0), |Fs|); magnitude = max(|Fn|, "
      "|Fs|)).</li>"
      "<li>Forces for g: every initially bonded AA contact at the three load stages of the "
      "unbreakable run "
      "(all bond strengths x" +
      n3(run1.at("strength_factor")) +
      ", as the seed did), each stage divided by its "
      "own mean, pooled.</li>"
      "<li>Fbar of the DEM curve: at each record of the breakable run, the mean maximum contact "
      "force over "
      "the initially bonded AA contacts (broken ones included; separated ones count as zero).</li>"
      "<li>Breakable run: each AA bond's normal and shear strength drawn from h truncated to [min, "
      "max] "
      "(inversion, seeded); MM and AM bonds kept x" +
      n3(run2.at("MM_AM_strength_factor")) + " so that only aggregate bonds break. " +
      html_escape(st.at("applied_as").get<std::string>()) +
      ".</li>"
      "<li>Analytic P(Fbar): seed eq. 5.8, h truncated, not renormalised (its mass in range is " +
      n3(st.at("mass_in_range")) + "). " +
      (ff.at("used_for_P") == "none"
           ? std::string(
                 "Neither fit of g converged (see the g section), so P uses the empirical survival "
                 "function of the normalised forces in place of the integral of g.")
           : "g: the " + html_escape(ff.at("used_for_P").get<std::string>()) +
                 " fit, once as given (area " +
                 n3(ff.at(ff.at("used_for_P").get<std::string>()).at("area")) +
                 ") and once divided by its area (limits of P as Fbar grows: " +
                 n3(an.at("limit_as_given")) + " and " + n3(an.at("limit_normalized")) +
                 "); also with the empirical survival function of the normalised forces in place "
                 "of g.") +
      "</li>"
      "<li>Comparison on the loading branch of the DEM curve (records while Fbar rises). The "
      "curves part at "
      "the first Fbar where |DEM - P| exceeds the tolerance.</li>"
      "<li>Materials: <code>" +
      html_escape(materials.at("file").get<std::string>()) +
      "</code>, converted to the specimen's resolution (bond strengths x" +
      n3(materials.at("bond_strength_factor")) + ", stiffnesses x" +
      n3(materials.at("stiffness_factor")) + ").</li></ul>\n";
  return b;
}

std::string html_specimen(const fs::path& dir, const ReportSections& sec) {
  const json& specimen = sec.specimen;
  std::string b;
  b += "<h2>Specimen</h2>\n<div class=\"figures\"><img alt=\"specimen\" style=\"max-width:400px\" "
       "src=\"data:image/png;base64," +
       base64(read_text(dir / "specimen.png")) + "\"></div>\n";
  b += "<p>" +
       html_escape(fmt::format(
           "{} specimen, {} mm disk at {} mm pixels: {} disks, {} grains, aggregate "
           "area fraction {:.3f}. Grains coloured by id, matrix grey.",
           specimen.at("kind").get<std::string>(), n3(specimen.at("diameter_mm")),
           n3(specimen.at("pixel_mm")), specimen.at("disks").get<std::size_t>(),
           specimen.at("grains").get<int>(), specimen.at("aggregate_fraction").get<double>())) +
       "</p>\n";
  return b;
}

std::string html_runs(const fs::path& fig, const ReportSections& sec) {
  const json& run1 = sec.run1;
  const json& run2 = sec.run2;
  std::vector<std::vector<std::string>> rows;
  std::string b;
  b += "<h2>Force-displacement and load stages</h2>\n<div class=\"figures\">" +
       apps::inline_svg(fig / "force_displacement.svg") + "</div>\n";
  for (const auto& s : run1.at("stages"))
    rows.push_back(
        {s.at("stage").get<std::string>(), std::to_string(s.at("step").get<std::size_t>()),
         n3(s.at("load_N")), n3(s.at("displacement_mm")),
         std::to_string(s.at("aa_contacts").get<std::size_t>()), n3(s.at("mean_max_force_N"))});
  b += html_table(
      {"stage", "step", "load (N)", "closure (mm)", "AA contacts", "mean max force (N)"}, rows);
  b += "<p>" +
       html_escape(fmt::format(
           "Unbreakable run: peak {} N at {} mm ({}; {} steps, dt {:.3g} s, strip speed {} mm/s). "
           "Breakable run: peak {} N, stopped by {} after {} steps, final broken AA fraction {}.",
           n3(run1.at("peak_load_N")), n3(run1.at("displacement_at_peak_mm")),
           run1.at("outcome").get<std::string>(), run1.at("steps").get<std::size_t>(),
           run1.at("time_step_s").get<double>(), n3(run1.at("velocity_mm_s")),
           n3(run2.at("peak_load_N")), run2.at("stopped_by").get<std::string>(),
           run2.at("steps").get<std::size_t>(), pct(run2.at("final_broken_fraction")))) +
       "</p>\n";
  return b;
}

std::string html_force_fit(const fs::path& fig, const ReportSections& sec) {
  const json& ff = sec.ff;
  const json& inputs = sec.inputs;
  std::vector<std::vector<std::string>> rows;
  std::string b;
  b += "<h2>Internal-force PDF g</h2>\n<div class=\"figures\">" +
       apps::inline_svg(fig / "force_histogram.svg") + "</div>\n";
  std::string fit_notes;
  for (const char* m : {"nls", "mle"}) {
    const json& k = ff.at(m);
    if (k.contains("failed")) {
      rows.push_back({m, "no fit (below)", "", "", "", "", "", "", "no"});
      fit_notes += "<li>" + std::string(m) + ": " + html_escape(k.at("failed").get<std::string>()) +
                   ".</li>";
      continue;
    }
    if (k.value("a_at_bound", false))
      fit_notes +=
          "<li>" + std::string(m) + ": converged, " +
          html_escape(k.at("termination").get<std::string>()) +
          ". The constrained optimum lies on the bound a = 0, so a has no standard error; those of "
          "b, c, d are of the 3-coefficient fit.</li>";
    const auto& se = k.at("std_errors");
    auto cs = [&](const char* c, int i) {
      return se[static_cast<std::size_t>(i)].is_number()
                 ? n3(k.at(c)) + " ± " + n3(se[static_cast<std::size_t>(i)])
                 : n3(k.at(c)) + " (bound)";
    };
    rows.push_back({m, cs("a", 0), cs("b", 1), cs("c", 2), cs("d", 3), n3(k.at("r_squared")),
                    n3(k.at("area")), n3(k.at("mean")),
                    k.at("converged").get<bool>() ? "yes" : "no"});
  }
  b += html_table({"method", "a", "b", "c", "d", "R^2 (histogram)", "area", "mean", "converged"},
                  rows);
  b += "<p>g(f) = (f + a)^b exp(-c f - d) (Marketos &amp; Bolton 2007, seed eq. 5.1), a &ge; 0, b "
       "&gt; -1, "
       "c &gt; 0; coefficient ± standard error. Convention (seed ch. V): the maximum contact force "
       "<code>" +
       html_escape(
           ff.value("force_measure", inputs.at("analysis").at("max_force").get<std::string>())) +
       "</code> of " +
       html_escape(ff.value("contacts", std::string("every initially bonded AA contact"))) +
       ", n = " + std::to_string(ff.at("n").get<std::size_t>()) + ", " +
       html_escape(ff.at("normalisation").get<std::string>()) +
       ". NLS (the seed's SPSS regression) fits g to " +
       html_escape(ff.value("histogram_rule", std::string("the histogram"))) +
       "; MLE fits the normalised forces themselves. R^2 of both on the NLS histogram; area and "
       "mean of g "
       "over [0, inf) (the seed's Table 5.2 fits have area 0.05-0.21 and mean 0.69-0.86).</p>\n";
  if (!fit_notes.empty()) b += "<ul>" + fit_notes + "</ul>\n";
  return b;
}

std::string html_strength(const fs::path& fig, const ReportSections& sec) {
  const json& st = sec.st;
  std::vector<std::vector<std::string>> rows;
  std::string b;
  b += "<h2>Strength distribution h</h2>\n<div class=\"figures\">" +
       apps::inline_svg(fig / "strength.svg") + "</div>\n";
  b += "<p>" +
       html_escape(fmt::format(
           "Source: {}. Normal, mean {} N, sd {} N, on [{}, {}] N (mass {} of h in range); "
           "{} AA bonds drawn, mean {} N.",
           st.at("source").get<std::string>(), n3(st.at("mean_N")), n3(st.at("sd_N")),
           n3(st.at("min_N")), n3(st.at("max_N")), n3(st.at("mass_in_range")),
           st.at("drawn").at("n").get<std::size_t>(), n3(st.at("drawn").at("mean_N")))) +
       "</p>\n";
  if (st.contains("chi_square")) {
    const json& c = st.at("chi_square");
    rows.clear();
    for (const auto& cell : c.at("cells"))
      rows.push_back({n3(cell.at("lower")), n3(cell.at("upper")), n3(cell.at("observed")),
                      n3(cell.at("expected"))});
    b += html_table({"lower (N)", "upper (N)", "observed", "expected"}, rows);
    b += "<p>" +
         html_escape(fmt::format("Chi-square {} on {} df, p = {} ({} at alpha 0.05); KS {}, AD {}.",
                                 n3(c.at("statistic")), c.at("df").get<int>(), n3(c.at("p_value")),
                                 c.at("rejected").get<bool>() ? "rejected" : "not rejected",
                                 n3(st.at("ks")), n3(st.at("ad")))) +
         "</p>\n";
  } else {
    b += "<p>Parameters given (no lab sample, so no goodness-of-fit test).</p>\n";
  }
  return b;
}

std::string html_probability(const fs::path& fig, const ReportSections& sec) {
  const json& cmp = sec.cmp;
  std::vector<std::vector<std::string>> rows;
  std::string b;
  b += "<h2>P(Fbar) against the DEM broken-bond fraction</h2>\n<div class=\"figures\">" +
       apps::inline_svg(fig / "probability.svg") + "</div>\n";
  for (const char* conv : {"as_given", "normalized", "empirical"}) {
    if (!cmp.contains(conv)) continue;
    const json& c = cmp.at(conv);
    rows.push_back({conv,
                    c.contains("low_force_upto_fbar_N")
                        ? pct(c.at("low_force_largest_difference_signed")) + " (Fbar ≤ " +
                              n3(c.at("low_force_upto_fbar_N")) + " N)"
                        : std::string("n/a"),
                    pct(c.at("largest_agreement_difference")), n3(c.at("agreement_upto_fbar_N")),
                    n3(c.at("parting_fbar_N")), pct(c.at("largest_difference_signed")),
                    n3(c.at("largest_difference_fbar_N"))});
  }
  b += html_table(
      {"force distribution in P", "DEM - P at low force", "largest |DEM - P| before parting",
       "agreement up to Fbar (N)", "parting Fbar (N)", "largest DEM - P", "at Fbar (N)"},
      rows);
  return b;
}

std::string html_limits(const ReportSections& sec) {
  const json& limits = sec.limits;
  std::vector<std::vector<std::string>> rows;
  std::string b;
  b += "<h2>Breakage limits</h2>\n";
  for (const auto& l : limits)
    rows.push_back({pct(l.at("level")), n3(l.at("analytic_as_given_N")),
                    n3(l.at("analytic_normalized_N")), n3(l.at("analytic_empirical_N")),
                    n3(l.at("dem_N"))});
  b +=
      html_table({"fraction broken", "Fbar, analytic as given (N)", "Fbar, analytic normalised (N)",
                  "Fbar, analytic empirical (N)", "Fbar, DEM interpolated (N)"},
                 rows);
  b += "<p>Analytic: the Fbar where P reaches the level (prob breakage_limit; n/a when the level "
       "is above the "
       "limit of P). DEM: linear interpolation of the recorded curve at its first crossing.</p>\n";
  return b;
}

std::string html_provenance(const fs::path& dir, const ReportSections& sec) {
  const json& doc = sec.doc;
  const json& prov = sec.prov;
  std::vector<std::vector<std::string>> rows;
  std::string b;
  b += "<h2>Provenance</h2>\n";
  for (const auto& [k, v] : prov.items())
    rows.push_back({k, v.is_string() ? v.get<std::string>() : v.dump()});
  rows.push_back({"verification run time (s)", n3(doc.at("run_s"))});
  b += html_table({"item", "value"}, rows);
  b += "<p>Tables beside this page: load_curve.csv, forces.csv, breakage.csv, analytic.csv, "
       "strengths.csv; "
       "every number in report.json; figures in figures/ (SVG and PNG). Rebuild with <code>mixlab "
       "report " +
       html_escape(dir.string()) + "</code>.</p>\n";
  return b;
}

}  // namespace

fs::path build_report(const fs::path& dir) {
  const fs::path json_file = dir / "report.json";
  json doc;
  try {
    doc = json::parse(read_text(json_file));
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(
        fmt::format("{}: not valid JSON ({})", json_file.string(), e.what()));
  }
  const ReportSections sec{doc, json_file};
  const fs::path fig = dir / "figures";
  figure_force_displacement(dir, fig, sec);
  figure_force_histogram(fig, sec);
  figure_strength(dir, fig, sec);
  figure_probability(dir, fig, sec);

  std::string b = html_summary(sec);
  b += html_inputs(sec);
  b += html_specimen(dir, sec);
  b += html_runs(fig, sec);
  b += html_force_fit(fig, sec);
  b += html_strength(fig, sec);
  b += html_probability(fig, sec);
  b += html_limits(sec);
  b += html_provenance(dir, sec);
  const fs::path html = dir / "report.html";
  apps::write_file_atomic(html, apps::html_page("mixlab verify report", b));
  return html;
}

}  // namespace mixlab::workflows
