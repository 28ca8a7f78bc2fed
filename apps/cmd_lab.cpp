// mixlab lab ucs|brazilian|idt: the virtual lab tests of seed chapter III on a specimen.
//
//   mixlab lab idt --specimen
//   synthetic:gradation=data/gradations/superpave-c.csv,pixel_mm=0.5,seed=7
//                  --materials data/materials/presets/mixture-hard_limestone.toml
//   mixlab lab brazilian --specimen uniform:pixel_mm=1,phase=aggregate --materials rock.toml
//   mixlab lab ucs --specimen lattice:nx=50,ny=50,pixel_mm=1 --materials
//   data/materials/lattice.toml mixlab lab idt ... --rate-study 200,100,50,25 mixlab lab brazilian
//   ... --hold-check 0.95 --hold-steps 50000
//
// Everything goes into --out DIR, atomically: force_displacement.csv, force_displacement.svg/png,
// stage_<case>.vtp and contacts_<case>.csv (the three load stages), final.vtp, result.json,
// run.json; with --rate-study rate_study.csv and rate_study.svg/png; with --hold-check F hold.csv
// (the held platen's records). See docs/lab.md.
//
// Checkpoints (docs/reliability.md "Checkpoint and resume"): --checkpoint-every N and/or
// --checkpoint-seconds S write --out DIR/checkpoint-<step>.bin during the loading run (the last two
// are kept); the same command plus --resume DIR continues the newest accepted one, with outputs the
// same bytes as an uninterrupted run's (but the wall times). SIGINT/SIGTERM during a checkpointed
// run stop it after a final checkpoint (exit 1, no results written).
#include "cmd_lab_shared.h"
#include "gradation_input.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "appkit/atomic_file.h"
#include "appkit/csv_column.h"
#include "appkit/csv_text.h"
#include "appkit/key_values.h"
#include "appkit/lattice_spec.h"
#include "appkit/limits.h"
#include "appkit/loading_options.h"
#include "appkit/number_list.h"
#include "appkit/number_text.h"
#include "appkit/output_folder.h"
#include "appkit/plot.h"
#include "appkit/presets.h"
#include "appkit/run_info.h"
#include "appkit/stop_signals.h"
#include "commands.h"
#include "documents.h"
#include "mixlab/dem/checkpoint.h"
#include "mixlab/dem/lab/protocol.h"
#include "mixlab/dem/lab/specimen_model.h"
#include "mixlab/dem/output.h"
#include "mixlab/dem/specimen/gradation.h"
#include "mixlab/dem/specimen/image.h"
#include "mixlab/dem/specimen/synthetic.h"

