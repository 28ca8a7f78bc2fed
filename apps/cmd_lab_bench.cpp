// mixlab bench lab: the timing of the lab's reference IDT. The IDT of a synthetic 100 mm
// Superpave-C specimen at 0.5 mm pixels (seed 7, 50 mm thick, flat strip faces) with the mixture
// preset calibrated at that pixel size,
// data/materials/presets/mixture-hard_limestone-Superpave-C-0.5mm.toml (at another
// --pixel-mm, the preset calibrated at the nearest of 0.5, 1 and 2 mm, converted by at_resolution
// when it is not that pixel size), run to 70 % of its peak after the peak,
// without the stage re-run, at the velocity where the rate study of docs/lab.md shows this
// specimen's peak converged;
// prints the wall time of the loading run (the target is under 30 s on the 2-core
// machine), what it computed, and the platen imbalance at the peak (the quasi-static check);
// then times `bench dem`'s workload (the reference lattice, damping 0) on the same threads and
// prints both rates in particle-steps/s with their ratio.
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "appkit/loading_options.h"
#include "appkit/presets.h"
#include "appkit/run_info.h"
#include "cmd_lab_shared.h"
#include "commands.h"
#include "lattice_bench.h"

namespace mixlab::apps {
namespace {

// The bench's loading: LabOptions' but for its rate and step budget.
LoadingArgs bench_loading() {
  LoadingArgs l;
  // docs/lab.md "Rate studies": on this specimen the peak is quasi-static at
  // 0.78125 mm/s (it scales with the bond strengths there, as it does not at 1.5625 mm/s), and the
  // 0.5 mm preset is calibrated there. At 6.25 mm/s, which looked converged, the
  // halving to 3.125 mm/s moved the peak by +1.2 %, but the next one by -5.5 %: a false plateau.
  l.velocity_mm_s = 0.78125;
  l.max_steps = 5000000;  // 1 725 020 at the default rate; a small value checks the set-up
  return l;
}

struct BenchLabArgs {
  double pixel_mm = 0.5;
  // --velocity-mm-s, --fast-velocity-mm-s, --quiet-steps, --max-steps, --threads
  LoadingArgs loading = bench_loading();
  std::string materials;
  std::size_t lattice_steps = 2000;  // steps of the reference lattice; 0 = not timed
  bool json = false;
  bool quiet = false;
};

void run_bench_lab(const BenchLabArgs& a) {
  namespace lab = mixlab::dem::lab;
  const std::string materials =
      resolve_materials(a.materials.empty() ? "hard_limestone-Superpave-C" : a.materials,
                        a.pixel_mm)
          .string();
  const std::string specimen =
      fmt::format("synthetic:gradation={},pixel_mm={},seed=7",
                  (data_dir() / "gradations/superpave-c.csv").string(), a.pixel_mm);
  check_loading_args(a.loading);
  const auto t0 = std::chrono::steady_clock::now();
  LabSetup setup = prepare_lab(specimen, materials, lab::LabTest::idt, 50.0, 1.0);
  lab::add_loading_walls(setup.model, lab::LabTest::idt, setup.materials);
  const double build_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  lab::LabOptions o = to_lab_options(a.loading);
  o.stage_snapshots = false;
  o.progress = progress_bar(!a.quiet);
  const lab::LabResult r = lab::run_lab_test(setup.model, lab::LabTest::idt, setup.specimen.size_m,
                                             setup.specimen.width_m, o);
  if (!a.quiet) fmt::print(stderr, "\n");
  // The timing counts only when the run reached 70 % post-peak (not --max-steps first).
  const bool completed = r.outcome == lab::Outcome::post_peak_drop;
  // The stepping rate of the loading loop (without the Simulation's set-up and final snapshot,
  // which take about a second at 0.5 mm and would dominate a short --max-steps run).
  const double lab_rate =
      static_cast<double>(r.disks) * static_cast<double>(r.loop_steps) / r.loop_seconds;
  nlohmann::json lattice = nullptr, ratio = nullptr;
  LatticeTiming lt;
  if (a.lattice_steps > 0) {
    lt = time_reference_lattice(200, a.lattice_steps, 0.0, a.loading.threads);
    lattice = {{"particles", lt.particles}, {"steps", lt.steps},
               {"threads", lt.threads},     {"damping", 0.0},
               {"wall_s", lt.wall_s},       {"particle_steps_per_s", lt.particle_steps_per_s}};
    ratio = lab_rate / lt.particle_steps_per_s;
  }
  nlohmann::json doc{
      {"benchmark", "lab idt, synthetic Superpave-C 100 mm, seed 7"},
      {"pixel_mm", a.pixel_mm},
      {"velocity_mm_per_s", a.loading.velocity_mm_s},
      {"fast_velocity_mm_per_s", a.loading.fast_velocity_mm_s},
      {"quiet_steps", a.loading.quiet_steps},
      {"materials", materials},
      {"materials_resolution", conversion_json(setup)},
      {"strip_face", lab::to_string(o.strip_face)},
      {"disks", r.disks},
      {"bonds", r.bonds},
      {"steps", r.steps},
      {"outcome", lab::to_string(r.outcome)},
      {"peak_load_N", r.peak_load},
      {"strength_Pa", r.strength},
      {"platen_imbalance_at_peak", lab::platen_imbalance(r.curve[r.peak_index])},
      {"specimen_build_s", build_s},
      {"wall_s", r.run_seconds},
      {"steps_per_s", static_cast<double>(r.steps) / r.run_seconds},
      {"loop_wall_s", r.loop_seconds},
      {"particle_steps_per_s", lab_rate},
      {"lattice", lattice},
      {"lab_to_lattice", ratio},
      {"target_s", 30.0},
      {"target_met", completed ? nlohmann::json(r.run_seconds < 30.0) : nlohmann::json(nullptr)}};
  if (a.json) {
    fmt::print("{}", to_json_text(doc));
    return;
  }
  fmt::print(
      "bench lab: IDT of a synthetic Superpave-C 100 mm specimen at {} mm ({} disks, {} bonds)\n",
      a.pixel_mm, r.disks, r.bonds);
  if (a.loading.fast_velocity_mm_s > 0.0)
    fmt::print(
        "  platen at {} mm/s for {} steps after each bond break, {} mm/s otherwise "
        "(quiet-interval loading)\n",
        a.loading.velocity_mm_s, a.loading.quiet_steps, a.loading.fast_velocity_mm_s);
  else
    fmt::print("  platen at {} mm/s\n", a.loading.velocity_mm_s);
  fmt::print(
      "  {} steps to {} of the peak ({}): {:.2f} s ({:.0f} steps/s); specimen build {:.2f} s\n",
      r.steps, o.stop_fraction, lab::to_string(r.outcome), r.run_seconds,
      static_cast<double>(r.steps) / r.run_seconds, build_s);
  fmt::print(
      "  peak {:.4f} kN, strength {:.1f} kPa, platen imbalance at the peak {:.1f} %; target "
      "under 30 s: {}\n",
      r.peak_load * 1e-3, r.strength * 1e-3, 100.0 * lab::platen_imbalance(r.curve[r.peak_index]),
      !completed             ? "not judged (stopped at --max-steps)"
      : r.run_seconds < 30.0 ? "met"
                             : "NOT met");
  fmt::print("  {:.3g} particle-steps/s", lab_rate);
  if (a.lattice_steps > 0)
    fmt::print(
        "; bench dem's lattice ({} disks, damping 0, {} step(s), {} thread(s)) {:.3g}: {:.1f} %",
        lt.particles, lt.steps, lt.threads, lt.particle_steps_per_s, 100.0 * ratio.get<double>());
  fmt::print("\n");
}

}  // namespace

void add_bench_lab_command(CLI::App& bench) {
  auto a = std::make_shared<BenchLabArgs>();
  CLI::App* c = bench.add_subcommand("lab", "time the 100 mm IDT to 70 % post-peak");
  c->add_option("--pixel-mm", a->pixel_mm, "pixel size")->capture_default_str();
  add_loading_options(*c, a->loading,
                      loading_velocity | loading_quiet_interval | loading_max_steps);
  c->add_option("--materials", a->materials,
                "materials: a TOML file or a preset name (default: hard_limestone-Superpave-C, the "
                "preset calibrated nearest to --pixel-mm)");
  c->add_option("--lattice-steps", a->lattice_steps,
                "steps of bench dem's reference lattice timed after the run on the same threads, "
                "for the ratio of the rates (0 = not timed)")
      ->capture_default_str();
  add_loading_options(*c, a->loading, loading_threads);
  c->add_flag("--json", a->json, "print the figures as JSON");
  c->add_flag("--quiet", a->quiet, "no progress bar");
  c->callback([a] { run_bench_lab(*a); });
}

}  // namespace mixlab::apps
