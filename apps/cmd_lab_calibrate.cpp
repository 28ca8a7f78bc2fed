// mixlab calibrate aggregate|matrix: contact-bond micro-parameters from lab results, as the seed
// did in chapter III (docs/calibration.md).
//
//   mixlab calibrate aggregate --lab-row hard_limestone --pixel-mm 1 --out out/cal-hl
//     1. the aggregate ball stiffness, bonds unbreakable, until the UCS modulus of the full
//        50 x 50 mm lattice matches table 3.2 (start kn = 2 E t: Kn = E t on a square lattice);
//     2. the AA normal and shear bond strengths until the UCS (50 x 50 mm) and the Brazilian
//        strength (50 mm disk) of the vacancy cores match table 3.2 within the tolerance.
//     Writes OUT/aggregate-<row>.toml (only when every target was met), calibration.json, run.json.
//   mixlab calibrate matrix --mixture Superpave-C --aggregate hard_limestone
//                           --aggregate-preset data/materials/presets/aggregate-hard_limestone.toml
//     the MM and AM bond strengths (one factor) until the IDT strength of a synthetic 100 mm
//     specimen of the mixture matches table 3.3. Writes OUT/mixture-<aggregate>-<mixture>.toml.
//   mixlab calibrate cores --materials aggregate-granite.NOT-CALIBRATED.toml --friction 0.7
//     the strength cores of one point over several vacancy seeds: per-seed UCS, tensile strength
//     and their ratio, and the ratio of the means (how a lever moves the material's ratio).
//   mixlab calibrate particle / shares: the particle-convention aggregate; the crack-shares grid
//     (apps/cmd_calibrate_shares.cpp). What they share with matrix: cmd_lab_calibrate.h.
//
// One line per iteration on stdout (stderr with --json). A target that is not met ends the
// command with exit code 1, the best values achieved and the reason; no preset is written then.
#include "cmd_lab_calibrate.h"

#include "cmd_lab_shared.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "appkit/atomic_file.h"
#include "appkit/csv_column.h"
#include "appkit/output_folder.h"
#include "appkit/presets.h"
#include "appkit/run_info.h"
#include "appkit/text.h"
#include "mixlab/dem/lab/calibration.h"
#include "mixlab/dem/lab/specimen_model.h"

namespace mixlab::apps {

namespace lab = mixlab::dem::lab;
using nlohmann::json;

namespace calibrate {

namespace {

// The raw line of `table` whose first cell is `key` (for the note of a row without values).
std::string row_note(const std::string& table, const std::string& key) {
  std::ifstream in(table);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key + ",", 0) == 0) {
      const auto comma = line.rfind(',');
      return line.substr(comma + 1);
    }
  return {};
}

}  // namespace

void check_common(const CalibrateArgs& a) {
  if (!(a.pixel_mm > 0.0) || !std::isfinite(a.pixel_mm))
    throw std::invalid_argument(fmt::format("--pixel-mm is {}, but must be > 0", a.pixel_mm));
  if (!(a.thickness_mm > 0.0) || !std::isfinite(a.thickness_mm))
    throw std::invalid_argument(
        fmt::format("--thickness-mm is {}, but must be > 0", a.thickness_mm));
  if (!(a.tolerance > 0.0 && a.tolerance < 0.5))
    throw std::invalid_argument(
        fmt::format("--tolerance is {}, but must be in (0, 0.5)", a.tolerance));
  if (a.max_iterations < 1) throw std::invalid_argument("--max-iterations is 0, but must be >= 1");
  for (const auto& [name, v] :
       {std::pair<const char*, double>{"--ucs-velocity-mm-s", a.ucs_velocity_mm_s},
        {"--brazilian-velocity-mm-s", a.brazilian_velocity_mm_s}})
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(fmt::format("{} is {}, but must be > 0", name, v));
  check_loading_args(a.loading);
  // The largest specimen a calibration builds is the 100 mm IDT disk of calibrate matrix.
  check_specimen_fits(fmt::format("--pixel-mm {}", a.pixel_mm), dem::specimen::Geometry::disk100,
                      a.pixel_mm * 1e-3, true);
}

double lab_value(const std::string& table, const std::string& key_column, const std::string& row,
                 const std::string& column, const std::string& option) {
  std::vector<std::string> rows;
  if (const auto v = find_table_value(table, key_column, row, column, &rows)) return *v;
  std::string listed;
  for (const auto& g : rows) listed += (listed.empty() ? "" : ", ") + g;
  const std::string note = row_note(table, row);
  throw std::invalid_argument(
      fmt::format("{} {}: {} has no {} for '{}'{} (rows with values: {})", option, row, table,
                  column, row, note.empty() ? "" : " (the table's note: " + note + ")", listed));
}

json scale_step_json(const lab::ScaleStep& s) {
  return {{"iteration", s.iteration},
          {"parameter", s.parameter},
          {"response", s.response},
          {"relative_error", s.relative_error}};
}

std::FILE* log_stream(const CalibrateArgs& a) {
  return a.json ? stderr : stdout;
}

std::string pct(double e) {
  return fmt::format("{:+.2f} %", 100.0 * e);
}

lab::LabOptions lab_options(const CalibrateArgs& a, double velocity_mm_s) {
  LoadingArgs l = a.loading;
  l.velocity_mm_s = velocity_mm_s;
  lab::LabOptions o = to_lab_options(l);
  o.stage_snapshots = false;
  return o;
}

std::string preset_text(const dem::Materials& m, const std::vector<std::string>& header,
                        const std::vector<std::string>& record) {
  std::string text = lab::materials_toml(m, header);
  for (const auto& line : record) text += "# " + line + "\n";
  return text;
}

double mixture_idt_target(const CalibrateArgs& a, std::string* table_used) {
  const std::string table =
      a.idt_table.empty() ? (data_dir() / "seed-tables" / "table_3_3_mixture_idt.csv").string()
                          : a.idt_table;
  if (table_used) *table_used = table;
  // The table has two key columns: find the (aggregate, mixture) row.
  CsvColumnOptions co;
  co.group_column = "aggregate";
  const CsvColumn strengths = read_csv_column(table, "idt_tensile_strength_kPa", co);
  std::vector<std::string> mixtures;
  {
    // fast-cpp-csv-parser reads numbers only through read_csv_column: take the mixture column
    // from the text, row by row in the same order.
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      const auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
      mixtures.push_back(line.substr(c1 + 1, c2 - c1 - 1));
    }
  }
  double target = 0.0;
  std::string available;
  for (std::size_t k = 0; k < strengths.values.size() && k < mixtures.size(); ++k) {
    if (strengths.groups[k] == a.aggregate && mixtures[k] == a.mixture)
      target = strengths.values[k] * 1e3;
    if (strengths.groups[k] == a.aggregate)
      available += (available.empty() ? "" : ", ") + mixtures[k];
  }
  if (!(target > 0.0))
    throw std::invalid_argument(fmt::format(
        "--mixture {} --aggregate {}: {} has no such row (mixtures for {}: {})", a.mixture,
        a.aggregate, table, a.aggregate, available.empty() ? "none" : available));
  return target;
}

std::string mixture_gradation(const CalibrateArgs& a) {
  const std::string gradation =
      a.gradation.empty() ? (data_dir() / "gradations" / (to_lower(a.mixture) + ".csv")).string()
                          : a.gradation;
  if (!std::filesystem::exists(gradation))
    throw std::invalid_argument(
        fmt::format("--gradation {}: file not found (give --gradation FILE)", gradation));
  return gradation;
}

std::string synthetic_text(const CalibrateArgs& a, const std::string& gradation,
                           std::uint64_t seed) {
  std::string text =
      fmt::format("synthetic:gradation={},pixel_mm={},seed={}", gradation, a.pixel_mm, seed);
  // Only when asked, so a default calibration names (and rebuilds) the same specimen as before.
  if (a.area_fraction != 0.45 || a.void_fraction != 0.0)
    text += fmt::format(",area_fraction={},void_fraction={}", a.area_fraction, a.void_fraction);
  if (a.touch != 0.0) text += fmt::format(",touch={}", a.touch);
  return text;
}

