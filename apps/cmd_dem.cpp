// mixlab dem ucs: the DEM engine's own uniaxial compression of the square lattice between platens
// (the first protocol that exercised it). `mixlab lab ucs` (apps/cmd_lab.cpp) owns
// the `lab` command and the full lab protocols on image, gradation and lattice specimens; this one
// stays minimal and engine-level: lattice, platens, one run, the modulus against Kn/t. Strings from
// the command line and the specimen spec become dem types here; the engine only sees SI values.
//
//   mixlab dem ucs --specimen lattice:nx=20,ny=20,pixel_mm=1 --materials
//   data/materials/lattice.toml
//
// The platens are segment walls; the top one moves down at --velocity-mm-s, the bottom one is
// fixed. The run stops when the load has fallen below half its peak or the platen has travelled
// --max-strain-percent of the height. modulus_Pa is the slope of a least-squares line through the
// stress-strain points between 10 % and 50 % of the peak load on the rising branch (stress =
// load / (width * thickness), strain = platen travel / height); for the lattice it should be
// Kn/t (docs/design.md "Analytic checks"), printed as expected_modulus_Pa.
//
// Checkpoints (docs/reliability.md): --checkpoint-every N and/or --checkpoint-seconds S
// write --out DIR/checkpoint-<step>.bin (the last two are kept); --resume DIR continues the newest
// complete one (the same command line plus --resume), and its outputs are the same bytes as an
// uninterrupted run's (run.json's wall_s and run-info times aside). SIGINT or SIGTERM during a
// checkpointed run stops it after one final checkpoint.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "appkit/atomic_file.h"
#include "appkit/lattice_spec.h"
#include "appkit/output_folder.h"
#include "appkit/plot.h"
#include "appkit/presets.h"
#include "appkit/run_info.h"
#include "appkit/stop_signals.h"
#include "commands.h"
#include "mixlab/dem/checkpoint.h"
#include "mixlab/dem/lattice.h"
#include "mixlab/dem/least_squares.h"
#include "mixlab/dem/materials.h"
#include "mixlab/dem/output.h"
#include "mixlab/dem/simulation.h"
#include "mixlab/dem/version.h"

