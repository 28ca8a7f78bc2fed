#pragma once
// What the calibrate subcommands share (apps/cmd_lab_calibrate.cpp: aggregate, matrix, cores,
// particle; apps/cmd_calibrate_shares.cpp: shares): the options of the mixture calibrations, the
// lab-table look-ups, the particle-convention aggregate and the preset text.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "appkit/loading_options.h"
#include "mixlab/dem/lab/calibration.h"
#include "mixlab/dem/lab/protocol.h"
#include "mixlab/dem/materials.h"

namespace mixlab::apps::calibrate {

/// The calibrations' loading: LabOptions' but for the rate of the mixture calibrations' IDT runs.
inline LoadingArgs calibration_loading() {
  LoadingArgs l;
  // 3.125 mm/s: where the 2 mm Superpave-C IDT peak has converged on flat strips (docs/lab.md,
  // "Rate studies": 6.56 kN at 3.125 and 1.5625 mm/s; 50 mm/s is 32 % above it), and the
  // rate the shipped mixture preset was calibrated at.
  l.velocity_mm_s = 3.125;
  return l;
}

struct CalibrateArgs {
  std::string lab_row;
  std::string lab_table;
  std::string materials;
  double pixel_mm = 1.0;
  double thickness_mm = 50.0;
  double vacancy_fraction = 0.05;
  std::uint64_t seed = 1;
  std::size_t strength_seeds = 1;  // core pairs per strength evaluation (seeds seed, seed + 1, ...)
  double start_shear_ratio = 2.0;  // s/n at the first strength evaluation
  double tolerance = 0.02;
  std::size_t max_iterations = 12;
  double ucs_velocity_mm_s = 30.5;        // seed figure 3.2a
  double brazilian_velocity_mm_s = 51.0;  // seed figure 3.2b
  // matrix
  std::string mixture;
  std::string aggregate;
  std::string aggregate_preset;
  std::string gradation;
  std::string idt_table;
  // The IDT runs of the mixture calibrations (--velocity-mm-s, --fast-velocity-mm-s,
  // --quiet-steps) and every virtual test's step budget (--max-steps); the UCS and Brazilian runs
  // take their velocities above.
  LoadingArgs loading = calibration_loading();
  std::uint64_t specimen_seed = 7;
  std::size_t specimen_seeds = 1;  // IDT specimens per evaluation (seeds specimen_seed, + 1, ...)
  double area_fraction = 0.45;     // of the synthetic specimen (data/gradations/volumetrics.csv)
  double void_fraction = 0.0;      // air voids of the synthetic specimen
  double touch = 0.0;              // share of grains slid into stone-on-stone contact (synthetic.h)
  std::string out;
  bool json = false;
  bool quiet = false;
};

/// Refuses (std::invalid_argument) a pixel, thickness, tolerance, iteration budget, velocity or
/// loading option (check_loading_args) out of range, and a 100 mm IDT disk too large for the
/// limits.
void check_common(const CalibrateArgs& a);

/// The number in column `column` of the row `row` of `table` (key column `key_column`); a missing
/// value is std::invalid_argument naming `option`, the table, the row's note and the rows that have
/// values.
double lab_value(const std::string& table, const std::string& key_column, const std::string& row,
                 const std::string& column, const std::string& option);

/// The IDT strength (Pa) of the (--aggregate, --mixture) row of table 3.3 (--idt-table); the
/// table's path in *table. std::invalid_argument listing the aggregate's mixtures otherwise.
double mixture_idt_target(const CalibrateArgs& a, std::string* table);

/// --gradation, or data/gradations/<mixture>.csv; std::invalid_argument when it does not exist.
std::string mixture_gradation(const CalibrateArgs& a);

/// The synthetic --specimen text of the mixture calibrations for `seed` (the area and void
/// fractions and touch named only when not the defaults, so a default calibration names the same
/// specimen as before).
std::string synthetic_text(const CalibrateArgs& a, const std::string& gradation,
                           std::uint64_t seed);

/// The loading of a calibration's virtual test at `velocity_mm_s`: a.loading's otherwise, without
/// the stage re-run.
dem::lab::LabOptions lab_options(const CalibrateArgs& a, double velocity_mm_s);
nlohmann::json scale_step_json(const dem::lab::ScaleStep& s);
std::string pct(double relative_error);         // "+1.75 %"
std::FILE* log_stream(const CalibrateArgs& a);  // stderr with --json, else stdout

/// The materials text with the calibration record appended to its [calibration] table as comments
/// (the materials reader accepts only pixel_mm and thickness_mm there; calibration.json has the
/// full record).
std::string preset_text(const dem::Materials& m, const std::vector<std::string>& header,
                        const std::vector<std::string>& record);

/// --pixel-mm, --thickness-mm, --tolerance, --max-iterations, --max-steps, --out, --json, --quiet.
void add_common_options(CLI::App* c, CalibrateArgs& a);
/// The specimen and IDT options of the mixture calibrations: --gradation, --idt-table,
/// --specimen-seed, --area-fraction, --touch, --void-fraction, --velocity-mm-s (of a.loading).
void add_specimen_options(CLI::App* c, CalibrateArgs& a);

// The particle convention (docs/mixture-model.md): the lattice law (stiffness per modulus,
// shear/normal bond ratio, bonds per MPa of tensile strength) is that of a core-calibrated
// reference aggregate; the row's AA bonds are the reference's x multiple x sigma_p(row) /
// sigma_core(reference) (lab::with_particle_strength, sigma_p = F / d^2 of the row's
// single-particle crushing load, table 5.4) and its stiffnesses the reference's x E(row) /
// E(reference) (table 3.2; kept where the row has no modulus, as gravel).
struct ParticleArgs {
  std::string lab_row;
  std::string reference_preset = "aggregate-hard_limestone";
  std::string reference_row = "hard_limestone";
  double pixel_mm = 2.0;       // resolves a preset name; a file is used at its own resolution
  std::string particle_table;  // default data/seed-tables/table_5_4_single_particle_strength.csv
  std::string lab_table;       // default data/seed-tables/table_3_2_aggregate_lab.csv
  // The seed's particles pass the 1/2 in. (12.5 mm) sieve and are retained on the 3/8 in.
  // (9.5 mm) one; their size is taken as the geometric mean of the two, 10.9 mm.
  double particle_size_mm = 10.897247358851684;
  // The aggregate's tensile strength is multiple x F / d^2; a preset made with multiple != 1 is a
  // convention of its own, named by `tag` ("shares": the multiple fitted to the seed's crack
  // shares).
  double multiple = 1.0;
  std::string tag = "particle";
  std::string out;
  bool json = false;
};

/// The aggregate of a particle-convention calibration and what it was made from.
struct ParticleAggregate {
  dem::Materials materials;          // the aggregate at the reference's resolution
  std::string reference_file;        // the reference preset resolved
  double crushing_load_N = 0.0;      // F, table 5.4
  double particle_tensile_Pa = 0.0;  // multiple x F / d^2
  double core_tensile_Pa = 0.0;      // the reference row's tensile strength, table 3.2
  double strength_factor = 0.0;      // AA bonds = the reference's x this
  double stiffness_factor = 1.0;     // stiffnesses = the reference's x this
  bool row_has_modulus = false;      // table 3.2 has a modulus for the row
};

/// The aggregate of `calibrate particle` (std::invalid_argument for a row the tables lack or a
/// multiple not > 0). `calibrate particle` writes it; `calibrate shares` uses it for each k.
ParticleAggregate particle_aggregate(const ParticleArgs& a);

/// mixlab calibrate shares (apps/cmd_calibrate_shares.cpp).
void add_calibrate_shares_command(CLI::App& calibrate);

}  // namespace mixlab::apps::calibrate