namespace mixlab::apps {

namespace sp = mixlab::dem::specimen;
namespace lab = mixlab::dem::lab;
using nlohmann::json;

sp::Geometry geometry_of(lab::LabTest test) {
  switch (test) {
    case lab::LabTest::ucs:
      return sp::Geometry::rect50;
    case lab::LabTest::brazilian:
      return sp::Geometry::disk50;
    case lab::LabTest::idt:
      return sp::Geometry::disk100;
  }
  return sp::Geometry::disk100;
}

void check_specimen_fits(const std::string& what, sp::Geometry geometry, double pixel_m, bool dem) {
  const double n = std::round(sp::geometry_size_m(geometry) / pixel_m);
  const bool disk = geometry == sp::Geometry::disk100 || geometry == sp::Geometry::disk50;
  check_specimen_size(what, estimate_specimen(n, n, disk ? M_PI / 4.0 : 1.0, dem));
}

namespace {

// The KEY=VALUE cells of a --specimen text after its kind ("synthetic:gradation=...,pixel_mm=2"),
// each key one its kind reads; image:FILE may give the file as its one cell without '='.
KeyValues specimen_keys(const std::string& text, const std::string& kind, std::string* positional) {
  const std::map<std::string, std::vector<std::string>> keys{
      {"uniform", {"pixel_mm", "phase"}},
      {"synthetic",
       {"gradation", "pixel_mm", "seed", "area_fraction", "cutoff_mm", "void_fraction", "touch",
        "void_cluster_mm", "void_placement"}},
      {"image", {"file", "pixel_mm", "labels"}}};
  const std::size_t colon = text.find(':');
  const std::string rest = colon == std::string::npos ? std::string() : text.substr(colon + 1);
  return parse_key_values("--specimen " + kind, rest, keys.at(kind),
                          kind == "image" ? positional : nullptr);
}

// pixel_mm, in m; > 0.
double specimen_pixel(const KeyValues& kv, const std::string& kind) {
  const double mm = kv.number("pixel_mm");
  if (!(mm > 0.0))
    throw std::invalid_argument(
        fmt::format("--specimen {}: pixel_mm is {}, but must be > 0", kind, mm));
  return mm * 1e-3;
}

std::string specimen_phase(const KeyValues& kv, const std::string& kind) {
  const std::string phase = kv.text_or("phase", "matrix");
  if (phase != "matrix" && phase != "aggregate")
    throw std::invalid_argument(
        fmt::format("--specimen {}: phase is '{}', but must be matrix or aggregate", kind, phase));
  return phase;
}

// nx x ny disks of one phase (appkit/lattice_spec.h, the same text as `mixlab dem ucs`).
void lattice_specimen(const std::string& text, lab::LabTest test, LabSpecimen& s) {
  const dem::LatticeSpec spec = parse_lattice_spec("--specimen", text);
  if (test != lab::LabTest::ucs)
    throw std::invalid_argument("--specimen: a lattice specimen is a rectangle, for lab ucs only");
  const auto nx = static_cast<double>(spec.nx), ny = static_cast<double>(spec.ny);
  const double p = spec.spacing;
  const bool aggregate = spec.phase == dem::Phase::aggregate;
  s.raster = lab::uniform_raster(static_cast<int>(spec.nx), static_cast<int>(spec.ny), p,
                                 aggregate ? sp::Phase::aggregate : sp::Phase::matrix);
  s.size_m = ny * p;
  s.width_m = nx * p;
  s.description = {{"kind", "lattice"},
                   {"nx", nx},
                   {"ny", ny},
                   {"pixel_mm", p * 1e3},
                   {"phase", aggregate ? "aggregate" : "matrix"}};
}

void uniform_specimen(const KeyValues& kv, sp::Geometry geometry, LabSpecimen& s) {
  const double p = specimen_pixel(kv, "uniform");
  const std::string phase = specimen_phase(kv, "uniform");
  const int n = sp::geometry_box_pixels(geometry, p);
  const auto mask = sp::geometry_mask(geometry, n, n);
  std::vector<sp::Phase> phases(mask.size());
  for (std::size_t k = 0; k < mask.size(); ++k)
    phases[k] = !mask[k] ? sp::Phase::outside
                         : (phase == "aggregate" ? sp::Phase::aggregate : sp::Phase::matrix);
  s.raster = sp::Raster(n, n, p, std::move(phases));
  s.description = {{"kind", "uniform"},
                   {"pixel_mm", p * 1e3},
                   {"phase", phase},
                   {"geometry", sp::to_string(geometry)}};
}

void synthetic_specimen(const std::string& text, const KeyValues& kv, sp::Geometry geometry,
                        LabSpecimen& s) {
  const std::string file = kv.text("gradation");
  sp::SynthesisOptions o;
  o.geometry = geometry;
  o.pixel_size_m = specimen_pixel(kv, "synthetic");
  const double seed = kv.number_or("seed", 1.0);
  o.target_area_fraction = kv.number_or("area_fraction", 0.45);
  o.cutoff_m = 1e-3 * kv.number_or("cutoff_mm", 2.36);
  o.void_fraction = kv.number_or("void_fraction", 0.0);
  o.touch_probability = kv.number_or("touch", 0.0);
  o.void_cluster_diameter_m = 1e-3 * kv.number_or("void_cluster_mm", 3.0);
  const std::string placement = kv.text_or("void_placement", "interstitial");
  if (placement != "interstitial" && placement != "clustered")
    throw std::invalid_argument(fmt::format(
        "--specimen synthetic: void_placement is '{}', but must be interstitial or clustered",
        placement));
  o.void_placement =
      placement == "clustered" ? sp::VoidPlacement::clustered : sp::VoidPlacement::interstitial;
  const sp::Gradation g = read_gradation(file);
  std::mt19937_64 engine(static_cast<std::uint64_t>(seed));
  try {
    sp::SyntheticSpecimen syn = sp::synthesize_specimen(g, o, engine);
    s.raster = std::move(syn.raster);
    s.description = {{"kind", "synthetic"},
                     {"gradation", file},
                     {"pixel_mm", o.pixel_size_m * 1e3},
                     {"seed", seed},
                     {"target_area_fraction", o.target_area_fraction},
                     {"achieved_area_fraction", syn.report.achieved_area_fraction},
                     {"grains", syn.report.grains},
                     {"geometry", sp::to_string(geometry)},
                     {"touch_probability", o.touch_probability},
                     {"touching_pairs", syn.report.touching_pairs},
                     {"contacts_per_grain", syn.report.contacts_per_grain},
                     {"contact_length_mm", syn.report.contact_length_m * 1e3},
                     {"target_void_fraction", o.void_fraction},
                     {"achieved_void_fraction", syn.report.achieved_void_fraction},
                     {"void_placement", placement},
                     {"void_cluster_mm", o.void_cluster_diameter_m * 1e3}};
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("--specimen {}: {}", text, e.what()));
  }
}

// image:FILE,pixel_mm=P or image:file=FILE,pixel_mm=P; `positional` is FILE of the first form.
void image_specimen(const std::string& text, const KeyValues& kv, const std::string& positional,
                    sp::Geometry geometry, LabSpecimen& s) {
  const std::string file = positional.empty() ? kv.text("file") : positional;
  sp::ImageOptions o;
  o.pixel_size_m = specimen_pixel(kv, "image");
  o.geometry = geometry;
  const std::string labels_file = kv.text_or("labels", "");
  const sp::GreyImage image = sp::read_grey_image(file);
  std::optional<sp::GreyImage> labels;
  if (!labels_file.empty()) labels = sp::read_grey_image(labels_file);
  try {
    s.raster = sp::raster_from_image(image, o, labels ? &*labels : nullptr).raster;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("--specimen {}: {}", text, e.what()));
  }
  s.description = {{"kind", "image"},
                   {"image", file},
                   {"pixel_mm", o.pixel_size_m * 1e3},
                   {"threshold", "otsu"},
                   {"geometry", sp::to_string(geometry)},
                   {"grain_labels", labels_file}};
}

// A specimen that fills the test's geometry box at its pixel size (uniform, synthetic, image).
void box_specimen(const std::string& text, const std::string& kind, sp::Geometry geometry,
                  LabSpecimen& s) {
  std::string positional;
  const KeyValues kv = specimen_keys(text, kind, &positional);
  // Its size is known from the text alone, and checked before a file is read or a pixel
  // allocated.
  const auto mm = parse_finite_number(kv.text_or("pixel_mm", ""));
  if (mm && *mm > 0.0) check_specimen_fits("--specimen " + text, geometry, *mm * 1e-3, true);
  if (kind == "uniform") {
    uniform_specimen(kv, geometry, s);
  } else if (kind == "synthetic") {
    synthetic_specimen(text, kv, geometry, s);
  } else {
    image_specimen(text, kv, positional, geometry, s);
  }
}

}  // namespace