ParticleAggregate particle_aggregate(const ParticleArgs& a) {
  const std::string particles =
      a.particle_table.empty()
          ? (data_dir() / "seed-tables" / "table_5_4_single_particle_strength.csv").string()
          : a.particle_table;
  const std::string cores =
      a.lab_table.empty() ? (data_dir() / "seed-tables" / "table_3_2_aggregate_lab.csv").string()
                          : a.lab_table;
  ParticleAggregate p;
  p.crushing_load_N = lab_value(particles, "aggregate", a.lab_row, "sample_mean", "--lab-row");
  p.core_tensile_Pa = 1e3 * lab_value(cores, "aggregate", a.reference_row, "tensile_strength_kPa",
                                      "--reference-row");
  p.reference_file = resolve_materials(a.reference_preset, a.pixel_mm).string();
  const dem::Materials reference = dem::load_materials(p.reference_file);
  if (!(a.multiple > 0.0 && std::isfinite(a.multiple)))
    throw std::invalid_argument(fmt::format("--multiple is {}, but must be > 0", a.multiple));
  p.particle_tensile_Pa =
      a.multiple * lab::particle_tensile_strength(p.crushing_load_N, a.particle_size_mm * 1e-3);
  dem::Materials m = lab::with_particle_strength(reference, p.core_tensile_Pa,
                                                 p.particle_tensile_Pa, &p.strength_factor);
  // Moduli of table 3.2 (MPa); gravel has none.
  const double e_ref = find_table_value(cores, "aggregate", a.reference_row, "modulus_MPa")
                           .value_or(0.0),
               e_row = find_table_value(cores, "aggregate", a.lab_row, "modulus_MPa").value_or(0.0);
  p.row_has_modulus = e_row > 0.0;
  p.stiffness_factor = e_ref > 0.0 && e_row > 0.0 ? e_row / e_ref : 1.0;
  const auto& agg = m.phase[static_cast<std::size_t>(dem::Phase::aggregate)];
  // The ball stiffnesses scaled, the contact rows' series stiffnesses derived from them.
  p.materials = lab::with_phase_stiffness(m, dem::Phase::aggregate, agg.kn * p.stiffness_factor,
                                          agg.ks * p.stiffness_factor);
  return p;
}

void add_specimen_options(CLI::App* m, CalibrateArgs& a) {
  m->add_option("--gradation", a.gradation, "gradation CSV (default data/gradations/<mixture>.csv)")
      ->check(CLI::ExistingFile);
  m->add_option("--idt-table", a.idt_table,
                "IDT table (default data/seed-tables/table_3_3_mixture_idt.csv)")
      ->check(CLI::ExistingFile);
  m->add_option("--specimen-seed", a.specimen_seed, "seed of the synthetic specimen")
      ->capture_default_str();
  m->add_option("--area-fraction", a.area_fraction,
                "aggregate area fraction of the synthetic specimen")
      ->capture_default_str();
  m->add_option(
       "--touch", a.touch,
       "share of the synthetic specimen's grains slid into stone-on-stone contact, in [0, 1]")
      ->capture_default_str();
  m->add_option("--void-fraction", a.void_fraction,
                "air voids of the synthetic specimen (share of its area; PFC about 0.20)")
      ->capture_default_str();
  add_loading_options(*m, a.loading, loading_velocity);
}

void add_common_options(CLI::App* c, CalibrateArgs& a) {
  c->add_option("--pixel-mm", a.pixel_mm, "disk diameter of the specimens")->capture_default_str();
  c->add_option("--thickness-mm", a.thickness_mm, "out-of-plane thickness")->capture_default_str();
  c->add_option("--tolerance", a.tolerance, "relative tolerance on each target")
      ->capture_default_str();
  c->add_option("--max-iterations", a.max_iterations, "evaluations per search")
      ->capture_default_str();
  add_loading_options(*c, a.loading, loading_max_steps);
  c->add_option("--out", a.out, "output folder (default out/calibrate-<kind>-<timestamp>)");
  c->add_flag("--json", a.json, "print the result as JSON on stdout (iterations go to stderr)");
  c->add_flag("--quiet", a.quiet, "do not print the iterations");
}
}  // namespace calibrate

