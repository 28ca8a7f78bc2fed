// mixlab dem ucs: the engine-level check of the square lattice between platens: its modulus against
// Kn/t (docs/design.md "Analytic checks"). It runs the lab's UCS protocol (dem::lab::run_lab_test,
// dem/include/mixlab/dem/lab/protocol.h), the one `mixlab lab ucs` runs: its platens, loading, stop
// rule, modulus and checkpoints. What is its own: the lattice is built with the materials as given
// (no conversion to the specimen's resolution, so Kn is the file's and expected_modulus_Pa is
// exactly Kn/t), the run is also ended at --max-strain-percent of the height (a perfect lattice
// does not fail), there is no stage re-run, and the report is the modulus against Kn/t.
//
//   mixlab dem ucs --specimen lattice:nx=20,ny=20,pixel_mm=1 --materials
//   data/materials/lattice.toml
//
// The top platen moves down at --velocity-mm-s, the bottom one is fixed. The run stops when the
// lab's stop rule sees the post-peak drop (failed: true) or the platens have closed by
// --max-strain-percent of the height. modulus_Pa is the lab's: the least-squares slope of the load
// against the platen closing between 10 % and 50 % of the peak on the rising branch, times
// H / (W t). The records are the lab's LoadPoints, written as the lab's force_displacement.csv (the
// engine's timeseries.csv has energies that the protocol does not record).
//
// Checkpoints (docs/reliability.md): --checkpoint-every N and/or --checkpoint-seconds S write
// --out DIR/checkpoint-<step>.bin (the lab's LabCheckpoints); --resume DIR continues the newest
// accepted one (the same command line plus --resume), and its outputs are the same bytes as an
// uninterrupted run's (run.json's wall_s and run-info times aside). SIGINT or SIGTERM during a
// checkpointed run stops it after one final checkpoint.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "appkit/atomic_file.h"
#include "appkit/lattice_spec.h"
#include "appkit/loading_options.h"
#include "appkit/output_folder.h"
#include "appkit/plot.h"
#include "appkit/presets.h"
#include "appkit/run_info.h"
#include "appkit/stop_signals.h"
#include "cmd_lab_shared.h"
#include "commands.h"
#include "mixlab/dem/lab/protocol.h"
#include "mixlab/dem/lab/specimen_model.h"
#include "mixlab/dem/lattice.h"
#include "mixlab/dem/materials.h"
#include "mixlab/dem/output.h"
#include "mixlab/dem/version.h"

