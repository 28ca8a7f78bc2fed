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

void run_bench_dem(const BenchDemOptions& o) {
  if (o.size < 2 || o.size > 5000)
    throw std::invalid_argument(fmt::format("--size is {}, but must be in [2, 5000]", o.size));
  if (o.steps < 1) throw std::invalid_argument("--steps is 0, but must be >= 1");
  if (!(o.damping >= 0.0 && o.damping < 1.0))
    throw std::invalid_argument(fmt::format("--damping is {}, but must be in [0, 1)", o.damping));
  dem::BenchmarkProblem problem = dem::reference_benchmark(o.size);
  dem::SimulationOptions opt;
  opt.time_step = problem.time_step;
  opt.damping = o.damping;
  dem::Simulation sim(std::move(problem.model), opt);
  const std::clock_t cpu0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  sim.step(o.steps);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const std::size_t particles = sim.model().disks.size();
  const double rate = static_cast<double>(particles) * static_cast<double>(o.steps) / wall_s;
  const int threads =
      sim.model().disks.size() >= opt.min_parallel_disks ? dem::openmp_max_threads() : 1;
  nlohmann::json result = {{"particles", particles},
                           {"contacts", sim.contact_count()},
                           {"steps", o.steps},
                           {"threads", threads},
                           {"wall_s", wall_s},
                           {"particle_steps_per_s", rate},
                           {"cpu_s", cpu_s},
                           {"damping", o.damping},
                           {"neighbour_builds", sim.neighbour_builds()},
                           {"intact_bonds", sim.intact_bonds()[1]}};
  if (o.json) {
    fmt::print("{}", to_json_text(result));
    return;
  }
  fmt::print("bench dem: {} x {} lattice, {} disks, {} contacts, damping {}, {} thread(s)\n",
             o.size, o.size, particles, sim.contact_count(), o.damping, threads);
  fmt::print("  {} steps in {:.3f} s wall ({:.3f} s CPU): {:.3g} particle-steps/s\n", o.steps,
             wall_s, cpu_s, rate);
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