namespace {

using namespace calibrate;

json strength_step_json(const lab::StrengthStep& s) {
  return {{"iteration", s.iteration},
          {"bond_normal_N", s.bond_normal},
          {"bond_shear_N", s.bond_shear},
          {"ucs_Pa", s.response.compressive},
          {"tensile_Pa", s.response.tensile},
          {"ucs_failed", s.response.compressive_failed},
          {"tensile_failed", s.response.tensile_failed},
          {"ucs_relative_error", s.compressive_error},
          {"tensile_relative_error", s.tensile_error}};
}

void check_aggregate_args(const CalibrateArgs& a) {
  if (a.lab_row.empty()) throw std::invalid_argument("calibrate aggregate needs --lab-row NAME");
  if (a.strength_seeds < 1 || a.strength_seeds > 64)
    throw std::invalid_argument(
        fmt::format("--strength-seeds is {}, but must be in [1, 64]", a.strength_seeds));
  if (!(a.vacancy_fraction > 0.0 && a.vacancy_fraction <= 0.5))
    throw std::invalid_argument(fmt::format(
        "--vacancy-fraction is {}, but must be in (0, 0.5] (a perfect lattice cannot fail in "
        "compression)",
        a.vacancy_fraction));
}

// The search's options, and its iterations printed to `log` (unless --quiet).
lab::AggregateCalibrationOptions aggregate_options(const CalibrateArgs& a, std::FILE* log,
                                                   double E) {
  lab::AggregateCalibrationOptions o;
  o.pixel_m = a.pixel_mm * 1e-3;
  o.thickness_m = a.thickness_mm * 1e-3;
  o.vacancy_fraction = a.vacancy_fraction;
  o.seed = a.seed;
  o.strength_seeds = a.strength_seeds;
  o.ucs = lab_options(a, a.ucs_velocity_mm_s);
  o.brazilian = lab_options(a, a.brazilian_velocity_mm_s);
  o.stiffness.max_iterations = std::max<std::size_t>(a.max_iterations, 2);
  o.strengths.tolerance = a.tolerance;
  o.strengths.max_iterations = a.max_iterations;
  if (!(a.start_shear_ratio >= o.strengths.ratio_min &&
        a.start_shear_ratio <= o.strengths.ratio_max))
    throw std::invalid_argument(fmt::format("--start-shear-ratio is {}, but must be in [{}, {}]",
                                            a.start_shear_ratio, o.strengths.ratio_min,
                                            o.strengths.ratio_max));
  o.strengths.ratio_start = a.start_shear_ratio;
  o.on_stiffness_step = [&a, log, E](const lab::ScaleStep& s) {
    if (!a.quiet)
      fmt::print(log,
                 "stiffness {:2}: kn = ks = {:.5e} N/m -> modulus {:.4g} GPa (target {:.4g}, {})\n",
                 s.iteration, s.parameter, s.response * 1e-9, E * 1e-9, pct(s.relative_error));
    std::fflush(log);
  };
  o.on_strength_step = [&a, log](const lab::StrengthStep& s) {
    if (!a.quiet) {
      const auto& r = s.response;
      fmt::print(
          log,
          "strength  {:2}: n_bond = {:.5g} N, s_bond = {:.5g} N (s/n {:.3f}) -> UCS {:.4g} MPa{} "
          "({}), tensile {:.4g} MPa{} ({})\n",
          s.iteration, s.bond_normal, s.bond_shear, s.bond_shear / s.bond_normal,
          r.compressive * 1e-6, r.compressive_failed ? "" : " [no failure]",
          pct(s.compressive_error), r.tensile * 1e-6, r.tensile_failed ? "" : " [no failure]",
          pct(s.tensile_error));
    }
    std::fflush(log);
  };
  return o;
}

// The relative errors of a calibration's modulus, UCS and tensile strength.
struct AggregateErrors {
  double e, u, t;
};

json aggregate_summary(const CalibrateArgs& a, const lab::AggregateCalibration& c,
                       const lab::AggregateTargets& targets, const std::string& table,
                       const AggregateErrors& err, const std::string& ensemble_note, bool ok,
                       const std::string& preset_name) {
  json stiff = json::array(), str = json::array();
  for (const auto& s : c.stiffness.steps) stiff.push_back(scale_step_json(s));
  for (const auto& s : c.strengths.steps) str.push_back(strength_step_json(s));
  return {
      {"aggregate", a.lab_row},
      {"status", lab::to_string(c.status)},
      {"reason", c.reason},
      {"targets",
       {{"modulus_Pa", targets.modulus},
        {"ucs_Pa", targets.compressive},
        {"tensile_Pa", targets.tensile},
        {"source", table}}},
      {"achieved",
       {{"modulus_Pa", c.modulus}, {"ucs_Pa", c.compressive}, {"tensile_Pa", c.tensile}}},
      {"relative_error", {{"modulus", err.e}, {"ucs", err.u}, {"tensile", err.t}}},
      {"parameters",
       {{"kn_N_per_m", c.materials.phase[0].kn},
        {"ks_N_per_m", c.materials.phase[0].ks},
        {"bond_normal_N", c.materials.contacts[dem::ContactType::aggregate_aggregate].bond_normal},
        {"bond_shear_N", c.materials.contacts[dem::ContactType::aggregate_aggregate].bond_shear},
        {"mineral_grain_size_mm",
         c.materials.mineral_grains ? json(c.materials.mineral_grains->size_mm) : json()},
        {"mineral_grain_bond_factor",
         c.materials.mineral_grains ? json(c.materials.mineral_grains->bond_factor) : json()}}},
      {"stiffness_iterations", stiff},
      {"strength_iterations", str},
      {"specimens",
       {{"modulus", "full square lattice 50 x 50 mm, bonds unbreakable"},
        {"strengths", fmt::format("square lattice with vacancy fraction {}, seed {} (ucs) and {} "
                                  "(brazilian){}",
                                  a.vacancy_fraction, a.seed, a.seed + 1, ensemble_note)}}},
      {"preset", ok ? json(preset_name) : json(nullptr)}};
}

json aggregate_config(const CalibrateArgs& a, const std::string& table,
                      const std::filesystem::path& out) {
  return {{"command", "calibrate aggregate"},
          {"lab_row", a.lab_row},
          {"lab_table", table},
          {"materials", a.materials.empty() ? "built-in aggregate start" : a.materials},
          {"pixel_mm", a.pixel_mm},
          {"thickness_mm", a.thickness_mm},
          {"vacancy_fraction", a.vacancy_fraction},
          {"seed", a.seed},
          {"strength_seeds", a.strength_seeds},
          {"start_shear_ratio", a.start_shear_ratio},
          {"tolerance", a.tolerance},
          {"max_iterations", a.max_iterations},
          {"ucs_velocity_mm_per_s", a.ucs_velocity_mm_s},
          {"brazilian_velocity_mm_per_s", a.brazilian_velocity_mm_s},
          {"max_steps", a.loading.max_steps},
          {"out", out.string()}};
}

// The calibrated preset: the materials with a header saying how they were made, and the record
// of targets and achieved values.
std::string aggregate_preset(const CalibrateArgs& a, const lab::AggregateCalibration& c,
                             const dem::Materials& start, const lab::AggregateTargets& targets,
                             const AggregateErrors& err, const std::string& ensemble_option) {
  std::vector<std::string> header{
      fmt::format(
          "Aggregate {}: calibrated by `mixlab calibrate aggregate --lab-row {} --pixel-mm {} "
          "--vacancy-fraction {} --seed {}{}",
          a.lab_row, a.lab_row, a.pixel_mm, a.vacancy_fraction, a.seed, ensemble_option),
      fmt::format("--ucs-velocity-mm-s {} --brazilian-velocity-mm-s {} --max-steps {}{}`",
                  a.ucs_velocity_mm_s, a.brazilian_velocity_mm_s, a.loading.max_steps,
                  a.materials.empty() ? "" : " --materials " + a.materials),
      "to seed table 3.2 (docs/calibration.md). Forces and stiffnesses belong to the "
      "[calibration]",
      "resolution below; mixlab converts them for other pixel sizes and thicknesses.",
      "Modulus on the full 50 x 50 mm lattice (bonds unbreakable); UCS and Brazilian strength on",
      "square lattices with the vacancy fraction above (a perfect lattice cannot fail in "
      "compression)."};
  if (start.mineral_grains)
    header.push_back(
        fmt::format("Mineral grains from the start file ([mineral_grains], kept by the search): "
                    "{} mm, the AA bonds "
                    "inside a grain x {}.",
                    start.mineral_grains->size_mm, start.mineral_grains->bond_factor));
  const std::vector<std::string> record{
      fmt::format(
          "vacancy_fraction = {}, seed = {}{}", a.vacancy_fraction, a.seed,
          a.strength_seeds > 1 ? fmt::format(", strength_seeds = {}", a.strength_seeds) : ""),
      fmt::format("target_modulus_MPa = {:.6g}, achieved {:.6g} ({})", targets.modulus * 1e-6,
                  c.modulus * 1e-6, pct(err.e)),
      fmt::format("target_ucs_kPa = {:.6g}, achieved {:.6g} ({})", targets.compressive * 1e-3,
                  c.compressive * 1e-3, pct(err.u)),
      fmt::format("target_tensile_kPa = {:.6g}, achieved {:.6g} ({})", targets.tensile * 1e-3,
                  c.tensile * 1e-3, pct(err.t))};
  return preset_text(c.materials, header, record);
}

void run_calibrate_aggregate(const CalibrateArgs& a) {
  check_common(a);
  // Checked before any work; a failed run's files are removed again (appkit/output_folder.h).
  const OutputFolder folder(a.out.empty() ? default_out_dir("calibrate-aggregate")
                                          : std::filesystem::path(a.out));
  check_aggregate_args(a);
  // Named in the outputs only when > 1, so a one-pair run writes the files it always wrote.
  const std::string ensemble_option =
      (a.strength_seeds > 1 ? fmt::format(" --strength-seeds {}", a.strength_seeds) : "") +
      (a.start_shear_ratio != 2.0 ? fmt::format(" --start-shear-ratio {}", a.start_shear_ratio)
                                  : "");
  const std::string ensemble_note =
      a.strength_seeds > 1 ? fmt::format(", strengths the mean over {} core pairs (seeds {} to {})",
                                         a.strength_seeds, a.seed, a.seed + a.strength_seeds - 1)
                           : "";
  const std::string table =
      a.lab_table.empty() ? (data_dir() / "seed-tables" / "table_3_2_aggregate_lab.csv").string()
                          : a.lab_table;
  const std::string opt = "--lab-row";
  lab::AggregateTargets targets;
  targets.modulus = 1e6 * lab_value(table, "aggregate", a.lab_row, "modulus_MPa", opt);
  targets.compressive =
      1e3 * lab_value(table, "aggregate", a.lab_row, "compressive_strength_kPa", opt);
  targets.tensile = 1e3 * lab_value(table, "aggregate", a.lab_row, "tensile_strength_kPa", opt);

  const dem::Materials start =
      a.materials.empty()
          ? lab::seed_aggregate_start()
          : dem::load_materials(resolve_materials(a.materials, a.pixel_mm).string());
  std::FILE* log = log_stream(a);
  const double E = targets.modulus;
  const lab::AggregateCalibrationOptions o = aggregate_options(a, log, E);
  // The start file's mineral grains are kept (the search does not move them).
  const std::string grains_note =
      start.mineral_grains
          ? fmt::format(", mineral grains {} mm with the bonds inside a grain x {}",
                        start.mineral_grains->size_mm, start.mineral_grains->bond_factor)
          : "";
  if (!a.quiet)
    fmt::print(
        log,
        "calibrate aggregate {}: targets modulus {:.4g} GPa, UCS {:.4g} MPa, tensile {:.4g} MPa "
        "(tolerance {} %), {} mm pixels, vacancy fraction {}{}{}\n",
        a.lab_row, E * 1e-9, targets.compressive * 1e-6, targets.tensile * 1e-6,
        100.0 * a.tolerance, a.pixel_mm, a.vacancy_fraction, ensemble_note, grains_note);
  const lab::AggregateCalibration c = lab::calibrate_aggregate(start, targets, o);

  const std::filesystem::path& out = folder.path();
  const bool ok = c.status == lab::SearchStatus::converged;
  const AggregateErrors err{c.modulus / targets.modulus - 1.0,
                            c.compressive / targets.compressive - 1.0,
                            c.tensile / targets.tensile - 1.0};
  const std::string preset_name = "aggregate-" + a.lab_row + ".toml";
  json summary = aggregate_summary(a, c, targets, table, err, ensemble_note, ok, preset_name);
  if (ok)
    write_file_atomic(out / preset_name,
                      aggregate_preset(a, c, start, targets, err, ensemble_option));
  const std::string line = fmt::format(
      "modulus {:.4g} GPa ({}), UCS {:.4g} MPa ({}), tensile {:.4g} MPa ({})", c.modulus * 1e-9,
      pct(err.e), c.compressive * 1e-6, pct(err.u), c.tensile * 1e-6, pct(err.t));
  if (!ok) {
    // The best point, for inspection only: its name and first lines say it is not calibrated.
    const std::string best_name = "aggregate-" + a.lab_row + ".NOT-CALIBRATED.toml";
    summary["best_point_file"] = best_name;
    std::vector<std::string> header{
        fmt::format("NOT CALIBRATED: aggregate {} ({}): {}", a.lab_row, lab::to_string(c.status),
                    c.reason),
        "Best point of `mixlab calibrate aggregate`: " + line + ".",
        fmt::format("Cores: {} mm pixels, vacancy fraction {}, seed {}{} (docs/calibration.md).",
                    a.pixel_mm, a.vacancy_fraction, a.seed, ensemble_note)};
    write_file_atomic(out / best_name, preset_text(c.materials, header, {}));
  }
  write_file_atomic(out / "calibration.json", to_json_text(summary));
  json run = run_info(aggregate_config(a, table, out));
  run["summary"] = summary;
  write_file_atomic(out / "run.json", to_json_text(run));
  if (a.json) fmt::print("{}", to_json_text(summary));
  if (!ok)
    throw std::runtime_error(fmt::format(
        "calibrate aggregate {}: not calibrated ({}): {}; best achieved: {}; no preset written "
        "(details in {}, best point in {})",
        a.lab_row, lab::to_string(c.status), c.reason, line, (out / "calibration.json").string(),
        (out / ("aggregate-" + a.lab_row + ".NOT-CALIBRATED.toml")).string()));
  if (!a.json) fmt::print("calibrated: {}\nwritten to {}\n", line, (out / preset_name).string());
}

// The specimens of calibrate matrix: the synthetic specimen of --specimen-seed and the rasters of
// it and the next --specimen-seeds - 1 seeds.
struct MatrixSpecimens {
  std::string text;   // the first one's --specimen text
  std::string texts;  // all of them, for the notes
  LabSpecimen first;
  std::vector<dem::specimen::Raster> rasters;
};

MatrixSpecimens matrix_specimens(const CalibrateArgs& a, const std::string& gradation) {
  const auto text_of_seed = [&](std::uint64_t seed) { return synthetic_text(a, gradation, seed); };
  const std::string specimen_text = text_of_seed(a.specimen_seed);
  LabSpecimen specimen = make_specimen(specimen_text, lab::LabTest::idt);
  std::vector<dem::specimen::Raster> rasters{specimen.raster};
  for (std::uint64_t k = 1; k < a.specimen_seeds; ++k)
    rasters.push_back(make_specimen(text_of_seed(a.specimen_seed + k), lab::LabTest::idt).raster);
  const std::string specimens_text =
      a.specimen_seeds > 1
          ? fmt::format("{} and seeds {} to {} (the mean strength)", specimen_text,
                        a.specimen_seed + 1, a.specimen_seed + a.specimen_seeds - 1)
          : specimen_text;
  return {specimen_text, specimens_text, std::move(specimen), std::move(rasters)};
}

// The start of the matrix search: the mixture start file at the specimen's resolution with the
// calibrated aggregate of --aggregate-preset.
dem::Materials matrix_start(const CalibrateArgs& a, const std::string& mixture_start,
                            const LabSpecimen& specimen) {
  const double d = specimen.raster.pixel_size_m(), t = a.thickness_mm * 1e-3;
  const dem::Materials mixture = lab::at_resolution(dem::load_materials(mixture_start), d, t);
  const dem::Materials aggregate =
      dem::load_materials(resolve_materials(a.aggregate_preset, a.pixel_mm).string());
  if (!aggregate.pixel_mm)
    throw std::invalid_argument(fmt::format(
        "--aggregate-preset {}: has no [calibration] pixel_mm; give a calibrated aggregate "
        "(mixlab calibrate aggregate)",
        a.aggregate_preset));
  return lab::with_aggregate(mixture, aggregate);
}

// The search's options, and its iterations printed to `log` (unless --quiet).
lab::MatrixCalibrationOptions matrix_options(const CalibrateArgs& a, const dem::Materials& start,
                                             double target, std::FILE* log) {
  lab::MatrixCalibrationOptions o;
  o.thickness_m = a.thickness_mm * 1e-3;
  o.idt = lab_options(a, a.loading.velocity_mm_s);
  o.search.tolerance = a.tolerance;
  o.search.max_iterations = a.max_iterations;
  const auto mm0 = start.contacts[dem::ContactType::matrix_matrix];
  o.on_step = [&a, mm0, target, log](const lab::ScaleStep& s) {
    if (!a.quiet)
      fmt::print(log,
                 "matrix {:2}: factor {:.5g} (MM n_bond {:.5g} N, s_bond {:.5g} N) -> IDT strength "
                 "{:.4g} kPa "
                 "(target {:.4g}, {})\n",
                 s.iteration, s.parameter, mm0.bond_normal * s.parameter,
                 mm0.bond_shear * s.parameter, s.response * 1e-3, target * 1e-3,
                 pct(s.relative_error));
    std::fflush(log);
  };
  return o;
}

json matrix_summary(const CalibrateArgs& a, const lab::MatrixCalibration& c, double target,
                    const std::string& table, const MatrixSpecimens& specimens, bool ok,
                    const std::string& preset_name) {
  json steps = json::array();
  for (const auto& s : c.search.steps) steps.push_back(scale_step_json(s));
  const auto& mm = c.materials.contacts[dem::ContactType::matrix_matrix];
  const auto& am = c.materials.contacts[dem::ContactType::aggregate_matrix];
  return {
      {"aggregate", a.aggregate},
      {"mixture", a.mixture},
      {"status", lab::to_string(c.status)},
      {"reason", c.reason},
      {"target", {{"idt_strength_Pa", target}, {"source", table}}},
      {"achieved", {{"idt_strength_Pa", c.strength}, {"idt_stiffness_N_per_m", c.stiffness}}},
      {"relative_error", c.strength / target - 1.0},
      {"stiffness_note",
       "not matched: table 3.3 gives no mixture stiffness; matrix stiffness as in the start file"},
      {"parameters",
       {{"factor", c.search.parameter},
        {"MM_bond_normal_N", mm.bond_normal},
        {"MM_bond_shear_N", mm.bond_shear},
        {"AM_bond_normal_N", am.bond_normal},
        {"AM_bond_shear_N", am.bond_shear}}},
      {"iterations", steps},
      {"specimen", specimens.first.description},
      {"specimen_seeds", a.specimen_seeds},
      {"specimen_strengths_Pa", c.specimen_strengths},
      {"preset", ok ? json(preset_name) : json(nullptr)}};
}

json matrix_config(const CalibrateArgs& a, const std::string& mixture_start,
                   const std::string& gradation, const std::string& specimen_text,
                   const std::filesystem::path& out) {
  return {{"command", "calibrate matrix"},
          {"mixture", a.mixture},
          {"aggregate", a.aggregate},
          {"aggregate_preset", a.aggregate_preset},
          {"materials", mixture_start},
          {"gradation", gradation},
          {"specimen", specimen_text},
          {"specimen_seeds", a.specimen_seeds},
          {"pixel_mm", a.pixel_mm},
          {"thickness_mm", a.thickness_mm},
          {"tolerance", a.tolerance},
          {"velocity_mm_per_s", a.loading.velocity_mm_s},
          {"fast_velocity_mm_per_s", a.loading.fast_velocity_mm_s},
          {"quiet_steps", a.loading.quiet_steps},
          {"max_steps", a.loading.max_steps},
          {"out", out.string()}};
}

// The calibrated mixture preset: the materials with a header saying how they were made, and the
// record of the target and achieved values.
std::string matrix_preset(const CalibrateArgs& a, const lab::MatrixCalibration& c, double target,
                          const std::string& mixture_start, const std::string& gradation,
                          const std::string& specimens_text) {
  const double err = c.strength / target - 1.0;
  std::vector<std::string> header{
      fmt::format("{} asphalt mixture with {} aggregate: the aggregate from {},", a.mixture,
                  a.aggregate, a.aggregate_preset),
      fmt::format("matrix (MM) and interface (AM) bond strengths calibrated by `mixlab calibrate "
                  "matrix --mixture {}",
                  a.mixture),
      fmt::format("--aggregate {} --aggregate-preset {} --pixel-mm {} --velocity-mm-s {} "
                  "--max-steps {}{}",
                  a.aggregate, a.aggregate_preset, a.pixel_mm, a.loading.velocity_mm_s,
                  a.loading.max_steps,
                  a.loading.fast_velocity_mm_s > 0.0
                      ? fmt::format(" --fast-velocity-mm-s {} --quiet-steps {}",
                                    a.loading.fast_velocity_mm_s, a.loading.quiet_steps)
                      : std::string()),
      fmt::format(
          "--gradation {} --specimen-seed {} --area-fraction {} --void-fraction {} "
          "--thickness-mm {} "
          "--tolerance {}{}{}{}",
          gradation, a.specimen_seed, a.area_fraction, a.void_fraction, a.thickness_mm, a.tolerance,
          a.touch != 0.0 ? fmt::format(" --touch {}", a.touch) : "",
          a.idt_table.empty() ? "" : " --idt-table " + a.idt_table,
          a.specimen_seeds > 1 ? fmt::format(" --specimen-seeds {}", a.specimen_seeds) : ""),
      fmt::format("--materials {}` (the start) to the IDT strength of seed table 3.3 on {}.",
                  mixture_start, specimens_text),
      "Matrix stiffness NOT calibrated (table 3.3 has no stiffness): as in " + mixture_start + "."};
  std::vector<std::string> record{
      fmt::format("target_idt_strength_kPa = {:.6g}, achieved {:.6g} ({})", target * 1e-3,
                  c.strength * 1e-3, pct(err)),
      fmt::format("idt_stiffness_N_per_m achieved = {:.6g} (no lab value to compare)",
                  c.stiffness)};
  if (c.specimen_strengths.size() > 1) {
    std::string each;
    for (double v : c.specimen_strengths)
      each += fmt::format("{}{:.6g}", each.empty() ? "" : ", ", v * 1e-3);
    record.push_back(fmt::format("idt_strength_kPa of each specimen = {}", each));
  }
  return preset_text(c.materials, header, record);
}

void run_calibrate_matrix(const CalibrateArgs& a) {
  check_common(a);
  // Checked before any work; a failed run's files are removed again (appkit/output_folder.h).
  const OutputFolder folder(a.out.empty() ? default_out_dir("calibrate-matrix")
                                          : std::filesystem::path(a.out));
  if (a.mixture.empty() || a.aggregate.empty() || a.aggregate_preset.empty())
    throw std::invalid_argument(
        "calibrate matrix needs --mixture, --aggregate and --aggregate-preset");
  std::string table;
  const double target = mixture_idt_target(a, &table);
  const std::string gradation = mixture_gradation(a);
  const std::string mixture_start =
      a.materials.empty()
          ? (data_dir() / "materials" / "presets" / "mixture-hard_limestone.toml").string()
          : resolve_materials(a.materials, a.pixel_mm).string();
  if (a.specimen_seeds < 1 || a.specimen_seeds > 64)
    throw std::invalid_argument(
        fmt::format("--specimen-seeds is {}, but must be in [1, 64]", a.specimen_seeds));
  const MatrixSpecimens specimens = matrix_specimens(a, gradation);
  const dem::Materials start = matrix_start(a, mixture_start, specimens.first);
  std::FILE* log = log_stream(a);
  const lab::MatrixCalibrationOptions o = matrix_options(a, start, target, log);
  const auto& phases = specimens.first.raster.phases();
  if (!a.quiet)
    fmt::print(
        log,
        "calibrate matrix {} {}: target IDT strength {:.4g} kPa (table 3.3), specimen {}, "
        "{} disks; the matrix stiffness is not matched (table 3.3 gives no mixture stiffness)\n",
        a.aggregate, a.mixture, target * 1e-3, specimens.texts,
        std::count_if(phases.begin(), phases.end(), [](auto p) {
          return p == dem::specimen::Phase::aggregate || p == dem::specimen::Phase::matrix;
        }));
  const lab::MatrixCalibration c = lab::calibrate_matrix(specimens.rasters, start, target, o);

  const std::filesystem::path& out = folder.path();
  const bool ok = c.status == lab::SearchStatus::converged;
  const std::string preset_name = "mixture-" + a.aggregate + "-" + a.mixture + ".toml";
  const json summary = matrix_summary(a, c, target, table, specimens, ok, preset_name);
  if (ok)
    write_file_atomic(out / preset_name,
                      matrix_preset(a, c, target, mixture_start, gradation, specimens.texts));
  write_file_atomic(out / "calibration.json", to_json_text(summary));
  json run = run_info(matrix_config(a, mixture_start, gradation, specimens.text, out));
  run["summary"] = summary;
  write_file_atomic(out / "run.json", to_json_text(run));
  if (a.json) fmt::print("{}", to_json_text(summary));
  const std::string line =
      fmt::format("IDT strength {:.4g} kPa ({}), stiffness {:.4g} kN/mm", c.strength * 1e-3,
                  pct(c.strength / target - 1.0), c.stiffness * 1e-6);
  if (!ok)
    throw std::runtime_error(fmt::format(
        "calibrate matrix {} {}: not calibrated ({}): {}; best achieved: {}; no preset written",
        a.aggregate, a.mixture, lab::to_string(c.status), c.reason, line));
  if (!a.json) fmt::print("calibrated: {}\nwritten to {}\n", line, (out / preset_name).string());
}

// mixlab calibrate cores: the strength cores of one calibration point over several vacancy seeds,
// with optional changes of the levers the strength search does not move (AA friction, the ks/kn
// ratio, the pore size), to measure what UCS/tensile ratio the cores can reach
// (docs/calibration.md "Levers for the UCS/tensile ratio").
struct CoresArgs {
  std::string materials;
  double pixel_mm = 2.0;
  double thickness_mm = 50.0;
  double vacancy_fraction = 0.05;
  int pore_pixels = 1;
  std::vector<std::uint64_t> seeds{1, 2, 3, 4, 5, 6};
  // Each lever is changed only when its option was given (else as in the materials file).
  std::optional<double> friction;           // AA Coulomb coefficient
  std::optional<double> shear_ratio;        // s_bond/n_bond, n_bond kept
  std::optional<double> ks_ratio;           // ks/kn of the aggregate balls, kn kept
  std::optional<double> grain_size_mm;      // [mineral_grains] size_mm (adds the table if absent)
  std::optional<double> grain_bond_factor;  // [mineral_grains] bond_factor
  double ucs_velocity_mm_s = 30.5;
  double brazilian_velocity_mm_s = 51.0;
  LoadingArgs loading;  // --max-steps
  std::string out;
  bool json = false;
};

void check_positive_option(const char* name, double v) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(fmt::format("{} is {}, but must be > 0", name, v));
}

