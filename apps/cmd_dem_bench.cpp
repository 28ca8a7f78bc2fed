// mixlab bench dem: the DEM reference problem (dem/benchmark.h) timed over a number of steps,
// to compare with LAMMPS on the same problem (bench/lammps/run_side_by_side.sh).
//
//   OMP_NUM_THREADS=1 mixlab bench dem --json
//   {"particles": 40000, "contacts": 79600, "steps": 2000, "threads": 1, "wall_s": ..., ...}
//
// Only the stepping is timed (not the set-up); particle_steps_per_s = particles*steps/wall_s.
// The problem's own loading (top row at 0.05 m/s) is used; --damping 0.7 runs the engine's
// default local damping instead of none (LAMMPS has none).
#include <chrono>
#include <ctime>
#include <memory>
#include <stdexcept>

#include <fmt/core.h>

#include "appkit/run_info.h"
#include "commands.h"
#include "lattice_bench.h"
#include "mixlab/dem/benchmark.h"
#include "mixlab/dem/simulation.h"

namespace mixlab::apps {
namespace {

struct BenchDemOptions {
  std::size_t size = 200;
  std::size_t steps = 2000;
  double damping = 0.0;
  bool json = false;
};

}  // namespace

LatticeTiming time_reference_lattice(std::size_t size, std::size_t steps, double damping,
                                     int threads) {
  if (size < 2 || size > 5000)
    throw std::invalid_argument(fmt::format("--size is {}, but must be in [2, 5000]", size));
  if (steps < 1) throw std::invalid_argument("--steps is 0, but must be >= 1");
  if (!(damping >= 0.0 && damping < 1.0))
    throw std::invalid_argument(fmt::format("--damping is {}, but must be in [0, 1)", damping));
  dem::BenchmarkProblem problem = dem::reference_benchmark(size);
  dem::SimulationOptions opt;
  opt.time_step = problem.time_step;
  opt.damping = damping;
  opt.threads = threads;
  dem::Simulation sim(std::move(problem.model), opt);
  const std::clock_t cpu0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  sim.step(steps);
  LatticeTiming t;
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  t.particles = sim.model().disks.size();
  t.contacts = sim.contact_count();
  t.steps = steps;
  t.particle_steps_per_s = static_cast<double>(t.particles) * static_cast<double>(steps) / t.wall_s;
  t.threads = t.particles < opt.min_parallel_disks ? 1
              : threads > 0                        ? threads
                                                   : dem::openmp_max_threads();
  t.neighbour_builds = sim.neighbour_builds();
  t.intact_bonds = sim.intact_bonds()[1];
  return t;
}

namespace {

void run_bench_dem(const BenchDemOptions& o) {
  const LatticeTiming t = time_reference_lattice(o.size, o.steps, o.damping, 0);
  nlohmann::json result = {{"particles", t.particles},
                           {"contacts", t.contacts},
                           {"steps", t.steps},
                           {"threads", t.threads},
                           {"wall_s", t.wall_s},
                           {"particle_steps_per_s", t.particle_steps_per_s},
                           {"cpu_s", t.cpu_s},
                           {"damping", o.damping},
                           {"neighbour_builds", t.neighbour_builds},
                           {"intact_bonds", t.intact_bonds}};
  if (o.json) {
    fmt::print("{}", to_json_text(result));
    return;
  }
  fmt::print("bench dem: {} x {} lattice, {} disks, {} contacts, damping {}, {} thread(s)\n",
             o.size, o.size, t.particles, t.contacts, o.damping, t.threads);
  fmt::print("  {} steps in {:.3f} s wall ({:.3f} s CPU): {:.3g} particle-steps/s\n", o.steps,
             t.wall_s, t.cpu_s, t.particle_steps_per_s);
}

}  // namespace

void add_bench_dem_commands(CLI::App& bench) {
  auto o = std::make_shared<BenchDemOptions>();
  CLI::App* cmd =
      bench.add_subcommand("dem", "time the DEM engine on the 200 x 200 reference lattice");
  cmd->add_option("--size", o->size, "lattice side in disks (default 200: 40 000 disks)");
  cmd->add_option("--steps", o->steps, "steps to time (default 2000)");
  cmd->add_option("--damping", o->damping, "local damping alpha (default 0, as LAMMPS)");
  cmd->add_flag("--json", o->json, "print one JSON document on stdout");
  cmd->callback([o]() { run_bench_dem(*o); });
}

}  // namespace mixlab::apps