LabSpecimen make_specimen(const std::string& text, lab::LabTest test) {
  const std::string kind = text.substr(0, text.find(':'));
  const sp::Geometry geometry = geometry_of(test);
  const double size = sp::geometry_size_m(geometry);
  LabSpecimen s{sp::Raster(1, 1, 1.0, {sp::Phase::matrix}), size, size, {}};
  if (kind == "lattice") {
    lattice_specimen(text, test, s);
  } else if (kind == "uniform" || kind == "synthetic" || kind == "image") {
    box_specimen(text, kind, geometry, s);
  } else {
    throw std::invalid_argument(fmt::format(
        "--specimen is '{}', but must be lattice:nx=N,ny=N,pixel_mm=P | "
        "uniform:pixel_mm=P[,phase=matrix|aggregate] | "
        "synthetic:gradation=FILE,pixel_mm=P[,seed=S,area_fraction=A,void_fraction=V,touch=T] | "
        "image:FILE,pixel_mm=P[,labels=GRAIN_LABEL_PNG]",
        text));
  }
  return s;
}

namespace {

// The command's model options, stored in each checkpoint so that a resume with another specimen,
// thickness or strip is refused naming them (the model hash would refuse it too, but only as
// "another model"). The materials' content is covered by the model hash, not their path, so a
// resume from another working folder is accepted. The loading options (velocity, stop fraction,
// damping, ...) the library stores and checks itself.
std::string lab_context(lab::LabTest test, const LabArgs& a) {
  return fmt::format("mixlab lab {}: specimen={} thickness_mm={} strip_width_mm={} strip_face={}",
                     lab::to_string(test), a.specimen, a.thickness_mm, a.strip_width_mm,
                     a.strip_face);
}

// Every value of a list option > 0 (--rate-study).
std::vector<double> positive_list(const std::string& option, const std::string& text) {
  const std::vector<double> out = parse_number_list(option, text);
  for (double v : out)
    if (!(v > 0.0)) throw std::invalid_argument(fmt::format("{}: {} is not > 0", option, v));
  return out;
}

std::string curve_csv(const std::vector<lab::LoadPoint>& curve) {
  CsvWriter t({"step", "time_s", "displacement_mm", "load_N", "load_top_N", "load_bottom_N",
               "broken_AA", "broken_MM", "broken_AM", "velocity_mm_s"});
  for (const auto& p : curve)
    t.cells(p.step, csv_number(p.time, 9), csv_number(p.displacement * 1e3, 9),
            csv_number(p.load, 9), csv_number(p.load_top, 9), csv_number(p.load_bottom, 9),
            p.broken[0], p.broken[1], p.broken[2], csv_number(p.velocity * 1e3, 9));
  return t.text();
}

std::string contacts_csv(const dem::Snapshot& s) {
  CsvWriter t({"i", "j", "wall", "type", "fn_N", "fs_N", "max_force_N", "bonded",
               "initially_bonded", "broke", "x_m", "y_m"});
  for (const auto& c : s.contacts)
    t.cells(c.i, c.j, c.wall ? 1 : 0, dem::short_name(c.type), csv_number(c.fn, 9),
            csv_number(c.fs, 9), csv_number(c.max_force, 9), c.bonded ? 1 : 0,
            c.initially_bonded ? 1 : 0, static_cast<int>(c.broke), csv_number(c.point.x, 9),
            csv_number(c.point.y, 9));
  return t.text();
}

json counts_json(const lab::BreakCounts& c) {
  return {
      {"tension", c.tension}, {"shear", c.shear}, {"separated", c.separated}, {"total", c.total()}};
}

}  // namespace

std::string load_curve_csv(const std::vector<lab::LoadPoint>& curve) {
  return curve_csv(curve);
}

json failure_json(const lab::FailureMode& f) {
  return {{"pattern", lab::to_string(f.pattern)},
          {"broken", counts_json(f.all)},
          {"by_type",
           {{"AA", counts_json(f.by_type[0])},
            {"MM", counts_json(f.by_type[1])},
            {"AM", counts_json(f.by_type[2])}}},
          {"initial_bonds",
           {{"AA", f.initial_bonds[0]}, {"MM", f.initial_bonds[1]}, {"AM", f.initial_bonds[2]}}},
          {"stone_contacts",
           {{"initial_bonds", f.initial_stone_bonds}, {"broken", counts_json(f.stone_contacts)}}},
          {"near_platens", counts_json(f.near_platens)},
          {"central", counts_json(f.central)},
          {"axial_band", counts_json(f.axial_band)},
          {"regions",
           "near_platens: within a quarter of the half-height of the top or bottom; central: "
           "|y| < half the half-height; axial_band: |x| < a tenth of the half-height"}};
}

json conversion_json(const LabSetup& setup) {
  const lab::ResolutionConversion& c = setup.conversion;
  if (!c.calibrated)
    return {
        {"converted", false},
        {"note", "the materials file has no [calibration]: forces and stiffnesses used as given"}};
  return {
      {"converted", c.strength_factor != 1.0 || c.stiffness_factor != 1.0},
      {"calibrated_pixel_mm", c.from_pixel_m * 1e3},
      {"calibrated_thickness_mm", c.from_thickness_m * 1e3},
      {"specimen_pixel_mm", c.to_pixel_m * 1e3},
      {"specimen_thickness_mm", c.to_thickness_m * 1e3},
      {"bond_strength_factor", c.strength_factor},
      {"stiffness_factor", c.stiffness_factor},
      {"rule",
       "strengths x (d/d0)(t/t0), stiffnesses x (t/t0) (docs/design.md, Units and conventions)"},
      {"caveat", resolution_caveat(setup)}};
}