// The options checked before the output folder is made.
void check_cores_args(const CoresArgs& a) {
  check_positive_option("--pixel-mm", a.pixel_mm);
  check_positive_option("--thickness-mm", a.thickness_mm);
  check_positive_option("--ucs-velocity-mm-s", a.ucs_velocity_mm_s);
  check_positive_option("--brazilian-velocity-mm-s", a.brazilian_velocity_mm_s);
  check_loading_args(a.loading);
  if (!(a.vacancy_fraction > 0.0 && a.vacancy_fraction <= 0.5))
    throw std::invalid_argument(fmt::format(
        "--vacancy-fraction is {}, but must be in (0, 0.5] (a perfect lattice cannot fail in "
        "compression)",
        a.vacancy_fraction));
  if (a.pore_pixels < 1 || a.pore_pixels > 8)
    throw std::invalid_argument(
        fmt::format("--pore-pixels is {}, but must be in [1, 8]", a.pore_pixels));
  if (a.seeds.empty()) throw std::invalid_argument("--seeds is empty, but needs at least one seed");
  check_specimen_fits(fmt::format("--pixel-mm {}", a.pixel_mm), dem::specimen::Geometry::rect50,
                      a.pixel_mm * 1e-3, true);
}

// The levers' options.
void check_lever_args(const CoresArgs& a) {
  // Friction may be 0 (no slip resistance); the two ratios must be > 0.
  if (a.friction && !(*a.friction >= 0.0 && std::isfinite(*a.friction)))
    throw std::invalid_argument(fmt::format("--friction is {}, but must be >= 0", *a.friction));
  if (a.shear_ratio) check_positive_option("--shear-ratio", *a.shear_ratio);
  if (a.ks_ratio) check_positive_option("--ks-ratio", *a.ks_ratio);
  // The ranges of the materials file's [mineral_grains] keys (materials.cpp), and at least a pixel.
  if (a.grain_size_mm && !(*a.grain_size_mm >= a.pixel_mm && *a.grain_size_mm <= 100.0))
    throw std::invalid_argument(fmt::format(
        "--grain-size-mm is {}, but must be in [--pixel-mm {}, 100] (a grain of at least one disk)",
        *a.grain_size_mm, a.pixel_mm));
  if (a.grain_bond_factor && !(*a.grain_bond_factor >= 1.0 && *a.grain_bond_factor <= 1e9))
    throw std::invalid_argument(
        fmt::format("--grain-bond-factor is {}, but must be in [1, 1e9]", *a.grain_bond_factor));
}