namespace mixlab::apps {
namespace {

namespace lab = mixlab::dem::lab;

// The platen velocity of the lattice check: 20 mm/s, its documented rate (docs/dem.md); the
// group's other values are the lab's.
LoadingArgs ucs_loading() {
  LoadingArgs a;
  a.velocity_mm_s = 20.0;
  return a;
}

struct UcsOptions {
  std::string specimen;
  std::string materials;
  LoadingArgs loading = ucs_loading();  // --velocity-mm-s, --damping, --record-every
  double max_strain_percent = 2.0;
  double thickness_mm = 0.0;  // 0 = from the materials file's [calibration], else 50 mm
  bool json = false;
  std::string out;
  std::size_t checkpoint_every = 0;  // steps; 0 = no checkpoints by step count
  double checkpoint_seconds = 0.0;   // wall-clock seconds; 0 = none by time
  std::string resume;                // folder whose newest checkpoint to continue
};

void check_ucs_options(const UcsOptions& o) {
  check_loading_args(o.loading);
  if (!(o.max_strain_percent > 0.0 && o.max_strain_percent <= 50.0))
    throw std::invalid_argument(
        fmt::format("--max-strain-percent is {}, but must be in (0, 50]", o.max_strain_percent));
  if (o.thickness_mm < 0.0 || !std::isfinite(o.thickness_mm))
    throw std::invalid_argument(
        fmt::format("--thickness-mm is {}, but must be > 0", o.thickness_mm));
  if (!(o.checkpoint_seconds >= 0.0) || !std::isfinite(o.checkpoint_seconds))
    throw std::invalid_argument(
        fmt::format("--checkpoint-seconds is {}, but must be >= 0", o.checkpoint_seconds));
  const bool checkpointing = o.checkpoint_every > 0 || o.checkpoint_seconds > 0.0;
  if (checkpointing && o.out.empty() && o.resume.empty())
    throw std::invalid_argument(
        "--checkpoint-every/--checkpoint-seconds need --out DIR (the checkpoints go there)");
}

// Whether the specimen matches the materials' [calibration]; printed as a note when it does not.
std::string calibration_note(const dem::Materials& mat, double pixel_mm, double thickness_mm) {
  std::string note = "materials give no [calibration]; force values used as given";
  if (mat.pixel_mm || mat.thickness_mm) {
    const bool same =
        (!mat.pixel_mm || std::abs(*mat.pixel_mm - pixel_mm) <= 1e-9 * pixel_mm) &&
        (!mat.thickness_mm || std::abs(*mat.thickness_mm - thickness_mm) <= 1e-9 * thickness_mm);
    note = same ? "specimen matches the materials' calibration"
                : fmt::format(
                      "materials calibrated at pixel {} mm, thickness {} mm; this "
                      "specimen has {} mm, {} mm; force values used as given",
                      mat.pixel_mm.value_or(pixel_mm), mat.thickness_mm.value_or(thickness_mm),
                      pixel_mm, thickness_mm);
    if (!same) fmt::print(stderr, "mixlab: note: {}\n", note);
  }
  return note;
}

// The lattice with its platens, ready for the protocol.
struct UcsSetup {
  dem::LatticeSpec spec;
  dem::Materials materials;  // as given
  double thickness_mm = 0.0;
  std::string calibration;           // calibration_note
  dem::Model model;                  // centred on the origin, with the lab's loading walls
  double height = 0.0, width = 0.0;  // m
  double expected_modulus = 0.0;     // Pa, Kn/t
};

// The lab's lattice specimen (lab::uniform_raster, the model `lab ucs --specimen lattice:...`
// builds) from the materials as given, and the lab's UCS platens.
UcsSetup ucs_setup(const UcsOptions& o) {
  UcsSetup s;
  s.spec = parse_lattice_spec("--specimen", o.specimen);
  const double pixel_mm = s.spec.spacing * 1e3;
  s.materials = dem::load_materials(resolve_materials(o.materials, pixel_mm).string());
  s.thickness_mm = o.thickness_mm > 0.0 ? o.thickness_mm : s.materials.thickness_mm.value_or(50.0);
  s.spec.thickness = s.thickness_mm * 1e-3;
  s.calibration = calibration_note(s.materials, pixel_mm, s.thickness_mm);
  const bool aggregate = s.spec.phase == dem::Phase::aggregate;
  const auto raster = lab::uniform_raster(
      static_cast<int>(s.spec.nx), static_cast<int>(s.spec.ny), s.spec.spacing,
      aggregate ? dem::specimen::Phase::aggregate : dem::specimen::Phase::matrix);
  lab::SpecimenModelOptions mo;
  mo.thickness_m = s.spec.thickness;
  s.model = lab::specimen_model(raster, s.materials, mo);
  lab::add_loading_walls(s.model, lab::LabTest::ucs, s.materials);
  s.height = static_cast<double>(s.spec.ny) * s.spec.spacing;
  s.width = static_cast<double>(s.spec.nx) * s.spec.spacing;
  const dem::ContactType type = dem::ball_ball_type(s.spec.phase, s.spec.phase);
  s.expected_modulus = s.materials.contacts[type].kn / s.spec.thickness;
  return s;
}

// The lab's loading options for the command's: its velocity, damping and record spacing, the
// lab's stop rule, and the displacement stop at --max-strain-percent of the height, which ends
// every run (the platen moves at the velocity at every step), so max_steps does not bound it.
lab::LabOptions ucs_lab_options(const UcsOptions& o, const UcsSetup& s, const std::string& out) {
  lab::LabOptions lo = to_lab_options(o.loading);
  lo.max_displacement = o.max_strain_percent * 1e-2 * s.height;
  lo.max_steps = std::numeric_limits<std::size_t>::max();
  lo.stage_snapshots = false;
  if (o.checkpoint_every > 0 || o.checkpoint_seconds > 0.0 || !o.resume.empty()) {
    lab::LabCheckpoints& ck = lo.checkpoints;
    ck.dir = out;
    ck.every_steps = o.checkpoint_every;
    ck.every_seconds = o.checkpoint_seconds;
    ck.resume = o.resume;
    // The model options the model hash covers only as "another model"; the loading options the
    // library stores and checks itself.
    ck.context =
        fmt::format("mixlab dem ucs: specimen={} thickness_mm={}", o.specimen, s.thickness_mm);
    ck.stop = [] { return stop_signal() != 0; };
  }
  return lo;
}

// The protocol's run, resumed with --resume; refuses a run stopped by a signal.
lab::LabResult run_protocol(const UcsSetup& s, const lab::LabOptions& lo, const std::string& out) {
  std::optional<StopSignals> signals;
  if (lo.checkpoints.stop) signals.emplace();
  lab::LabResult r = lab::run_lab_test(s.model, lab::LabTest::ucs, s.height, s.width, lo);
  if (!r.resume_note.empty())
    fmt::print(stderr, "mixlab: note: {}; resumed from the previous checkpoint {}\n", r.resume_note,
               r.resumed_from.string());
  if (r.paused)
    throw std::runtime_error(fmt::format(
        "dem ucs: stopped by signal {} at step {} after writing {}; continue with the same "
        "command and --resume {}",
        stop_signal(), r.steps, r.last_checkpoint.string(), out));
  if (!std::isfinite(r.modulus))
    throw std::runtime_error(
        "dem ucs: fewer than 2 records between 10 % and 50 % of the peak load; lower "
        "--record-every or --velocity-mm-s, or raise --max-strain-percent");
  return r;
}

void write_stress_strain_figure(const std::filesystem::path& dir, const UcsSetup& s,
                                const lab::LabResult& r) {
  Figure fig;
  fig.title =
      fmt::format("lattice UCS {} x {}, pixel {} mm", s.spec.nx, s.spec.ny, s.spec.spacing * 1e3);
  fig.x_label = "strain (%)";
  fig.y_label = "stress (MPa)";
  Series dem_series;
  dem_series.title = "DEM";
  const double area = s.width * s.spec.thickness;
  for (const lab::LoadPoint& p : r.curve)
    dem_series.x.push_back(p.displacement / s.height * 100),
        dem_series.y.push_back(p.load / area / 1e6);
  Series e;
  e.title = "E = Kn/t";
  e.x = {0.0,
         dem_series.x.empty() ? 0.0 : *std::max_element(dem_series.x.begin(), dem_series.x.end())};
  e.y = {0.0, e.x[1] / 100 * s.expected_modulus / 1e6};
  fig.series = {dem_series, e};
  render_figure(fig, dir / "stress_strain");
}

std::size_t total_broken(const lab::LabResult& r) {
  const auto& b = r.curve.back().broken;
  return b[0] + b[1] + b[2];
}

void write_ucs_outputs(const std::filesystem::path& dir, const UcsOptions& o, const UcsSetup& s,
                       const lab::LabOptions& lo, const lab::LabResult& r,
                       const nlohmann::json& result) {
  nlohmann::json config = {{"specimen", o.specimen},
                           {"materials", o.materials},
                           {"protocol", "the lab's UCS (dem::lab::run_lab_test)"},
                           {"velocity_mm_s", o.loading.velocity_mm_s},
                           {"damping", o.loading.damping},
                           {"max_strain_percent", o.max_strain_percent},
                           {"stop_fraction", lo.stop_fraction},
                           {"record_every", o.loading.record_every},
                           {"thickness_mm", s.thickness_mm},
                           {"time_step_s", r.time_step},
                           {"calibration", s.calibration},
                           {"dem_model_version", dem::model_version()}};
  nlohmann::json info = run_info(config);
  info["summary"] = result;
  write_file_atomic(dir / "force_displacement.csv", load_curve_csv(r.curve));
  dem::write_vtp(r.final_snapshot, dir / "final.vtp");
  write_stress_strain_figure(dir, s, r);
  write_file_atomic(dir / "run.json", to_json_text(info));
}

void print_ucs(const UcsOptions& o, const UcsSetup& s, const lab::LabOptions& lo,
               const lab::LabResult& r) {
  fmt::print("dem ucs: {} x {} lattice, pixel {} mm, thickness {} mm, platen {} mm/s\n", s.spec.nx,
             s.spec.ny, s.spec.spacing * 1e3, s.thickness_mm, o.loading.velocity_mm_s);
  fmt::print("  modulus     {:.6g} Pa (Kn/t = {:.6g} Pa)\n", r.modulus, s.expected_modulus);
  fmt::print(
      "  peak load   {:.6g} N   strength {:.6g} Pa   {}\n", r.peak_load, r.strength,
      r.outcome == lab::Outcome::post_peak_drop
          ? fmt::format("failed (the load fell below {:g} % of its peak)", 100.0 * lo.stop_fraction)
          : std::string("no failure within --max-strain-percent"));
  fmt::print("  bonds broken {} of {}; {} steps in {:.3f} s\n", total_broken(r), r.bonds, r.steps,
             r.run_seconds);
  if (!o.out.empty() || !o.resume.empty())
    fmt::print("results written to {}\n", o.out.empty() ? o.resume : o.out);
}

void run_ucs(const UcsOptions& o) {
  check_ucs_options(o);
  const std::string out = o.out.empty() ? o.resume : o.out;
  // The output folder is checked before any work; a failed run's files are removed again, but
  // its checkpoints are kept for --resume (appkit/output_folder.h).
  std::optional<OutputFolder> folder;
  if (!out.empty()) {
    folder.emplace(out);
    folder->keep_on_failure({"checkpoint-*"});
  }
  const UcsSetup s = ucs_setup(o);
  const lab::LabOptions lo = ucs_lab_options(o, s, out);
  const lab::LabResult r = run_protocol(s, lo, out);
  const nlohmann::json result = {
      {"modulus_Pa", r.modulus},
      {"peak_load_N", r.peak_load},
      {"strength_Pa", r.strength},
      {"steps", r.steps},
      {"wall_s", r.run_seconds},
      {"expected_modulus_Pa", s.expected_modulus},
      {"failed", r.outcome == lab::Outcome::post_peak_drop},
      {"bonds_broken", total_broken(r)},
  };
  if (!out.empty()) write_ucs_outputs(out, o, s, lo, r, result);
  if (o.json)
    fmt::print("{}", to_json_text(result));
  else
    print_ucs(o, s, lo, r);
}

}  // namespace

void add_dem_commands(CLI::App& app) {
  CLI::App* dem_cmd =
      app.add_subcommand("dem", "DEM engine checks (the lab tests are `mixlab lab`)");
  dem_cmd->require_subcommand(1);
  auto o = std::make_shared<UcsOptions>();
  CLI::App* ucs = dem_cmd->add_subcommand(
      "ucs",
      "lattice uniaxial compression between platens, by the lab's UCS protocol: modulus vs Kn/t");
  ucs->add_option("--specimen", o->specimen,
                  "lattice:nx=N,ny=N,pixel_mm=P[,phase=matrix|aggregate]")
      ->required();
  ucs->add_option("--materials", o->materials,
                  "materials: a TOML file or a preset name (mixlab presets), used as given")
      ->required();
  add_loading_options(*ucs, o->loading, loading_velocity | loading_damping | loading_record_every);
  ucs->add_option("--max-strain-percent", o->max_strain_percent,
                  "stop at this platen travel, in % of the height (default 2)");
  ucs->add_option("--thickness-mm", o->thickness_mm,
                  "out-of-plane thickness (default: the materials' calibration, else 50 mm)");
  ucs->add_flag("--json", o->json, "print one JSON document on stdout");
  ucs->add_option("--out", o->out,
                  "write run.json, force_displacement.csv (the lab's records; no timeseries.csv), "
                  "final.vtp and the stress-strain figure here");
  ucs->add_option("--checkpoint-every", o->checkpoint_every,
                  "write --out DIR/checkpoint-<step>.bin at the first record at or past every this "
                  "many steps (keeps the last 2)");
  ucs->add_option("--checkpoint-seconds", o->checkpoint_seconds,
                  "also write a checkpoint after this many seconds of wall time since the last");
  ucs->add_option("--resume", o->resume,
                  "continue the run from the newest complete checkpoint in this folder (give the "
                  "same options; --out defaults to it)");
  ucs->callback([o]() { run_ucs(*o); });
}

}  // namespace mixlab::apps
