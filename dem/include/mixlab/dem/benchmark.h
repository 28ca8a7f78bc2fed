#pragma once
// The DEM reference problem (200 x 200 bonded lattice) for `mixlab bench dem` and the equivalent
// LAMMPS input (bench/lammps/): an n x n square lattice of disks of radius 0.25 mm, unit thickness,
// rho = 2560 kg/m^3 (m = rho*pi*r^2*1 m), contact stiffness Kn = Ks = 1e8 N/m (series value; ball
// stiffness 2e8 N/m), friction 0.5, a contact bond of 1000 N normal and shear strength on every
// lattice pair, the bottom row fixed and the top row moved down at 0.05 m/s as prescribed-velocity
// disks, time step dt = 0.2*sqrt(m/Kn).
#include <cstddef>

#include "mixlab/dem/model.h"

namespace mixlab::dem {

struct BenchmarkProblem {
  Model model;
  double time_step = 0.0;  // s
};

/// The reference problem with n x n disks (n = 200 for `bench dem`: 40 000 disks, 79 600 bonds).
BenchmarkProblem reference_benchmark(std::size_t n = 200);

/// Threads OpenMP would use now (OMP_NUM_THREADS or omp_set_num_threads).
int openmp_max_threads();

}  // namespace mixlab::dem