namespace mixlab::apps {
namespace {

struct UcsOptions {
  std::string specimen;
  std::string materials;
  double velocity_mm_s = 20.0;
  double damping = 0.7;
  double max_strain_percent = 2.0;
  double thickness_mm = 0.0;  // 0 = from the materials file's [calibration], else 50 mm
  std::size_t record_every = 200;
  bool json = false;
  std::string out;
  std::size_t checkpoint_every = 0;  // steps; 0 = no checkpoints by step count
  double checkpoint_seconds = 0.0;   // wall-clock seconds; 0 = none by time
  std::string resume;                // folder whose newest checkpoint to continue
};

// The options that shape the run beyond the model (which the checkpoint's model hash covers): a
// resumed run must have the same ones, else it would not continue the same run.
std::string run_context(const UcsOptions& o) {
  return fmt::format(
      "dem ucs: specimen={} velocity_mm_s={} damping={} max_strain_percent={} thickness_mm={} "
      "record_every={}",
      o.specimen, o.velocity_mm_s, o.damping, o.max_strain_percent, o.thickness_mm, o.record_every);
}

// Restores the newest checkpoint of `dir` that is accepted into sim. A refused newer one (say a
// disk error corrupted it) is reported in one note on stderr and the one before it is used, so
// finished work is not lost; when every one is refused, the newest's refusal is the one error.
// std::invalid_argument when there is none or the run options differ.
dem::CheckpointData resume_from(const std::string& dir, dem::Simulation& sim,
                                const std::string& context) {
  auto restored = dem::restore_newest_checkpoint(dir, sim);
  if (!restored)
    throw std::invalid_argument(
        fmt::format("--resume {}: no checkpoint-*.bin files in this folder", dir));
  if (restored->data.context != context)
    throw std::invalid_argument(fmt::format(
        "--resume {}: {} was written by a run with other options ({}); this command has ({}); "
        "resume with the same options",
        dir, restored->file.string(), restored->data.context, context));
  if (restored->newer_refused)
    fmt::print(stderr, "mixlab: note: {}; resumed from the previous checkpoint {}\n",
               restored->newer_refused->what(), restored->file.string());
  return std::move(restored->data);
}

void check_ucs_options(const UcsOptions& o) {
  if (!(o.velocity_mm_s > 0.0))
    throw std::invalid_argument(
        fmt::format("--velocity-mm-s is {}, but must be > 0", o.velocity_mm_s));
  if (!(o.damping >= 0.0 && o.damping < 1.0))
    throw std::invalid_argument(fmt::format("--damping is {}, but must be in [0, 1)", o.damping));
  if (!(o.max_strain_percent > 0.0 && o.max_strain_percent <= 50.0))
    throw std::invalid_argument(
        fmt::format("--max-strain-percent is {}, but must be in (0, 50]", o.max_strain_percent));
  if (o.thickness_mm < 0.0)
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

// Loading to --max-strain-percent of the height, stopped when the load falls below half its peak.
dem::RunOptions ucs_run_options(const UcsOptions& o, double height, double v,
                                const dem::Simulation& sim) {
  const auto max_steps = static_cast<std::size_t>(
      std::ceil(o.max_strain_percent * 1e-2 * height / (v * sim.time_step())));
  dem::RunOptions run;
  run.max_steps = max_steps;
  run.record_every = std::max<std::size_t>(1, std::min(o.record_every, max_steps / 50 + 1));
  dem::Trigger post_peak;
  post_peak.kind = dem::Trigger::Kind::load_below_peak_fraction;
  post_peak.value = 0.5;
  post_peak.channel = {
      dem::LoadChannel::Source::wall, 1, {0.0, 1.0}};  // disks push the top platen up
  post_peak.name = "load below 50 % of peak";
  run.triggers.push_back(post_peak);
  return run;
}

// sim.run with --resume and checkpoints into `out`; refuses a run stopped by a signal.
dem::RunSummary run_checkpointed(const UcsOptions& o, const std::string& out, dem::Simulation& sim,
                                 dem::RunOptions& run, dem::TimeSeries& series) {
  const bool checkpointing = o.checkpoint_every > 0 || o.checkpoint_seconds > 0.0;
  const std::string context = run_context(o);
  dem::RunProgress resumed;
  if (!o.resume.empty()) {
    dem::CheckpointData data = resume_from(o.resume, sim, context);
    resumed = std::move(data.progress);
    series = std::move(data.series);
    run.resume = &resumed;
  }
  std::optional<StopSignals> signals;
  std::filesystem::path last_checkpoint;
  // Declared here, not in the block below: the callback keeps a reference to it and runs in
  // sim.run() after that block has ended (AddressSanitizer: stack-use-after-scope).
  auto last_time = std::chrono::steady_clock::now();
  if (checkpointing || !o.resume.empty()) {
    signals.emplace();
    run.on_progress = [&](const dem::RunProgress& progress) {
      const auto now = std::chrono::steady_clock::now();
      const bool interrupted = stop_signal() != 0;
      const bool due =
          (o.checkpoint_every > 0 && sim.step_count() % o.checkpoint_every == 0) ||
          (o.checkpoint_seconds > 0.0 &&
           std::chrono::duration<double>(now - last_time).count() >= o.checkpoint_seconds);
      if (due || interrupted) {
        last_checkpoint = dem::save_checkpoint(out, sim, {progress, series, context});
        last_time = now;
      }
      return interrupted;
    };
  }
  const dem::RunSummary summary = sim.run(run, &series);
  if (summary.paused)
    throw std::runtime_error(fmt::format(
        "dem ucs: stopped by signal {} at step {} after writing {}; continue with the same "
        "command and --resume {}",
        stop_signal(), sim.step_count(), last_checkpoint.string(), out));
  signals.reset();
  return summary;
}

// The stress-strain curve of a UCS run and its modulus.
struct UcsCurve {
  std::vector<double> strain, stress;
  double peak_load = 0.0;
  double modulus = 0.0;
};

UcsCurve ucs_curve(const dem::TimeSeries& series, const dem::RunSummary& summary, double height,
                   double area) {
  UcsCurve c;
  for (const auto& row : series.rows) {
    c.strain.push_back(-row.walls[1].displacement.y / height);
    c.stress.push_back(row.walls[1].force.y / area);
  }
  c.peak_load = std::max(0.0, summary.peak_load[0]);
  // Rising branch up to the peak, between 10 % and 50 % of the peak load.
  std::vector<double> fx, fy;
  const std::size_t peak_row = static_cast<std::size_t>(
      std::max_element(c.stress.begin(), c.stress.end()) - c.stress.begin());
  for (std::size_t k = 0; k <= peak_row && k < c.stress.size(); ++k) {
    const double load = c.stress[k] * area;
    if (load >= 0.1 * c.peak_load && load <= 0.5 * c.peak_load)
      fx.push_back(c.strain[k]), fy.push_back(c.stress[k]);
  }
  if (fx.size() < 3)
    throw std::runtime_error(
        fmt::format("dem ucs: only {} recorded points between 10 % and 50 % of the peak load; "
                    "lower --velocity-mm-s "
                    "or raise --max-strain-percent",
                    fx.size()));
  c.modulus = dem::least_squares_slope(fx, fy);
  return c;
}

void write_stress_strain_figure(const std::filesystem::path& dir, const dem::LatticeSpec& spec,
                                double pixel_mm, const UcsCurve& c, double expected) {
  Figure fig;
  fig.title = fmt::format("lattice UCS {} x {}, pixel {} mm", spec.nx, spec.ny, pixel_mm);
  fig.x_label = "strain (%)";
  fig.y_label = "stress (MPa)";
  Series s;
  s.title = "DEM";
  for (std::size_t k = 0; k < c.strain.size(); ++k)
    s.x.push_back(c.strain[k] * 100), s.y.push_back(c.stress[k] / 1e6);
  Series e;
  e.title = "E = Kn/t";
  e.x = {0.0, s.x.empty() ? 0.0 : *std::max_element(s.x.begin(), s.x.end())};
  e.y = {0.0, e.x[1] / 100 * expected / 1e6};
  fig.series = {s, e};
  render_figure(fig, dir / "stress_strain");
}

void run_ucs(const UcsOptions& o) {
  check_ucs_options(o);
  const std::string out = o.out.empty() ? o.resume : o.out;
  dem::LatticeSpec spec = parse_lattice_spec("--specimen", o.specimen);
  // The output folder is checked before any work; a failed run's files are removed again, but
  // its checkpoints are kept for --resume (appkit/output_folder.h).
  std::optional<OutputFolder> folder;
  if (!out.empty()) {
    folder.emplace(out);
    folder->keep_on_failure({"checkpoint-*"});
  }
  const dem::Materials mat =
      dem::load_materials(resolve_materials(o.materials, spec.spacing * 1e3).string());
  const double thickness_mm =
      o.thickness_mm > 0.0 ? o.thickness_mm : mat.thickness_mm.value_or(50.0);
  spec.thickness = thickness_mm * 1e-3;
  const double pixel_mm = spec.spacing * 1e3;
  const std::string calibration = calibration_note(mat, pixel_mm, thickness_mm);

  dem::Model model = dem::square_lattice(spec, mat);
  const double v = o.velocity_mm_s * 1e-3;
  dem::add_platens(model, spec, mat, {0.0, -v});
  dem::SimulationOptions sopt;
  sopt.damping = o.damping;
  const auto t0 = std::chrono::steady_clock::now();
  dem::Simulation sim(model, sopt);

  const double width = static_cast<double>(spec.nx) * spec.spacing;
  const double height = static_cast<double>(spec.ny) * spec.spacing;
  const double area = width * spec.thickness;
  dem::RunOptions run = ucs_run_options(o, height, v, sim);
  dem::TimeSeries series;
  const dem::RunSummary summary = run_checkpointed(o, out, sim, run, series);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const UcsCurve c = ucs_curve(series, summary, height, area);
  const auto broken = sim.initial_bonds();
  const auto intact = sim.intact_bonds();
  std::size_t broken_total = 0;
  for (std::size_t t = 0; t < broken.size(); ++t) broken_total += broken[t] - intact[t];
  const dem::ContactType type = dem::ball_ball_type(spec.phase, spec.phase);
  const double expected = mat.contacts[type].kn / spec.thickness;

  nlohmann::json result = {
      {"modulus_Pa", c.modulus},
      {"peak_load_N", c.peak_load},
      {"strength_Pa", c.peak_load / area},
      {"steps", sim.step_count()},
      {"wall_s", wall_s},
      {"expected_modulus_Pa", expected},
      {"failed", summary.stopped},
      {"bonds_broken", broken_total},
  };
  if (!out.empty()) {
    const std::filesystem::path dir(out);
    nlohmann::json config = {{"specimen", o.specimen},
                             {"materials", o.materials},
                             {"velocity_mm_s", o.velocity_mm_s},
                             {"damping", o.damping},
                             {"max_strain_percent", o.max_strain_percent},
                             {"thickness_mm", thickness_mm},
                             {"time_step_s", sim.time_step()},
                             {"calibration", calibration},
                             {"dem_model_version", dem::model_version()}};
    nlohmann::json info = run_info(config);
    info["summary"] = result;
    dem::write_time_series_csv(series, dir / "timeseries.csv");
    dem::write_vtp(sim.snapshot(), dir / "final.vtp");
    write_stress_strain_figure(dir, spec, pixel_mm, c, expected);
    write_file_atomic(dir / "run.json", to_json_text(info));
  }
  if (o.json) {
    fmt::print("{}", to_json_text(result));
    return;
  }
  fmt::print("dem ucs: {} x {} lattice, pixel {} mm, thickness {} mm, platen {} mm/s\n", spec.nx,
             spec.ny, pixel_mm, thickness_mm, o.velocity_mm_s);
  fmt::print("  modulus     {:.6g} Pa (Kn/t = {:.6g} Pa)\n", c.modulus, expected);
  fmt::print("  peak load   {:.6g} N   strength {:.6g} Pa   {}\n", c.peak_load, c.peak_load / area,
             summary.stopped ? "failed (load fell below 50 % of peak)"
                             : "no failure within --max-strain-percent");
  fmt::print("  bonds broken {} of {}; {} steps in {:.3f} s\n", broken_total,
             broken_total + intact[static_cast<std::size_t>(type)], sim.step_count(), wall_s);
  if (!out.empty()) fmt::print("results written to {}\n", out);
}

}  // namespace

void add_dem_commands(CLI::App& app) {
  CLI::App* dem_cmd =
      app.add_subcommand("dem", "DEM engine checks (the lab tests are `mixlab lab`)");
  dem_cmd->require_subcommand(1);
  auto o = std::make_shared<UcsOptions>();
  CLI::App* ucs = dem_cmd->add_subcommand(
      "ucs", "lattice uniaxial compression between platens: modulus vs Kn/t");
  ucs->add_option("--specimen", o->specimen,
                  "lattice:nx=N,ny=N,pixel_mm=P[,phase=matrix|aggregate]")
      ->required();
  ucs->add_option("--materials", o->materials,
                  "materials: a TOML file or a preset name (mixlab presets)")
      ->required();
  ucs->add_option("--velocity-mm-s", o->velocity_mm_s, "top platen speed (default 20 mm/s)");
  ucs->add_option("--damping", o->damping, "local damping alpha (default 0.7)");
  ucs->add_option("--max-strain-percent", o->max_strain_percent,
                  "stop at this platen travel (default 2)");
  ucs->add_option("--thickness-mm", o->thickness_mm,
                  "out-of-plane thickness (default: the materials' calibration, else 50 mm)");
  ucs->add_option("--record-every", o->record_every,
                  "steps between time-series rows (default 200)");
  ucs->add_flag("--json", o->json, "print one JSON document on stdout");
  ucs->add_option("--out", o->out,
                  "write run.json, timeseries.csv, final.vtp and the stress-strain figure here");
  ucs->add_option("--checkpoint-every", o->checkpoint_every,
                  "write --out DIR/checkpoint-<step>.bin every this many steps (keeps the last 2)");
  ucs->add_option("--checkpoint-seconds", o->checkpoint_seconds,
                  "also write a checkpoint after this many seconds of wall time since the last");
  ucs->add_option("--resume", o->resume,
                  "continue the run from the newest complete checkpoint in this folder (give the "
                  "same options; --out defaults to it)");
  ucs->callback([o]() { run_ucs(*o); });
}

}  // namespace mixlab::apps