std::string resolution_caveat(const LabSetup& setup) {
  const lab::ResolutionConversion& c = setup.conversion;
  const dem::specimen::PhaseCounts n = dem::specimen::count_phases(setup.specimen.raster);
  const bool heterogeneous = n.air_void > 0 || (n.aggregate > 0 && n.matrix > 0);
  if (!c.calibrated || !heterogeneous ||
      std::abs(c.to_pixel_m / c.from_pixel_m - 1.0) < 1e-9)  // the same pixel size, as typed
    return "";
  return fmt::format(
      "forces stated at {:g} mm pixels ([calibration]), run at {:g} mm: the conversion keeps a "
      "homogeneous lattice's strength, not a mixture's or a vacancy core's (the 2 mm Superpave-C "
      "preset loses a third of its IDT strength at 0.5 mm: docs/calibration.md \"Presets and "
      "pixel size\"); for strengths, use a preset calibrated at this pixel size",
      c.from_pixel_m * 1e3, c.to_pixel_m * 1e3);
}

LabSetup prepare_lab(const std::string& specimen_text, const std::string& materials,
                     lab::LabTest test, double thickness_mm, double strength_scale) {
  if (!(thickness_mm > 0.0) || !std::isfinite(thickness_mm))
    throw std::invalid_argument(fmt::format("--thickness-mm is {}, but must be > 0", thickness_mm));
  LabSpecimen specimen = make_specimen(specimen_text, test);
  const std::string file =
      resolve_materials(materials, specimen.raster.pixel_size_m() * 1e3).string();
  const dem::Materials raw = dem::load_materials(file);
  LabSetup setup{std::move(specimen), {}, {}, {}, file};
  setup.materials = lab::at_resolution(raw, setup.specimen.raster.pixel_size_m(),
                                       thickness_mm * 1e-3, &setup.conversion);
  lab::SpecimenModelOptions mo;
  mo.thickness_m = thickness_mm * 1e-3;
  mo.strength_scale = strength_scale;
  setup.model = lab::specimen_model(setup.specimen.raster, setup.materials, mo);
  return setup;
}

std::function<void(const lab::Progress&)> progress_bar(bool enabled) {
  if (!enabled) return {};
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  return [last](const lab::Progress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (now - *last < std::chrono::milliseconds(200)) return;
    *last = now;
    if (p.rerun || p.hold) {
      const double f =
          p.target_step ? static_cast<double>(p.step) / static_cast<double>(p.target_step) : 1.0;
      const int filled = static_cast<int>(std::lround(30 * std::min(1.0, f)));
      fmt::print(stderr, "\r  {}  [{:<30}] step {:>8}/{}  u {:7.4f} mm  load {:8.3f} kN     ",
                 p.hold ? "hold  " : "stages", std::string(static_cast<std::size_t>(filled), '#'),
                 p.step, p.target_step, p.displacement * 1e3, p.load * 1e-3);
    } else {
      // Before the peak the end is unknown: the bar shows load/peak after it (the stop is at the
      // stop fraction), and a rising ramp before.
      const double f = p.peak > 0 ? p.load / p.peak : 0.0;
      const int filled = static_cast<int>(std::lround(30 * std::clamp(f, 0.0, 1.0)));
      fmt::print(
          stderr,
          "\r  loading [{:<30}] step {:>8}  u {:7.4f} mm  load {:8.3f} kN  peak {:8.3f} kN {}",
          std::string(static_cast<std::size_t>(filled), p.post_peak ? '-' : '#'), p.step,
          p.displacement * 1e3, p.load * 1e-3, p.peak * 1e-3,
          p.post_peak ? "post-peak" : "         ");
    }
    std::fflush(stderr);
  };
}

