#pragma once
// Small builders shared by the engine tests.
#include <cstdint>
#include <random>

#include "mixlab/dem/lattice.h"
#include "mixlab/dem/materials.h"
#include "mixlab/dem/model.h"
#include "mixlab/dem/simulation.h"

namespace mixlab::dem::test {

/// One phase (matrix) with ball stiffness kn_ball = ks_ball (so a contact has half), density rho,
/// friction mu and bond strengths nb, sb (N); walls with stiffness kwall.
Materials uniform_materials(double kn_ball, double rho, double mu, double nb, double sb,
                            double kwall = 1e12);

/// A bonded nx x ny lattice of spacing d with the given materials, thickness 1 m.
Model lattice_model(std::size_t nx, std::size_t ny, double d, const Materials& m);

/// Uniform random number in [0, 1) from the top 53 bits of the engine (no std::*_distribution).
double uniform01(std::mt19937_64& rng);

/// Gives every free disk a random velocity of magnitude up to v and a random spin up to v/r.
void shake(Model& model, double v, std::uint64_t seed);

/// An n x n lattice (1 mm spacing) with bond strengths drawn uniformly from [20, 60) N
/// (strength_seed), the bottom row fixed and the top row pulled up at 0.02 m/s, every free disk
/// shaken (shake_seed): bonds break, contacts slip and the neighbour list is rebuilt.
Model breaking_lattice(std::size_t n, std::uint64_t strength_seed, std::uint64_t shake_seed);

}  // namespace mixlab::dem::test