// --materials at the cores' resolution, with the levers given changed.
dem::Materials cores_materials(const CoresArgs& a) {
  const double d = a.pixel_mm * 1e-3, t = a.thickness_mm * 1e-3;
  dem::Materials m = lab::at_resolution(
      dem::load_materials(resolve_materials(a.materials, a.pixel_mm).string()), d, t);
  if (!m.phase[static_cast<std::size_t>(dem::Phase::aggregate)].present)
    throw std::invalid_argument(
        fmt::format("--materials {}: has no [aggregate] table", a.materials));
  auto& aa = m.contacts[dem::ContactType::aggregate_aggregate];
  if (a.friction) aa.friction = *a.friction;
  if (a.shear_ratio) aa.bond_shear = *a.shear_ratio * aa.bond_normal;
  if (a.ks_ratio) {
    const double kn = m.phase[static_cast<std::size_t>(dem::Phase::aggregate)].kn;
    m = lab::with_phase_stiffness(m, dem::Phase::aggregate, kn, *a.ks_ratio * kn);
  }
  if (a.grain_size_mm || a.grain_bond_factor) {
    if (!m.mineral_grains && !(a.grain_size_mm && a.grain_bond_factor))
      throw std::invalid_argument(
          fmt::format("--materials {} has no [mineral_grains] table: give both --grain-size-mm and "
                      "--grain-bond-factor",
                      a.materials));
    dem::MineralGrains g = m.mineral_grains.value_or(dem::MineralGrains{});
    if (a.grain_size_mm) g.size_mm = *a.grain_size_mm;
    if (a.grain_bond_factor) g.bond_factor = *a.grain_bond_factor;
    m.mineral_grains = g;
  }
  return m;
}

