#include "mixlab/workflows/verify.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>

#include <fmt/core.h>

#include "appkit/csv_column.h"
#include "appkit/csv_text.h"
#include "mixlab/dem/lab/protocol.h"
#include "mixlab/dem/lab/specimen_model.h"
#include "mixlab/dem/materials.h"
#include "mixlab/dem/simulation.h"
#include "mixlab/dem/specimen/encode.h"
#include "mixlab/dem/specimen/geometry.h"
#include "mixlab/dem/specimen/gradation.h"
#include "mixlab/dem/specimen/image.h"
#include "mixlab/dem/specimen/synthetic.h"
#include "mixlab/prob/crushing.h"
#include "mixlab/prob/force_fit.h"
#include "mixlab/stats/fit_report.h"
#include "mixlab/workflows/compare.h"
#include "mixlab/workflows/report.h"

namespace mixlab::workflows {
namespace {

namespace sp = dem::specimen;
namespace lab = dem::lab;
using nlohmann::json;

constexpr auto AA = dem::ContactType::aggregate_aggregate;

// JSON has no NaN or infinity: such numbers become null.
json num(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}
json opt(const std::optional<double>& v) {
  return v ? num(*v) : json(nullptr);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Uniform on (0, 1) from the top 53 bits of one engine output (never std::*_distribution).
double uniform_open01(std::mt19937_64& engine) {
  return (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53;
}

sp::Raster build_raster(const SpecimenConfig& s, json& info) {
  if (s.kind == SpecimenConfig::Kind::synthetic) {
    const auto sieves = apps::read_csv_column(s.gradation, "sieve_mm");
    const auto passing = apps::read_csv_column(s.gradation, "percent_passing");
    std::vector<double> sieve_m;
    for (double mm : sieves.values) sieve_m.push_back(mm * 1e-3);
    const sp::Gradation gradation(sieve_m, passing.values);
    sp::SynthesisOptions so;
    so.geometry = sp::Geometry::disk100;
    so.pixel_size_m = s.pixel_m;
    so.target_area_fraction = s.area_fraction;
    so.void_fraction = s.void_fraction;
    so.touch_probability = s.touch_probability;
    std::mt19937_64 engine(s.seed);
    sp::SyntheticSpecimen synthetic = sp::synthesize_specimen(gradation, so, engine);
    info = {{"kind", "synthetic"},
            {"gradation", s.gradation.string()},
            {"target_area_fraction", s.area_fraction},
            {"achieved_area_fraction", synthetic.report.achieved_area_fraction},
            {"target_reached", synthetic.report.target_reached},
            {"target_void_fraction", s.void_fraction},
            {"achieved_void_fraction", synthetic.report.achieved_void_fraction},
            {"touch_probability", s.touch_probability},
            {"touching_pairs", synthetic.report.touching_pairs},
            {"seed", s.seed}};
    return std::move(synthetic.raster);
  }
  sp::ImageOptions io;
  io.pixel_size_m = s.pixel_m;
  io.geometry = sp::Geometry::disk100;
  io.aggregate_dark = s.aggregate_dark;
  const sp::ImageSpecimen image = sp::raster_from_image(sp::read_grey_image(s.image), io);
  info = {{"kind", "image"},
          {"image", s.image.string()},
          {"threshold", "otsu"},
          {"levels", image.levels},
          {"aggregate_dark", s.aggregate_dark}};
  return image.raster;
}

json fit_json(const prob::ForceFitResult& f) {
  const auto& k = f.pdf.coefficients();
  return {
      {"method", std::string(prob::to_string(f.method))},
      {"a", k.a},
      {"b", k.b},
      {"c", k.c},
      {"d", k.d},
      {"std_errors",
       {num(f.std_errors[0]), num(f.std_errors[1]), num(f.std_errors[2]), num(f.std_errors[3])}},
      {"r_squared", num(f.r_squared)},
      {"log_likelihood", num(f.log_likelihood)},
      {"area", num(f.pdf.area())},
      {"mean", num(f.pdf.mean())},
      {"n", f.n},
      {"converged", f.summary.converged},
      {"a_at_bound", f.summary.a_at_bound},
      {"start", f.summary.start},
      {"termination", f.summary.termination}};
}

struct BreakRecord {
  std::size_t step = 0;
  double displacement = 0.0, load = 0.0, fbar = 0.0;
  std::size_t broken = 0;
  double fraction = 0.0;
};

// The six steps of run_verification and what they hand each other. Holds pointers into itself
// (g_fit, the progress callback of lo): not copied.
struct Verification {
  const VerifyConfig& config;
  const std::function<void(const VerifyProgress&)>& progress;
  VerifyData out;
  json& doc = out.report;

  std::optional<sp::Raster> raster;
  dem::Materials mats;
  lab::SpecimenModelOptions mo;
  lab::LabOptions lo;
  apps::CsvWriter curve_csv{{"run", "step", "displacement_mm", "load_N"}};
  apps::CsvWriter forces_csv{{"stage", "max_force_N", "normalised", "fn_N", "fs_N", "x_mm", "y_mm",
                              "nx", "ny", "same_grain"}};
  apps::CsvWriter strengths_csv{{"source", "strength_N"}};
  apps::CsvWriter breakage_csv{
      {"step", "displacement_mm", "load_N", "fbar_N", "broken_AA", "broken_fraction"}};
  std::optional<apps::CsvWriter> analytic_csv;

  // step 1: the AA contact forces at the load stages of the unbreakable run
  std::vector<double> forces;
  std::vector<std::string> labels;
  std::vector<std::vector<std::string>> force_details;  // fn, fs, contact point, normal, same grain
  // step 2
  std::vector<double> normalised;
  std::optional<prob::ForceFitResult> fits[2];
  const prob::ForceFitResult* g_fit = nullptr;
  // step 3
  std::optional<stats::Distribution> h;
  double h_min = 0.0, h_max = 0.0;
  json strength;
  std::optional<prob::StrengthModel> strength_model;
  // step 4
  std::vector<BreakRecord> records;
  // steps 5 and 6
  std::vector<double> fb, dem_frac, sorted_f;
  double phi_hi = 0.0;
  std::optional<prob::CrushingProbability> p_given, p_norm;
  std::vector<double> a_given, a_norm, a_emp;

  Verification(const VerifyConfig& c, const std::function<void(const VerifyProgress&)>& p)
      : config(c), progress(p) {}
  Verification(const Verification&) = delete;
  Verification& operator=(const Verification&) = delete;

  void report(const VerifyProgress& p) const {
    if (progress) progress(p);
  }
  void specimen();
  void materials();
  void unbreakable_run();
  void collect_stage_forces(const lab::LabResult& r1);
  void fit_forces();
  json fit_context(const prob::ForceFitOptions& fo, const prob::DensityHistogram& histogram,
                   double hist_upper, std::size_t binned) const;
  void strength_distribution();
  void lab_strength(double h_factor);
  void breakable_run();
  void draw_strengths(dem::Model& breakable);
  void analytic();
  double p_empirical(double fbar) const;
  json comparison_json(const std::vector<double>& a) const;
  void compare();
};

// ---- 1. specimen, materials, unbreakable IDT ---------------------------------------------
void Verification::specimen() {
  report({"specimen"});
  json specimen_info;
  raster.emplace(build_raster(config.specimen, specimen_info));
  const sp::PhaseCounts counts = sp::count_phases(*raster);
  specimen_info["pixel_mm"] = raster->pixel_size_m() * 1e3;
  specimen_info["geometry"] = "disk100";
  specimen_info["diameter_mm"] = sp::geometry_size_m(sp::Geometry::disk100) * 1e3;
  specimen_info["grains"] = raster->grain_count();
  specimen_info["aggregate_fraction"] = counts.aggregate_fraction();
  specimen_info["disks"] = counts.aggregate + counts.matrix;
  const int scale = std::clamp(static_cast<int>(std::lround(400.0 / raster->width())), 1, 16);
  out.specimen_png = sp::encode_grain_picture_png(*raster, scale);
  doc["specimen"] = specimen_info;
}

void Verification::materials() {
  const dem::Materials raw = dem::load_materials(config.materials);
  lab::ResolutionConversion conv;
  mats = lab::at_resolution(raw, raster->pixel_size_m(), config.thickness_m, &conv);
  doc["materials"] = {{"file", config.materials.string()},
                      {"thickness_mm", config.thickness_m * 1e3},
                      {"calibrated", conv.calibrated},
                      {"bond_strength_factor", conv.strength_factor},
                      {"stiffness_factor", conv.stiffness_factor},
                      {"rule",
                       "materials strengths x (d/d0)(t/t0), stiffnesses x (t/t0) "
                       "(lab/specimen_model.h)"}};
}

void Verification::unbreakable_run() {
  const double size_m = sp::geometry_size_m(sp::Geometry::disk100);
  mo.thickness_m = config.thickness_m;
  mo.strength_scale = config.loading.unbreakable_factor;
  dem::Model unbreakable = lab::specimen_model(*raster, mats, mo);
  lab::add_loading_walls(unbreakable, lab::LabTest::idt, mats);

  lo.velocity = config.loading.velocity_m_s;
  lo.stop_fraction = config.loading.stop_fraction;
  lo.record_every = config.loading.record_every;
  lo.max_steps = config.loading.max_steps;
  lo.threads = config.loading.threads;
  lo.max_force_definition = config.analysis.max_force;
  lo.progress = [this](const lab::Progress& p) {
    VerifyProgress v{p.rerun ? "stages" : "unbreakable"};
    v.step = p.step, v.load_n = p.load, v.peak_n = p.peak, v.displacement_m = p.displacement;
    report(v);
  };
  const lab::LabResult r1 = lab::run_lab_test(unbreakable, lab::LabTest::idt, size_m, size_m, lo);

  for (const auto& p : r1.curve)
    curve_csv.cells("unbreakable", p.step, apps::csv_number(p.displacement * 1e3, 9),
                    apps::csv_number(p.load, 9));
  collect_stage_forces(r1);
  if (forces.size() < 10)
    throw std::runtime_error(fmt::format(
        "verify: only {} AA contact forces at the load stages (the specimen has too few aggregate "
        "contacts, or the unbreakable run reached no stage)",
        forces.size()));
}

// The forces of the initially bonded AA contacts at each stage of r1, and doc's unbreakable_run.
void Verification::collect_stage_forces(const lab::LabResult& r1) {
  json stages = json::array();
  for (const auto& s : r1.stages) {
    double sum = 0.0;
    std::size_t n = 0;
    for (const auto& c : s.snapshot.contacts)
      if (!c.wall && c.type == AA && c.initially_bonded) {
        forces.push_back(c.max_force);
        labels.emplace_back(lab::to_string(s.stage));
        const bool same_grain = s.snapshot.disks[c.i].grain == s.snapshot.disks[c.j].grain;
        force_details.push_back({apps::csv_number(c.fn, 9), apps::csv_number(c.fs, 9),
                                 apps::csv_number(c.point.x * 1e3, 6),
                                 apps::csv_number(c.point.y * 1e3, 6),
                                 apps::csv_number(c.normal.x, 6), apps::csv_number(c.normal.y, 6),
                                 same_grain ? "1" : "0"});
        sum += c.max_force;
        ++n;
      }
    stages.push_back({{"stage", std::string(lab::to_string(s.stage))},
                      {"step", s.step},
                      {"load_N", s.load},
                      {"displacement_mm", s.displacement * 1e3},
                      {"aa_contacts", n},
                      {"mean_max_force_N", n ? sum / static_cast<double>(n) : 0.0}});
  }
  doc["unbreakable_run"] = {{"strength_factor", config.loading.unbreakable_factor},
                            {"disks", r1.disks},
                            {"bonds", r1.bonds},
                            {"time_step_s", r1.time_step},
                            {"velocity_mm_s", r1.velocity * 1e3},
                            {"steps", r1.steps},
                            {"outcome", std::string(lab::to_string(r1.outcome))},
                            {"peak_load_N", r1.peak_load},
                            {"displacement_at_peak_mm", r1.displacement_at_peak * 1e3},
                            {"tensile_strength_kPa", r1.strength * 1e-3},
                            {"stages", stages},
                            {"run_s", r1.run_seconds + r1.rerun_seconds}};
}

// ---- 2. g by NLS and MLE ----------------------------------------------------------------
void Verification::fit_forces() {
  report({"fit"});
  normalised = prob::normalize_by_stage_mean(forces, labels);
  for (std::size_t i = 0; i < forces.size(); ++i) {
    std::vector<std::string> row{labels[i], apps::csv_number(forces[i], 9),
                                 apps::csv_number(normalised[i], 9)};
    row.insert(row.end(), force_details[i].begin(), force_details[i].end());
    forces_csv.row(row);
  }
  prob::ForceFitOptions fo;
  fo.bins = config.analysis.force_bins;
  fo.fit_quantile = config.analysis.force_fit_quantile;
  fo.max_iterations = 5000;
  // A method that fails (e.g. Levenberg-Marquardt without convergence) is reported, not fatal,
  // as long as the other one succeeds; the analytic curve uses NLS when it converged, else MLE.
  // The histogram the NLS regresses on (and the report plots): equal-width bins on [0, the
  // force_fit_quantile quantile], density = count / (all n * width) (prob/force_fit.h).
  const double hist_upper = fo.fit_quantile < 1.0
                                ? prob::force_quantile(normalised, fo.fit_quantile)
                                : *std::max_element(normalised.begin(), normalised.end());
  const auto binned = static_cast<std::size_t>(std::count_if(
      normalised.begin(), normalised.end(), [&](double x) { return x <= hist_upper; }));
  const prob::DensityHistogram histogram = prob::density_histogram(
      normalised, fo.bins ? fo.bins : prob::default_force_bins(binned), hist_upper);
  json fit_doc = fit_context(fo, histogram, hist_upper, binned);
  const prob::ForceFitMethod methods[2] = {prob::ForceFitMethod::nls, prob::ForceFitMethod::mle};
  for (int m = 0; m < 2; ++m) {
    fo.method = methods[m];
    const std::string name(prob::to_string(methods[m]));
    try {
      fits[m] = prob::fit_force_pdf(normalised, fo);
      fit_doc[name] = fit_json(*fits[m]);
    } catch (const std::exception& e) {
      // prob throws InputError when an iterate leaves the parameter domain (b -> -1): for us a
      // failed fit of this method, not bad user input.
      fit_doc[name] = {{"method", name}, {"failed", e.what()}};
    }
  }
  g_fit = fits[0] ? &*fits[0] : fits[1] ? &*fits[1] : nullptr;
  fit_doc["histogram"] = {
      {"centre", histogram.centre}, {"density", histogram.density}, {"width", histogram.width}};
  fit_doc["used_for_P"] = g_fit ? std::string(prob::to_string(g_fit->method)) : std::string("none");
  doc["force_fit"] = fit_doc;
}

// What force_fit's fits were made on.
json Verification::fit_context(const prob::ForceFitOptions& fo,
                               const prob::DensityHistogram& histogram, double hist_upper,
                               std::size_t binned) const {
  return {{"n", normalised.size()},
          {"normalisation", "each stage's forces / that stage's mean, then pooled"},
          {"force_measure", std::string(dem::to_string(config.analysis.max_force))},
          {"contacts",
           "every initially bonded aggregate-aggregate contact at Case I, II, III "
           "of the unbreakable run"},
          {"histogram_rule",
           fmt::format("{} equal-width bins on [0, {:.4g}] (the {} quantile); density = count / "
                       "(n width) with all n, so the {} forces above are outside the bins",
                       histogram.centre.size(), hist_upper, fo.fit_quantile,
                       normalised.size() - binned)},
          {"histogram_upper", hist_upper},
          {"forces_above_histogram", normalised.size() - binned}};
}

// ---- 3. h ----------------------------------------------------------------------------------
void Verification::strength_distribution() {
  // h is in the seed's units (N); particle_load_N converts it like the bonds (config.h).
  const double aa_bond = mats.contacts[AA].bond_normal;
  const double h_factor =
      config.strength.particle_load_n ? aa_bond / *config.strength.particle_load_n : 1.0;
  if (config.strength.particle_load_n && !(aa_bond > 0.0))
    throw std::runtime_error(fmt::format("verify: [strength] particle_load_N needs AA bonds in {}",
                                         config.materials.string()));
  if (config.strength.lab_csv) {
    lab_strength(h_factor);
  } else {
    h = stats::Distribution(stats::Family::normal,
                            {config.strength.mean_n * h_factor, config.strength.sd_n * h_factor});
    h_min = config.strength.min_n.value_or(0.0) * h_factor;
    h_max = config.strength.max_n ? *config.strength.max_n * h_factor : INFINITY;
    strength = {{"source", "parameters (seed Table 5.5)"}};
  }
  strength_model.emplace(*h, h_min, h_max);
  strength["family"] = "normal";
  strength["mean_N"] = h->parameter("mean");
  strength["sd_N"] = h->parameter("sd");
  strength["min_N"] = h_min;
  strength["max_N"] = num(h_max);
  strength["mass_in_range"] = strength_model->mass();
  strength["seed"] = config.strength.seed;
  strength["conversion_factor"] = h_factor;
  strength["applied_as"] =
      config.strength.particle_load_n
          ? fmt::format(
                "the given strengths x {:.6g} = the materials' AA normal bond {:.6g} N / the "
                "crushing load {:.6g} N it stands for (the rule that made the bonds, "
                "docs/mixture-model.md), per AA bond (normal = shear strength), drawn from h "
                "truncated to [min, max] by inversion",
                h_factor, aa_bond, *config.strength.particle_load_n)
          : std::string(
                "forces (N) as given, per AA bond (normal = shear strength), drawn from h "
                "truncated to [min, max] by inversion; no resolution conversion");
}

// h fitted (normal) to the lab sample of [strength] lab_csv, x h_factor.
void Verification::lab_strength(double h_factor) {
  auto data = apps::read_csv_column(*config.strength.lab_csv, config.strength.column);
  for (double& v : data.values) v *= h_factor;
  stats::FitReportOptions fr;
  fr.families = {stats::Family::normal};
  const stats::FitReport fit = stats::fit_report(data.values, fr);
  if (fit.fits.empty())
    throw std::runtime_error("verify: the normal fit of the strength sample failed");
  const auto& f = fit.fits[0];
  h = f.fit.distribution;
  const auto [lo_it, hi_it] = std::minmax_element(data.values.begin(), data.values.end());
  h_min = config.strength.min_n ? *config.strength.min_n * h_factor : std::max(0.0, *lo_it);
  h_max = config.strength.max_n ? *config.strength.max_n * h_factor : *hi_it;
  json cells = json::array();
  for (const auto& c : f.chi_square.cells)
    cells.push_back({{"lower", num(c.lower)},
                     {"upper", num(c.upper)},
                     {"observed", c.observed},
                     {"expected", c.expected}});
  strength = {{"source", "lab_csv"},
              {"file", config.strength.lab_csv->string()},
              {"column", config.strength.column},
              {"n", data.values.size()},
              {"std_errors", {num(f.fit.std_errors[0]), num(f.fit.std_errors[1])}},
              {"log_likelihood", num(f.fit.log_likelihood)},
              {"chi_square",
               {{"statistic", num(f.chi_square.statistic)},
                {"df", f.chi_square.df},
                {"p_value", num(f.chi_square.p_value)},
                {"critical_value", num(f.chi_square.critical_value)},
                {"rejected", f.chi_square.rejected},
                {"cells", cells}}},
              {"ks", num(f.edf.ks)},
              {"ad", num(f.edf.ad)}};
  const char* source = h_factor == 1.0 ? "lab" : "lab_converted";  // x h_factor above
  for (double v : data.values) strengths_csv.cells(source, apps::csv_number(v, 9));
}

// ---- 4. breakable run ----------------------------------------------------------------------
// Every AA bond's strength drawn from h truncated to [h_min, h_max], by inversion.
void Verification::draw_strengths(dem::Model& breakable) {
  std::mt19937_64 engine(config.strength.seed);
  const double lo_cdf = h->cdf(h_min);
  const double hi_cdf = std::isfinite(h_max) ? h->cdf(h_max) : 1.0;
  std::vector<double> drawn;
  for (auto& b : breakable.bonds) {
    if (breakable.type_of(b.i, b.j) != AA) continue;
    const double u = uniform_open01(engine);
    // A zero strength would make a bond that can never hold; 1 mN is far below any load here.
    const double phi =
        std::clamp(h->quantile(lo_cdf + u * (hi_cdf - lo_cdf)), std::max(h_min, 1e-3), h_max);
    b.n_strength = phi;
    b.s_strength = phi;
    drawn.push_back(phi);
  }
  for (double v : drawn) strengths_csv.cells("drawn", apps::csv_number(v, 9));
  double drawn_mean = 0.0;
  for (double v : drawn) drawn_mean += v;
  if (!drawn.empty()) drawn_mean /= static_cast<double>(drawn.size());
  strength["drawn"] = {{"n", drawn.size()}, {"mean_N", drawn_mean}};
}

void Verification::breakable_run() {
  dem::Model breakable = lab::specimen_model(*raster, mats, mo);
  draw_strengths(breakable);
  doc["strength"] = strength;
  lab::add_loading_walls(breakable, lab::LabTest::idt, mats);

  const auto t_break = std::chrono::steady_clock::now();
  dem::SimulationOptions so;
  so.damping = lo.damping;
  so.safety = lo.safety;
  so.threads = config.loading.threads;
  so.density_scaling = true;
  so.time_step = lab::median_critical_time_step(breakable, lo.safety);
  dem::Simulation sim(std::move(breakable), so);
  sim.set_wall_velocity(0, {0.0, 0.0});
  sim.set_wall_velocity(1, {0.0, -config.loading.velocity_m_s});
  const std::size_t initial_aa = sim.initial_bonds()[static_cast<std::size_t>(AA)];
  if (initial_aa == 0) throw std::runtime_error("verify: the specimen has no AA bond");
  auto record = [&]() {
    const dem::Snapshot snap = sim.snapshot(config.analysis.max_force);
    BreakRecord r;
    r.step = sim.step_count();
    const auto b = sim.wall_load(0), t = sim.wall_load(1);
    r.displacement = -(t.displacement.y - b.displacement.y);
    r.load = 0.5 * (t.force.y - b.force.y);
    double sum = 0.0;
    for (const auto& c : snap.contacts)
      if (!c.wall && c.type == AA && c.initially_bonded) sum += c.max_force;
    // Contacts that broke and separated are not in the snapshot: they carry no force.
    r.fbar = sum / static_cast<double>(initial_aa);
    r.broken = initial_aa - sim.intact_bonds()[static_cast<std::size_t>(AA)];
    r.fraction = static_cast<double>(r.broken) / static_cast<double>(initial_aa);
    records.push_back(r);
    return r;
  };
  record();
  double peak = 0.0;
  std::size_t below = 0;
  std::string stop_reason = "max_steps";
  const std::size_t every = config.loading.snapshot_every;
  while (sim.step_count() < config.loading.max_steps) {
    sim.step(std::min(every, config.loading.max_steps - sim.step_count()));
    const BreakRecord r = record();
    curve_csv.cells("breakable", r.step, apps::csv_number(r.displacement * 1e3, 9),
                    apps::csv_number(r.load, 9));
    peak = std::max(peak, r.load);
    VerifyProgress v{"breakable"};
    v.step = r.step, v.load_n = r.load, v.peak_n = peak, v.broken_fraction = r.fraction;
    v.displacement_m = r.displacement;
    report(v);
    below = (r.broken > 0 && r.load < config.loading.stop_fraction * peak) ? below + 1 : 0;
    if (below >= 5) {
      stop_reason = "post_peak_drop";
      break;
    }
    if (r.displacement >= config.loading.max_displacement_m) {
      stop_reason = "max_displacement";
      break;
    }
  }
  for (const auto& r : records)
    breakage_csv.cells(r.step, apps::csv_number(r.displacement * 1e3, 9),
                       apps::csv_number(r.load, 9), apps::csv_number(r.fbar, 9), r.broken,
                       apps::csv_number(r.fraction, 9));
  doc["breakable_run"] = {{"initial_AA_bonds", initial_aa},
                          {"MM_AM_strength_factor", config.loading.unbreakable_factor},
                          {"records", records.size()},
                          {"snapshot_every", every},
                          {"steps", sim.step_count()},
                          {"stopped_by", stop_reason},
                          {"peak_load_N", peak},
                          {"final_broken_fraction", records.back().fraction},
                          {"run_s", seconds_since(t_break)}};
}

// ---- 5. analytic P on the DEM's loading branch ----------------------------------------------
// The empirical curve: eq. 5.8 with T replaced by the survival function of the pooled
// normalised forces, S(x) = #{f_k > x} / n, by the trapezoid rule over phi (2,001 points on
// [min, max]; h is smooth there). It needs no parametric g, so it exists even when neither fit
// of g converges (g's shape cannot follow every force network, e.g. a decreasing PDF with a heavy
// tail), and it separates "g does not fit" from "the independence assumption fails".
double Verification::p_empirical(double fbar) const {
  const int m = 2000;
  const double w = (phi_hi - h_min) / m;
  double sum = 0.0;
  for (int k = 0; k <= m; ++k) {
    const double phi = h_min + w * k;
    const auto above =
        sorted_f.end() - std::upper_bound(sorted_f.begin(), sorted_f.end(), phi / fbar);
    const double surv = static_cast<double>(above) / static_cast<double>(sorted_f.size());
    sum += (k == 0 || k == m ? 0.5 : 1.0) * h->pdf(phi) * surv;
  }
  return sum * w;
}

void Verification::analytic() {
  report({"analytic"});
  for (const auto& r : records)
    if (r.fbar > 0.0 && (fb.empty() || r.fbar > fb.back())) {
      fb.push_back(r.fbar);
      dem_frac.push_back(r.fraction);
    }
  if (fb.size() < 2)
    throw std::runtime_error("verify: the breakable run recorded fewer than 2 rising Fbar values");
  sorted_f = normalised;
  std::sort(sorted_f.begin(), sorted_f.end());
  phi_hi = std::isfinite(h_max) ? h_max : h->quantile(1.0 - 1e-12);
  if (g_fit) {
    prob::CrushingModel cm{g_fit->pdf, *strength_model, prob::ForcePdfConvention::as_given,
                           prob::StrengthConvention::truncated};
    p_given.emplace(cm);
    cm.force_convention = prob::ForcePdfConvention::normalized;
    p_norm.emplace(cm);
  }
  std::vector<std::string> header{"fbar_N", "dem_broken_fraction", "P_empirical"};
  if (g_fit) header.insert(header.end(), {"P_as_given", "P_normalized"});
  analytic_csv.emplace(header);
  for (std::size_t i = 0; i < fb.size(); ++i) {
    a_emp.push_back(p_empirical(fb[i]));
    std::vector<std::string> row{apps::csv_number(fb[i], 9), apps::csv_number(dem_frac[i], 9),
                                 apps::csv_number(a_emp[i], 9)};
    if (g_fit) {
      a_given.push_back(p_given->probability(fb[i]).probability);
      a_norm.push_back(p_norm->probability(fb[i]).probability);
      row.insert(row.end(), {apps::csv_number(a_given[i], 9), apps::csv_number(a_norm[i], 9)});
    }
    analytic_csv->row(row);
  }
  doc["analytic"] = {
      {"force_pdf", g_fit ? std::string(prob::to_string(g_fit->method)) + " fit of step 2"
                          : std::string("none (both fits failed)")},
      {"strength_convention", "truncated"},
      {"empirical", "eq. 5.8 with the empirical survival function of the normalised forces"},
      {"limit_as_given", p_given ? num(p_given->limit()) : json(nullptr)},
      {"limit_normalized", p_norm ? num(p_norm->limit()) : json(nullptr)},
      {"points", fb.size()}};
}

// ---- 6. comparison ----------------------------------------------------------------------
json Verification::comparison_json(const std::vector<double>& a) const {
  const CurveComparison c = compare_curves(fb, dem_frac, a, config.analysis.parting_tolerance);
  // "Low force": up to half the parting force (half the recorded range when they never part),
  // where the seed found the curves to agree; the largest signed DEM - P there.
  const double low_upto = 0.5 * c.parting_fbar.value_or(fb.back());
  double low = 0.0;
  for (std::size_t i = 0; i < fb.size() && fb[i] <= low_upto; ++i)
    if (std::fabs(dem_frac[i] - a[i]) > std::fabs(low)) low = dem_frac[i] - a[i];
  return json{{"tolerance", c.tolerance},
              {"low_force_upto_fbar_N", low_upto},
              {"low_force_largest_difference_signed", low},
              {"largest_agreement_difference", c.largest_agreement_difference},
              {"largest_agreement_signed", c.largest_agreement_signed},
              {"agreement_upto_fbar_N", opt(c.agreement_upto_fbar)},
              {"parting_fbar_N", opt(c.parting_fbar)},
              {"largest_difference", c.largest_difference},
              {"largest_difference_signed", c.largest_difference_signed},
              {"largest_difference_fbar_N", c.largest_difference_fbar}};
}

void Verification::compare() {
  json comparison = {{"empirical", comparison_json(a_emp)},
                     {"fbar_range_N", {fb.front(), fb.back()}},
                     {"difference", "DEM broken fraction - P"}};
  if (g_fit) {
    comparison["as_given"] = comparison_json(a_given);
    comparison["normalized"] = comparison_json(a_norm);
  }
  doc["comparison"] = comparison;
  // The empirical P's limit on a fine log grid (P rises with Fbar), 10x beyond the DEM range.
  std::vector<double> grid, p_grid;
  for (int k = 0; k <= 400; ++k) {
    grid.push_back(fb.front() * std::pow(10.0 * fb.back() / fb.front(), k / 400.0));
    p_grid.push_back(p_empirical(grid.back()));
  }
  json limits = json::array();
  for (double q : config.analysis.breakage_levels)
    limits.push_back(
        {{"level", q},
         {"analytic_as_given_N", p_given ? opt(p_given->breakage_limit(q).fbar) : json(nullptr)},
         {"analytic_normalized_N", p_norm ? opt(p_norm->breakage_limit(q).fbar) : json(nullptr)},
         {"analytic_empirical_N", opt(first_crossing(grid, p_grid, q))},
         {"dem_N", opt(first_crossing(fb, dem_frac, q))}});
  doc["breakage_limits"] = limits;
}

}  // namespace

VerifyData run_verification(const VerifyConfig& config,
                            const std::function<void(const VerifyProgress&)>& progress) {
  const auto t_start = std::chrono::steady_clock::now();
  Verification v(config, progress);
  v.doc["schema"] = "mixlab-verify/1";
  v.doc["inputs"] = config_json(config);
  v.specimen();
  v.materials();
  v.unbreakable_run();
  v.fit_forces();
  v.strength_distribution();
  v.breakable_run();
  v.analytic();
  v.compare();
  v.doc["run_s"] = seconds_since(t_start);

  VerifyData& out = v.out;
  out.load_curve_csv = v.curve_csv.text();
  out.forces_csv = v.forces_csv.text();
  out.breakage_csv = v.breakage_csv.text();
  out.analytic_csv = v.analytic_csv->text();
  out.strengths_csv = v.strengths_csv.text();
  return std::move(out);
}

}  // namespace mixlab::workflows