namespace {

Figure curve_figure(const lab::LabResult& r) {
  Figure f =
      make_figure(fmt::format("{}: load against platen displacement", lab::to_string(r.test)),
                  "platen displacement (mm)", "load (kN)");
  Series s = make_series("simulated", SeriesStyle::line);
  for (const auto& p : r.curve) s.x.push_back(p.displacement * 1e3), s.y.push_back(p.load * 1e-3);
  Series peak = make_series("peak", SeriesStyle::points);
  peak.x = {r.displacement_at_peak * 1e3};
  peak.y = {r.peak_load * 1e-3};
  peak.color = "#d62728";
  f.series = {s, peak};
  return f;
}

// The rule of lab::read_rate_study, for the report.
std::string rate_rule_text(const lab::RateReadingOptions& rule) {
  return fmt::format(
      "a velocity has converged when every slower one, at least {}, peaks within {:g}% of it",
      rule.min_slower, 100.0 * rule.tolerance);
}

Figure rate_figure(const std::vector<lab::RatePoint>& points, lab::LabTest test) {
  Figure f = make_figure(
      fmt::format("{}: peak load against platen velocity (seed figure 3.2)", lab::to_string(test)),
      "platen velocity (mm/s)", "peak load (kN)");
  f.log_x = true;
  Series s = make_series("simulated peak", SeriesStyle::line);
  std::vector<lab::RatePoint> sorted = points;
  std::sort(sorted.begin(), sorted.end(), [](auto& a, auto& b) { return a.velocity < b.velocity; });
  for (const auto& p : sorted) s.x.push_back(p.velocity * 1e3), s.y.push_back(p.peak_load * 1e-3);
  Series m = make_series("", SeriesStyle::points);
  m.x = s.x, m.y = s.y;
  f.series = {s, m};
  f.y_min = 0.0;
  return f;
}

// Checks the options of mixlab lab before any work; returns the --rate-study velocities (mm/s).
std::vector<double> check_lab_args(const LabArgs& a) {
  if (a.specimen.empty()) throw std::invalid_argument("lab needs --specimen SPEC");
  check_loading_args(a.loading);
  if (!(a.strip_width_mm > 0.0))
    throw std::invalid_argument(
        fmt::format("--strip-width-mm is {}, but must be > 0", a.strip_width_mm));
  if (!(a.hold_check >= 0.0 && a.hold_check <= 1.0))
    throw std::invalid_argument(
        fmt::format("--hold-check is {}, but must be 0 (off) or in (0, 1]", a.hold_check));
  if (a.hold_check > 0.0 && a.hold_steps == 0)
    throw std::invalid_argument("--hold-steps is 0, but must be >= 1");
  std::vector<double> rates;
  if (!a.rate_study.empty()) rates = positive_list("--rate-study", a.rate_study);
  if (!(a.checkpoint_seconds >= 0.0) || !std::isfinite(a.checkpoint_seconds))
    throw std::invalid_argument(
        fmt::format("--checkpoint-seconds is {}, but must be >= 0", a.checkpoint_seconds));
  const bool checkpointing = a.checkpoint_every > 0 || a.checkpoint_seconds > 0.0;
  if (a.hold_check > 0.0 && !rates.empty())
    throw std::invalid_argument("--hold-check checks one lab test, not a --rate-study");
  if ((checkpointing || !a.resume.empty()) && !rates.empty())
    throw std::invalid_argument(
        "--checkpoint-every/--checkpoint-seconds/--resume checkpoint one lab test, not a "
        "--rate-study");
  if (checkpointing && a.out.empty() && a.resume.empty())
    throw std::invalid_argument(
        "--checkpoint-every/--checkpoint-seconds need --out DIR (the checkpoints go there)");
  return rates;
}

// The loading options of the options; checkpoints into `out` when asked for.
lab::LabOptions lab_run_options(lab::LabTest test, const LabArgs& a,
                                const std::filesystem::path& out) {
  lab::LabOptions o = to_lab_options(a.loading);
  o.stage_snapshots = !a.no_stages;
  o.strip_width = a.strip_width_mm * 1e-3;
  try {
    o.strip_face = lab::parse_strip_face(a.strip_face);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--strip-face: ") + e.what());
  }
  o.progress = progress_bar(!a.quiet);
  const bool checkpointing = a.checkpoint_every > 0 || a.checkpoint_seconds > 0.0;
  if (checkpointing || !a.resume.empty()) {
    o.checkpoints.dir = out;
    o.checkpoints.every_steps = a.checkpoint_every;
    o.checkpoints.every_seconds = a.checkpoint_seconds;
    o.checkpoints.resume = a.resume;
    o.checkpoints.context = lab_context(test, a);
    o.checkpoints.stop = [] { return stop_signal() != 0; };
  }
  return o;
}

json lab_config(lab::LabTest test, const LabArgs& a, const LabSetup& setup,
                const std::filesystem::path& out) {
  return {{"test", lab::to_string(test)},
          {"specimen", a.specimen},
          {"specimen_resolved", setup.specimen.description},
          {"materials", a.materials},
          {"materials_file", setup.materials_file},
          {"materials_resolution", conversion_json(setup)},
          {"thickness_mm", a.thickness_mm},
          {"velocity_mm_per_s", a.loading.velocity_mm_s},
          {"fast_velocity_mm_per_s", a.loading.fast_velocity_mm_s},
          {"quiet_steps", a.loading.quiet_steps},
          {"stop_fraction", a.loading.stop_fraction},
          {"max_steps", a.loading.max_steps},
          {"record_every", a.loading.record_every},
          {"damping", a.loading.damping},
          {"safety", a.loading.safety},
          {"density_scaling", !a.loading.no_density_scaling},
          {"time_step_s_requested", a.loading.time_step_s},
          {"strip_width_mm", a.strip_width_mm},
          {"strip_face", a.strip_face},
          {"threads", a.loading.threads},
          {"hold_check", a.hold_check},
          {"hold_steps", a.hold_steps},
          {"out", out.string()}};
}

// The runs of a rate study, one per velocity.
struct RateRuns {
  std::vector<lab::RatePoint> points;
  json rows = json::array();
  CsvWriter csv{{"velocity_mm_per_s", "peak_load_N", "strength_Pa", "displacement_at_peak_mm",
                 "imbalance_at_peak", "steps", "outcome", "wall_s"}};
};

RateRuns run_rates(lab::LabTest test, const LabArgs& a, const LabSetup& setup,
                   const lab::LabOptions& o, const std::vector<double>& rates) {
  std::vector<double> v;
  for (double mm : rates) v.push_back(mm * 1e-3);
  if (!a.quiet) fmt::print(stderr, "rate study: {} velocities\n", v.size());
  RateRuns out;
  // Velocities are printed as given, to 12 significant digits: two runs whose velocities differ
  // in the ninth digit are the same test, repeated to show the path scatter (docs/lab.md).
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double vel = v[k], vel_mm = rates[k];
    auto p = lab::rate_study(setup.model, setup.materials, test, setup.specimen.size_m,
                             setup.specimen.width_m, {vel}, o)
                 .front();
    if (!a.quiet)
      fmt::print(stderr, "\r  v = {:.12g} mm/s: peak {:.4f} kN after {} steps ({:.1f} s){:40}\n",
                 vel_mm, p.peak_load * 1e-3, p.steps, p.seconds, "");
    out.points.push_back(p);
    out.rows.push_back({{"velocity_mm_per_s", vel_mm},
                        {"peak_load_N", p.peak_load},
                        {"strength_Pa", p.strength},
                        {"displacement_at_peak_mm", p.displacement_at_peak * 1e3},
                        {"imbalance_at_peak", p.imbalance_at_peak},
                        {"steps", p.steps},
                        {"outcome", lab::to_string(p.outcome)},
                        {"wall_s", p.seconds}});
    out.csv.cells(csv_number(vel_mm, 12), csv_number(p.peak_load, 9), csv_number(p.strength, 9),
                  csv_number(p.displacement_at_peak * 1e3, 9), csv_number(p.imbalance_at_peak, 4),
                  p.steps, lab::to_string(p.outcome), fmt::format("{:.3f}", p.seconds));
  }
  return out;
}