lab::CoreOptions core_options(const CoresArgs& a) {
  lab::CoreOptions o;
  o.pixel_m = a.pixel_mm * 1e-3, o.thickness_m = a.thickness_mm * 1e-3,
  o.vacancy_fraction = a.vacancy_fraction, o.pore_pixels = a.pore_pixels;
  CalibrateArgs la;
  la.loading = a.loading;
  o.ucs = lab_options(la, a.ucs_velocity_mm_s);
  o.brazilian = lab_options(la, a.brazilian_velocity_mm_s);
  return o;
}

// The cores of every seed, each printed to `log` as it finishes; rows gets their JSON.
lab::CoreEnsemble run_cores(const dem::Materials& m, const lab::CoreOptions& o,
                            const std::vector<std::uint64_t>& seeds, std::FILE* log, json& rows) {
  std::vector<lab::CoreStrengths> cores;
  for (const std::uint64_t seed : seeds) {
    const lab::CoreStrengths c = lab::core_strengths(m, o, seed);
    fmt::print(log,
               "seed {:3}: UCS {:.4g} MPa{} (core modulus {:.3g} GPa), tensile {:.4g} MPa{}, ratio "
               "{:.3f}\n",
               seed, c.compressive * 1e-6, c.compressive_failed ? "" : " [no failure]",
               c.core_modulus * 1e-9, c.tensile * 1e-6, c.tensile_failed ? "" : " [no failure]",
               c.compressive / c.tensile);
    std::fflush(log);
    rows.push_back({{"seed", seed},
                    {"ucs_Pa", c.compressive},
                    {"tensile_Pa", c.tensile},
                    {"core_modulus_Pa", c.core_modulus},
                    {"ucs_failed", c.compressive_failed},
                    {"tensile_failed", c.tensile_failed},
                    {"ucs_steps", c.compressive_steps},
                    {"tensile_steps", c.tensile_steps}});
    cores.push_back(c);
  }
  return lab::summarize_cores(std::move(cores));
}

json cores_summary(const CoresArgs& a, const dem::Materials& m, const json& rows,
                   const lab::CoreEnsemble& e) {
  const auto& aa = m.contacts[dem::ContactType::aggregate_aggregate];
  const auto& pa = m.phase[static_cast<std::size_t>(dem::Phase::aggregate)];
  return {{"materials", a.materials},
          {"levers",
           {{"friction_coefficient", aa.friction},
            {"bond_normal_N", aa.bond_normal},
            {"bond_shear_N", aa.bond_shear},
            {"ks_over_kn", pa.ks / pa.kn},
            {"vacancy_fraction", a.vacancy_fraction},
            {"pore_pixels", a.pore_pixels},
            {"pixel_mm", a.pixel_mm},
            {"mineral_grain_size_mm", m.mineral_grains ? json(m.mineral_grains->size_mm) : json()},
            {"mineral_grain_bond_factor",
             m.mineral_grains ? json(m.mineral_grains->bond_factor) : json()}}},
          {"cores", rows},
          {"mean_ucs_Pa", e.mean_compressive},
          {"mean_tensile_Pa", e.mean_tensile},
          {"ratio_of_means", e.ratio_of_means},
          {"ratio_min", e.ratio_min},
          {"ratio_max", e.ratio_max},
          {"unfailed", e.unfailed}};
}

