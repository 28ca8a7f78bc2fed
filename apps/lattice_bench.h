#pragma once
// The timing of `mixlab bench dem`'s workload, the reference lattice (dem/benchmark.h), shared by
// `bench dem` and `bench lab` (which prints the lab run's rate beside it).
#include <cstddef>

#include <nlohmann/json.hpp>

namespace mixlab::apps {

struct LatticeTiming {
  std::size_t particles = 0, contacts = 0, steps = 0, neighbour_builds = 0, intact_bonds = 0;
  int threads = 1;  // threads the stepping ran on
  double wall_s = 0.0, cpu_s = 0.0, particle_steps_per_s = 0.0;
};

/// Builds the size x size reference lattice and times `steps` steps of it (the stepping only, not
/// the set-up) at local damping `damping`, on `threads` OpenMP threads (0 = the OpenMP default).
/// Throws std::invalid_argument on a size outside [2, 5000], no steps or a damping outside [0, 1).
LatticeTiming time_reference_lattice(std::size_t size, std::size_t steps, double damping,
                                     int threads);

}  // namespace mixlab::apps