void print_rate_study(lab::LabTest test, const std::vector<double>& rates, const RateRuns& runs,
                      const lab::RateReading& reading, double converged_mm,
                      const lab::RateReadingOptions& rule, const std::filesystem::path& out) {
  const auto& points = runs.points;
  fmt::print("rate study ({}), peak load against platen velocity:\n", lab::to_string(test));
  // The change of the peak from the previous (faster) velocity: the convergence to read.
  fmt::print("  velocity_mm_s  peak_kN  change  imbalance   steps  outcome\n");
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto& p = points[k];
    const std::string change =
        k == 0 ? std::string("     ")
               : fmt::format("{:+5.1f}%", 100.0 * (p.peak_load / points[k - 1].peak_load - 1.0));
    fmt::print("  {:13.12g}  {:7.4f}  {}  {:8.1f}%  {:6}  {}\n", rates[k], p.peak_load * 1e-3,
               change, 100.0 * p.imbalance_at_peak, p.steps, lab::to_string(p.outcome));
  }
  if (reading.converged_velocity > 0.0)
    fmt::print(
        "converged: {:.12g} mm/s, the fastest whose peak the {} slower ones match within "
        "{:.2f}% ({})\n",
        converged_mm, reading.slower_points, 100.0 * reading.spread_below, rate_rule_text(rule));
  else
    fmt::print("converged: none ({}); run slower velocities\n", rate_rule_text(rule));
  fmt::print("written to {}\n", out.string());
}

// --rate-study: one test per velocity, its table and figure, and the converged velocity.
json run_lab_rate_study(lab::LabTest test, const LabArgs& a, const LabSetup& setup,
                        const lab::LabOptions& o, const std::vector<double>& rates,
                        const json& config, const std::filesystem::path& out) {
  const RateRuns runs = run_rates(test, a, setup, o, rates);
  write_file_atomic(out / "rate_study.csv", runs.csv.text());
  render_figure(rate_figure(runs.points, test), out / "rate_study");
  const lab::RateReadingOptions rule;
  const lab::RateReading reading = lab::read_rate_study(runs.points, rule);
  // The converged velocity as the user gave it (it is one of the velocities, exactly).
  double converged_mm = 0.0;
  for (std::size_t k = 0; k < rates.size(); ++k)
    if (rates[k] * 1e-3 == reading.converged_velocity) converged_mm = rates[k];
  json summary{{"rate_study", runs.rows},
               {"disks", setup.model.disks.size()},
               {"bonds", setup.model.bonds.size()},
               {"converged_velocity_mm_per_s",
                reading.converged_velocity > 0.0 ? json(converged_mm) : json(nullptr)},
               {"convergence_rule", rate_rule_text(rule)}};
  json run = run_info(config);
  run["summary"] = summary;
  write_file_atomic(out / "run.json", to_json_text(run));
  if (!a.print_result) {
    // the caller has the document
  } else if (a.json) {
    fmt::print("{}", to_json_text(summary));
  } else {
    print_rate_study(test, rates, runs, reading, converged_mm, rule, out);
  }
  return summary;
}

// The loading run of one test (resumed from a checkpoint with --resume); refuses a run stopped
// by a signal.
lab::LabResult run_lab_loading(lab::LabTest test, const LabArgs& a, LabSetup& setup,
                               const lab::LabOptions& o, const std::filesystem::path& out) {
  std::optional<StopSignals> signals;
  lab::add_loading_walls(setup.model, test, setup.materials, o.strip_width, o.strip_face);
  if (o.checkpoints.stop) signals.emplace();
  // A refused checkpoint (dem::CheckpointError, a std::invalid_argument: exit 2) names its file.
  const lab::LabResult r =
      lab::run_lab_test(setup.model, test, setup.specimen.size_m, setup.specimen.width_m, o);
  if (!a.quiet) fmt::print(stderr, "\n");
  if (!r.resume_note.empty())
    fmt::print(stderr, "mixlab: note: {}; resumed from the previous checkpoint {}\n", r.resume_note,
               r.resumed_from.string());
  if (r.paused)
    throw std::runtime_error(fmt::format(
        "lab {}: stopped by signal {} at step {} after writing {}; continue with the same command "
        "and --resume {}",
        lab::to_string(test), stop_signal(), r.steps, r.last_checkpoint.string(), out.string()));
  signals.reset();
  if (r.outcome == lab::Outcome::max_steps)
    fmt::print(stderr,
               "mixlab lab: warning: the load did not fall below {} of its peak within {} steps; "
               "the peak may not have been reached (raise --max-steps or --velocity-mm-s)\n",
               a.loading.stop_fraction, a.loading.max_steps);
  return r;
}

// Writes the stages' contacts (and .vtp snapshots); returns their JSON.
json write_lab_stages(const lab::LabResult& r, const LabArgs& a, const std::filesystem::path& out) {
  json stages = json::array();
  for (const auto& s : r.stages) {
    const std::string name(lab::to_string(s.stage));
    write_file_atomic(out / ("contacts_" + name + ".csv"), contacts_csv(s.snapshot));
    if (!a.no_vtk) dem::write_vtp(s.snapshot, out / ("stage_" + name + ".vtp"));
    stages.push_back({{"stage", name},
                      {"step", s.step},
                      {"load_N", s.load},
                      {"displacement_mm", s.displacement * 1e3},
                      {"contacts", "contacts_" + name + ".csv"},
                      {"vtk", a.no_vtk ? "" : "stage_" + name + ".vtp"}});
  }
  return stages;
}