void write_cores(const CoresArgs& a, const json& summary) {
  const std::filesystem::path out(a.out);
  json config{{"command", "calibrate cores"},
              {"materials", a.materials},
              {"pixel_mm", a.pixel_mm},
              {"thickness_mm", a.thickness_mm},
              {"vacancy_fraction", a.vacancy_fraction},
              {"pore_pixels", a.pore_pixels},
              {"seeds", a.seeds},
              {"friction", a.friction ? json(*a.friction) : json(nullptr)},
              {"shear_ratio", a.shear_ratio ? json(*a.shear_ratio) : json(nullptr)},
              {"ks_ratio", a.ks_ratio ? json(*a.ks_ratio) : json(nullptr)},
              {"ucs_velocity_mm_per_s", a.ucs_velocity_mm_s},
              {"brazilian_velocity_mm_per_s", a.brazilian_velocity_mm_s},
              {"max_steps", a.loading.max_steps}};
  write_file_atomic(out / "cores.json", to_json_text(summary));
  json run = run_info(config);
  run["summary"] = summary;
  write_file_atomic(out / "run.json", to_json_text(run));
}

void run_calibrate_cores(const CoresArgs& a) {
  check_cores_args(a);
  // Checked before any work; a failed run's files are removed again (appkit/output_folder.h).
  std::optional<OutputFolder> folder;
  if (!a.out.empty()) folder.emplace(a.out);
  check_lever_args(a);
  const dem::Materials m = cores_materials(a);
  const lab::CoreOptions o = core_options(a);

  std::FILE* log = a.json ? stderr : stdout;
  const auto& aa = m.contacts[dem::ContactType::aggregate_aggregate];
  const auto& pa = m.phase[static_cast<std::size_t>(dem::Phase::aggregate)];
  const std::string grains =
      m.mineral_grains ? fmt::format(", mineral grains {} mm (bonds inside x {})",
                                     m.mineral_grains->size_mm, m.mineral_grains->bond_factor)
                       : std::string();
  fmt::print(
      log,
      "cores of {}: AA friction {}, n_bond {:.5g} N, s_bond {:.5g} N (s/n {:.3g}), ks/kn {:.3g}, "
      "{} mm pixels, vacancy fraction {}, pores {} x {}{}\n",
      a.materials, aa.friction, aa.bond_normal, aa.bond_shear, aa.bond_shear / aa.bond_normal,
      pa.ks / pa.kn, a.pixel_mm, a.vacancy_fraction, a.pore_pixels, a.pore_pixels, grains);
  json rows = json::array();
  const lab::CoreEnsemble e = run_cores(m, o, a.seeds, log, rows);
  const json summary = cores_summary(a, m, rows, e);
  fmt::print(
      log,
      "ensemble of {}: mean UCS {:.4g} MPa, mean tensile {:.4g} MPa, UCS/tensile {:.3f} "
      "(per seed {:.3f} to {:.3f}){}\n",
      e.cores.size(), e.mean_compressive * 1e-6, e.mean_tensile * 1e-6, e.ratio_of_means,
      e.ratio_min, e.ratio_max,
      e.unfailed ? fmt::format("; {} seed(s) with a test that did not fail", e.unfailed) : "");
  if (!a.out.empty()) write_cores(a, summary);
  if (a.json) fmt::print("{}", to_json_text(summary));
}

// mixlab calibrate particle: an aggregate preset in the particle convention (ParticleArgs in
// cmd_lab_calibrate.h), written as aggregate-<row>-<tag>.toml.
void run_calibrate_particle(const ParticleArgs& a) {
  if (a.tag.empty() || a.tag.find_first_not_of("abcdefghijklmnopqrstuvwxyz") != std::string::npos ||
      (a.multiple != 1.0) == (a.tag == "particle"))
    throw std::invalid_argument(fmt::format(
        "--tag is '{}': lower-case letters, 'particle' exactly when --multiple is 1 (it is {})",
        a.tag, a.multiple));
  const ParticleAggregate p = particle_aggregate(a);
  const dem::Materials& m = p.materials;
  const double load_N = p.crushing_load_N, core_tensile = p.core_tensile_Pa;
  const double particle_tensile = p.particle_tensile_Pa, factor = p.strength_factor;
  const double stiffness = p.stiffness_factor;
  const std::string& reference_file = p.reference_file;
  const auto& aa = m.contacts[dem::ContactType::aggregate_aggregate];
  const std::vector<std::string> header{
      fmt::format(
          "Aggregate {} in the {} convention (docs/mixture-model.md), made by `mixlab "
          "calibrate particle --lab-row {} --reference-preset {} --reference-row {} "
          "--pixel-mm {} --particle-size-mm {}{}`.",
          a.lab_row, a.tag, a.lab_row, a.reference_preset, a.reference_row, a.pixel_mm,
          a.particle_size_mm,
          a.multiple != 1.0 ? fmt::format(" --multiple {} --tag {}", a.multiple, a.tag) : ""),
      fmt::format(
          "Tensile strength {} x F / d^2 = {} x {} N / ({:.4g} mm)^2 = {:.4g} MPa (seed table 5.4 "
          "mean crushing load); the reference's cores: {:.4g} MPa (table 3.2).",
          a.multiple, a.multiple, load_N, a.particle_size_mm, particle_tensile * 1e-6,
          core_tensile * 1e-6),
      fmt::format("AA bonds = the reference's x {:.6g}; stiffness = the reference's x {:.6g} ({}).",
                  factor, stiffness,
                  stiffness != 1.0 || p.row_has_modulus
                      ? "table 3.2 modulus ratio"
                      : "no modulus in table 3.2: the reference's"),
      "Rock cores of this file are NOT at table 3.2's strengths: this convention matches the "
      "single-particle test instead."};
  const std::filesystem::path out =
      a.out.empty() ? default_out_dir("calibrate-particle") : std::filesystem::path(a.out);
  const std::string name = "aggregate-" + a.lab_row + "-" + a.tag + ".toml";
  write_file_atomic(
      out / name,
      preset_text(
          m, header,
          {fmt::format("target_particle_tensile_kPa = {:.6g} ({} x F / d^2, by construction)",
                       particle_tensile * 1e-3, a.multiple)}));
  json summary{{"aggregate", a.lab_row},
               {"convention", a.tag},
               {"multiple", a.multiple},
               {"reference", {{"preset", reference_file}, {"row", a.reference_row}}},
               {"crushing_load_N", load_N},
               {"particle_size_mm", a.particle_size_mm},
               {"particle_tensile_Pa", particle_tensile},
               {"reference_core_tensile_Pa", core_tensile},
               {"strength_factor", factor},
               {"stiffness_factor", stiffness},
               {"bond_normal_N", aa.bond_normal},
               {"bond_shear_N", aa.bond_shear},
               {"pixel_mm", m.pixel_mm.value_or(0.0)},
               {"preset", name}};
  write_file_atomic(out / "calibration.json", to_json_text(summary));
  if (a.json) {
    fmt::print("{}", to_json_text(summary));
  } else {
    fmt::print(
        "calibrate particle {}: F / d^2 = {:.4g} MPa against the reference's cores {:.4g} MPa: "
        "AA bonds x {:.4g} -> n_bond {:.1f} N, s_bond {:.1f} N; stiffness x {:.4g}; written to "
        "{}\n",
        a.lab_row, particle_tensile * 1e-6, core_tensile * 1e-6, factor, aa.bond_normal,
        aa.bond_shear, stiffness, (out / name).string());
  }
}

// mixlab calibrate aggregate.
void add_calibrate_aggregate(CLI::App* cal) {
  auto ag = std::make_shared<CalibrateArgs>();
  CLI::App* c = cal->add_subcommand("aggregate",
                                    "aggregate stiffness and bond strengths from a table 3.2 row");
  c->add_option("--lab-row", ag->lab_row, "aggregate row of the lab table (e.g. hard_limestone)")
      ->required();
  c->add_option("--lab-table", ag->lab_table,
                "lab table (default data/seed-tables/table_3_2_aggregate_lab.csv)")
      ->check(CLI::ExistingFile);
  c->add_option("--materials", ag->materials,
                "start materials: a TOML file or a preset name (default: built in, seed values)");
  c->add_option("--vacancy-fraction", ag->vacancy_fraction, "vacant pixels of the strength cores")
      ->capture_default_str();
  c->add_option("--seed", ag->seed, "seed of the vacancies")->capture_default_str();
  c->add_option(
       "--strength-seeds", ag->strength_seeds,
       "core pairs per strength evaluation, seeds --seed onwards; their mean strengths are fitted")
      ->capture_default_str();
  c->add_option("--start-shear-ratio", ag->start_shear_ratio,
                "s_bond/n_bond of the first strength evaluation, in [1, 16]")
      ->capture_default_str();
  c->add_option("--ucs-velocity-mm-s", ag->ucs_velocity_mm_s, "platen velocity of the UCS runs")
      ->capture_default_str();
  c->add_option("--brazilian-velocity-mm-s", ag->brazilian_velocity_mm_s,
                "platen velocity of the Brazilian runs")
      ->capture_default_str();
  add_common_options(c, *ag);
  c->callback([ag] { run_calibrate_aggregate(*ag); });
}

// mixlab calibrate particle.
void add_calibrate_particle(CLI::App* cal) {
  auto pa = std::make_shared<ParticleArgs>();
  CLI::App* pc = cal->add_subcommand(
      "particle",
      "an aggregate preset in the particle convention (single-particle strength, table 5.4)");
  pc->add_option("--lab-row", pa->lab_row, "aggregate row of table 5.4 (e.g. soft_limestone)")
      ->required();
  pc->add_option("--reference-preset", pa->reference_preset,
                 "core-calibrated aggregate preset (name or file) whose lattice law is kept")
      ->capture_default_str();
  pc->add_option("--reference-row", pa->reference_row, "its row of table 3.2")
      ->capture_default_str();
  pc->add_option("--pixel-mm", pa->pixel_mm, "pixel size at which a preset name resolves")
      ->capture_default_str();
  pc->add_option(
        "--particle-table", pa->particle_table,
        "single-particle table (default data/seed-tables/table_5_4_single_particle_strength.csv)")
      ->check(CLI::ExistingFile);
  pc->add_option("--lab-table", pa->lab_table,
                 "core table (default data/seed-tables/table_3_2_aggregate_lab.csv)")
      ->check(CLI::ExistingFile);
  pc->add_option("--multiple", pa->multiple, "tensile strength = this x F / d^2")
      ->capture_default_str();
  pc->add_option("--tag", pa->tag,
                 "the convention's name in the preset's file name (with --multiple)")
      ->capture_default_str();
  pc->add_option("--particle-size-mm", pa->particle_size_mm, "size d of the crushed particles")
      ->capture_default_str();
  pc->add_option("--out", pa->out, "output folder (default out/calibrate-particle-<timestamp>)");
  pc->add_flag("--json", pa->json, "print the result as JSON on stdout");
  pc->callback([pa] { run_calibrate_particle(*pa); });
}

// mixlab calibrate matrix.
void add_calibrate_matrix(CLI::App* cal) {
  auto mx = std::make_shared<CalibrateArgs>();
  CLI::App* m = cal->add_subcommand(
      "matrix", "matrix and interface bond strengths from the mixture IDT (table 3.3)");
  m->add_option("--mixture", mx->mixture, "mixture of table 3.3 (e.g. Superpave-C)")->required();
  m->add_option("--aggregate", mx->aggregate, "aggregate of table 3.3 (e.g. hard_limestone)")
      ->required();
  m->add_option(
       "--aggregate-preset", mx->aggregate_preset,
       "calibrated aggregate: a TOML file or a preset name (e.g. aggregate-hard_limestone)")
      ->required();
  m->add_option("--materials", mx->materials,
                "mixture start (matrix, interface, wall): a TOML file or a preset name (default "
                "presets/mixture-hard_limestone.toml)");
  add_specimen_options(m, *mx);
  m->add_option("--specimen-seeds", mx->specimen_seeds,
                "specimens per evaluation, seeds --specimen-seed and the next ones; their mean IDT "
                "strength is matched")
      ->capture_default_str();
  add_loading_options(*m, mx->loading, loading_quiet_interval);
  add_common_options(m, *mx);
  m->callback([mx] { run_calibrate_matrix(*mx); });
}

// mixlab calibrate cores.
void add_calibrate_cores(CLI::App* cal) {
  auto co = std::make_shared<CoresArgs>();
  CLI::App* k = cal->add_subcommand(
      "cores", "UCS/tensile of the strength cores over several vacancy seeds (measure a lever)");
  k->add_option("--materials", co->materials, "aggregate materials: a TOML file or a preset name")
      ->required();
  k->add_option("--pixel-mm", co->pixel_mm, "disk diameter of the cores")->capture_default_str();
  k->add_option("--thickness-mm", co->thickness_mm, "out-of-plane thickness")
      ->capture_default_str();
  k->add_option("--vacancy-fraction", co->vacancy_fraction, "vacant pixels of the cores")
      ->capture_default_str();
  k->add_option("--pore-pixels", co->pore_pixels, "vacancies as k x k pores")
      ->capture_default_str();
  // CLI11 converts an empty value ("--seeds ''") to seed 0 without complaint: refuse it. (Between
  // delimiters, as in "1,,2", CLI11 drops the empty item itself: seeds 1 and 2.)
  const CLI::Validator no_empty_item(
      [](std::string& item) { return item.empty() ? std::string("an empty seed") : std::string(); },
      "SEED");
  k->add_option("--seeds", co->seeds, "vacancy seeds, comma separated (Brazilian core: seed + 1)")
      ->delimiter(',')
      ->check(no_empty_item)
      ->capture_default_str();
  // Plain doubles for CLI11; copied into the optionals only when given.
  auto given = std::make_shared<std::array<double, 5>>();
  CLI::Option* friction =
      k->add_option("--friction", (*given)[0], "AA friction coefficient (default: the file's)");
  CLI::Option* shear = k->add_option("--shear-ratio", (*given)[1],
                                     "s_bond/n_bond, n_bond kept (default: the file's)");
  CLI::Option* ks =
      k->add_option("--ks-ratio", (*given)[2], "aggregate ks/kn, kn kept (default: the file's)");
  CLI::Option* grain_size = k->add_option(
      "--grain-size-mm", (*given)[3], "mineral grain size (default: the file's [mineral_grains])");
  CLI::Option* grain_factor = k->add_option("--grain-bond-factor", (*given)[4],
                                            "AA bonds inside a mineral grain: strengths x this");
  k->add_option("--ucs-velocity-mm-s", co->ucs_velocity_mm_s, "platen velocity of the UCS runs")
      ->capture_default_str();
  k->add_option("--brazilian-velocity-mm-s", co->brazilian_velocity_mm_s,
                "platen velocity of the Brazilian runs")
      ->capture_default_str();
  add_loading_options(*k, co->loading, loading_max_steps);
  k->add_option("--out", co->out, "write cores.json and run.json to this folder");
  k->add_flag("--json", co->json, "print the result as JSON on stdout (lines go to stderr)");
  k->callback([co, given, friction, shear, ks, grain_size, grain_factor] {
    if (friction->count() > 0) co->friction = (*given)[0];
    if (shear->count() > 0) co->shear_ratio = (*given)[1];
    if (ks->count() > 0) co->ks_ratio = (*given)[2];
    if (grain_size->count() > 0) co->grain_size_mm = (*given)[3];
    if (grain_factor->count() > 0) co->grain_bond_factor = (*given)[4];
    run_calibrate_cores(*co);
  });
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  CLI::App* cal = app.add_subcommand(
      "calibrate", "calibrate micro-parameters to lab results (seed chapter III)");
  cal->require_subcommand(1);

  add_calibrate_aggregate(cal);
  add_calibrate_particle(cal);
  add_calibrate_matrix(cal);
  add_calibrate_cores(cal);

  calibrate::add_calibrate_shares_command(*cal);
}

}  // namespace mixlab::apps