json lab_summary(lab::LabTest test, const lab::LabResult& r, const json& stages,
                 const std::optional<lab::HoldCheck>& hold, const json& files) {
  const double wall_s = r.run_seconds + r.rerun_seconds;
  json summary{
      {"test", lab::to_string(test)},
      {"peak_load_N", r.peak_load},
      {"strength_Pa", r.strength},
      {"modulus_Pa", r.modulus},
      {"stiffness_N_per_m", r.stiffness},
      {"displacement_at_peak_mm", r.displacement_at_peak * 1e3},
      {"platen_imbalance_at_peak", lab::platen_imbalance(r.curve[r.peak_index])},
      {"steps", r.steps},
      {"outcome", lab::to_string(r.outcome)},
      {"wall_s", wall_s},
      {"loading_wall_s", r.run_seconds},
      {"stage_rerun_wall_s", r.rerun_seconds},
      {"time_step_s", r.time_step},
      {"disks", r.disks},
      {"bonds", r.bonds},
      {"size_mm", r.size * 1e3},
      {"width_mm", r.width * 1e3},
      {"strength_formula", test == lab::LabTest::ucs ? "P/(W t)" : "2P/(pi D t)"},
      {"modulus_note", test == lab::LabTest::ucs
                           ? "slope of P/(W t) against u/H between 10 and 50 % of the peak"
                           : "apparent: stiffness * D/(D t); the stiffness is the IDT result"},
      {"failure_at_end", failure_json(r.failure_at_end)},
      {"stages", stages}};
  if (r.failure_at_peak) summary["failure_at_peak"] = failure_json(*r.failure_at_peak);
  if (hold)
    summary["hold_check"] = {
        {"fraction", hold->fraction},     {"held_steps", hold->end.step - hold->start.step},
        {"start_step", hold->start.step}, {"start_load_N", hold->start.load},
        {"end_load_N", hold->end.load},   {"min_load_N", hold->min_load},
        {"change", hold->change},         {"broken_during", hold->broken_during},
        {"tolerance", hold->tolerance},   {"holds", hold->holds},
        {"wall_s", hold->seconds}};
  summary["files"] = files;
  return summary;
}

void print_lab_result(lab::LabTest test, const lab::LabResult& r,
                      const std::optional<lab::HoldCheck>& hold, const std::filesystem::path& out) {
  const double wall_s = r.run_seconds + r.rerun_seconds;
  fmt::print(
      "{} on {} disks: peak {:.4f} kN at u = {:.4f} mm, strength {:.4g} kPa, modulus {:.4g} MPa, "
      "{} steps ({}), {:.1f} s\n",
      lab::to_string(test), r.disks, r.peak_load * 1e-3, r.displacement_at_peak * 1e3,
      r.strength * 1e-3, r.modulus * 1e-6, r.steps, lab::to_string(r.outcome), wall_s);
  const auto& f = r.failure_at_peak ? *r.failure_at_peak : r.failure_at_end;
  fmt::print(
      "  failure ({}): {} broken bonds ({} tension, {} shear; AA {}, MM {}, AM {}); "
      "near platens {}, central {}, axial band {} -> {}\n",
      r.failure_at_peak ? "at the peak" : "at the end", f.all.total(), f.all.tension, f.all.shear,
      f.by_type[0].total(), f.by_type[1].total(), f.by_type[2].total(), f.near_platens.total(),
      f.central.total(), f.axial_band.total(), lab::to_string(f.pattern));
  if (hold)
    fmt::print(
        "  hold check: platen stopped at {:.0f} % of the peak (step {}, {:.4f} kN) for {} "
        "steps: {:.4f} kN ({:+.2f} %), {} bonds broke -> {} (tolerance {:.0f} %), {:.1f} s\n",
        100.0 * hold->fraction, hold->start.step, hold->start.load * 1e-3,
        hold->end.step - hold->start.step, hold->end.load * 1e-3, 100.0 * hold->change,
        hold->broken_during,
        hold->holds ? "holds (the peak is quasi-static)"
                    : "does not hold (the loading outran the specimen; slow it down)",
        100.0 * hold->tolerance, hold->seconds);
  fmt::print("written to {}\n", out.string());
}

// One test: the loading run, the hold check, and their files.
json run_lab_single(lab::LabTest test, const LabArgs& a, LabSetup& setup, const lab::LabOptions& o,
                    const json& config, const std::filesystem::path& out) {
  const lab::LabResult r = run_lab_loading(test, a, setup, o, out);
  json files{{"force_displacement", "force_displacement.csv"},
             {"figure", {"force_displacement.svg", "force_displacement.png"}},
             {"result", "result.json"},
             {"run", "run.json"}};
  std::optional<lab::HoldCheck> hold;
  if (a.hold_check > 0.0) {
    lab::HoldOptions ho;
    ho.fraction = a.hold_check;
    ho.steps = a.hold_steps;
    hold = lab::hold_check(setup.model, r, o, ho);
    if (!a.quiet) fmt::print(stderr, "\n");
    write_file_atomic(out / "hold.csv", curve_csv(hold->curve));
    files["hold"] = "hold.csv";
  }
  write_file_atomic(out / "force_displacement.csv", curve_csv(r.curve));
  render_figure(curve_figure(r), out / "force_displacement");
  const json stages = write_lab_stages(r, a, out);
  if (!a.no_vtk) {
    dem::write_vtp(r.final_snapshot, out / "final.vtp");
    files["final_vtk"] = "final.vtp";
  }
  const json summary = lab_summary(test, r, stages, hold, files);
  write_file_atomic(out / "result.json", to_json_text(summary));
  json run = run_info(config);
  run["summary"] = summary;
  write_file_atomic(out / "run.json", to_json_text(run));
  if (!a.print_result) {
    // the caller has the document
  } else if (a.json) {
    fmt::print("{}", to_json_text(summary));
  } else {
    print_lab_result(test, r, hold, out);
  }
  return summary;
}

json run_lab_impl(lab::LabTest test, const LabArgs& a) {
  const std::vector<double> rates = check_lab_args(a);
  const std::string default_name = std::string("lab-") + std::string(lab::to_string(test));
  // The output folder is checked before any work; a failed run's files are removed again, but
  // its checkpoints are kept for --resume (appkit/output_folder.h).
  OutputFolder folder(!a.out.empty()      ? std::filesystem::path(a.out)
                      : !a.resume.empty() ? std::filesystem::path(a.resume)
                                          : default_out_dir(default_name));
  folder.keep_on_failure({"checkpoint-*"});
  const std::filesystem::path& out = folder.path();
  LabSetup setup = prepare_lab(a.specimen, a.materials, test, a.thickness_mm, 1.0);
  const lab::LabOptions o = lab_run_options(test, a, out);
  if (const std::string caveat = resolution_caveat(setup); !caveat.empty() && !a.quiet)
    fmt::print(stderr, "note: {}: {}\n", a.materials, caveat);
  const json config = lab_config(test, a, setup, out);
  if (!rates.empty()) return run_lab_rate_study(test, a, setup, o, rates, config, out);
  return run_lab_single(test, a, setup, o, config, out);
}

void add_lab_test(CLI::App& lab_cmd, lab::LabTest test, const std::string& help) {
  auto a = std::make_shared<LabArgs>();
  CLI::App* c = lab_cmd.add_subcommand(std::string(lab::to_string(test)), help);
  add_lab_options(*c, *a);
  c->callback([test, a] { run_lab(test, *a); });
}

}  // namespace

json run_lab(lab::LabTest test, const LabArgs& a) {
  return run_lab_impl(test, a);
}

void add_lab_options(CLI::App& command, LabArgs& args) {
  CLI::App* c = &command;
  LabArgs* a = &args;
  c->add_option("--specimen", a->specimen,
                "lattice:nx=N,ny=N,pixel_mm=P | uniform:pixel_mm=P[,phase=matrix|aggregate] | "
                "synthetic:gradation=FILE,pixel_mm=P[,seed=S,area_fraction=A,void_fraction=V,touch="
                "T] | image:FILE,pixel_mm=P[,labels=GRAIN_LABEL_PNG]")
      ->required();
  c->add_option("--materials", a->materials,
                "materials: a TOML file or a preset name resolved at the specimen's pixel size "
                "(mixlab presets)")
      ->required();
  c->add_option("--thickness-mm", a->thickness_mm, "out-of-plane thickness t")
      ->capture_default_str();
  add_loading_options(*c, a->loading);
  c->add_flag("--no-stages", a->no_stages, "skip the stage re-run (Case I/II/III snapshots)");
  c->add_flag("--no-vtk", a->no_vtk, "do not write .vtp snapshots");
  c->add_option("--strip-width-mm", a->strip_width_mm, "IDT loading strip width")
      ->capture_default_str();
  c->add_option("--strip-face", a->strip_face,
                "IDT strip face: flat (seats on the pixel row under the strip) or arc (the AASHTO "
                "T 322 arc; on a pixel specimen it bears on the row's two end disks)")
      ->capture_default_str();
  c->add_option("--rate-study", a->rate_study,
                "V1,V2,... (mm/s): peak load against platen velocity");
  c->add_option("--hold-check", a->hold_check,
                "after the test, replay it to this fraction of the peak, stop the platen and hold: "
                "a quasi-static peak keeps its load (0 = off; e.g. 0.95)")
      ->capture_default_str();
  c->add_option("--hold-steps", a->hold_steps, "steps the platen stands in the hold check")
      ->capture_default_str();
  c->add_option("--out", a->out, "output folder (default out/lab-<test>-<timestamp>)");
  c->add_flag("--json", a->json, "print the scalar results as JSON on stdout");
  c->add_flag("--quiet", a->quiet, "no progress bar or notes on stderr");
  c->add_option("--checkpoint-every", a->checkpoint_every,
                "write --out DIR/checkpoint-<step>.bin every this many steps of the loading run "
                "(keeps the last 2)");
  c->add_option("--checkpoint-seconds", a->checkpoint_seconds,
                "also write a checkpoint after this many seconds of wall time since the last");
  c->add_option("--resume", a->resume,
                "continue the loading run from the newest complete checkpoint in this folder (give "
                "the same options; --out defaults to it)");
}

void add_lab_commands(CLI::App& app) {
  CLI::App* lab_cmd =
      app.add_subcommand("lab", "virtual lab tests on a specimen (seed chapter III)");
  lab_cmd->require_subcommand(1);
  add_lab_test(*lab_cmd, lab::LabTest::ucs,
               "uniaxial compression and modulus between flat platens");
  add_lab_test(*lab_cmd, lab::LabTest::brazilian,
               "splitting tensile test on a disk between flat platens");
  add_lab_test(*lab_cmd, lab::LabTest::idt,
               "indirect tensile test through 12.7 mm strips (flat faces; --strip-face arc for "
               "AASHTO T 322)");
  add_calibrate_command(app);
}

}  // namespace mixlab::apps
