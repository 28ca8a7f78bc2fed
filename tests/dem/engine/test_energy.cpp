// Energy bookkeeping (measure.h Energies, docs/dem.md "Energy"): with central differences the
// leapfrog kinetic energy 1/2 m v(n-1/2).v(n+1/2) plus the spring energies changes by exactly the
// trapezoid-rule work of the non-conservative forces for linear springs, so the balance closes to
// round-off plus the geometric non-linearity of the contact normals (second order in the
// displacement per step).
#include <catch2/catch.hpp>

#include <cmath>

#include "helpers.h"
#include "mixlab/dem/simulation.h"

using namespace mixlab::dem;
using namespace mixlab::dem::test;

TEST_CASE("Energy is conserved to 1e-6 without damping and without breakage", "[dem]") {
  // Free 8 x 8 bonded lattice (unbreakable bonds) vibrating from random velocities (0.01 m/s) and
  // spins. For linear springs the bookkeeping is exact; what remains is the contact geometry's
  // non-linearity (the normals rotate), integrated by leapfrog with an O(dt^2) error. Measured
  // (docs/dem.md): worst drift over 5000 steps 5.7e-6 at the default step 0.8*sqrt(m/k),
  // 1.8e-7 at half of it, 8.7e-8 at a quarter, and proportional to the amplitude. So the test runs
  // at half the default step, where the drift is 5x below the required 1e-6.
  Materials mat = uniform_materials(2e8, 2500.0, 0.5, 1e12, 1e12);
  Model model = lattice_model(8, 8, 1e-3, mat);
  shake(model, 0.01, 11);
  SimulationOptions opt;
  opt.damping = 0.0;
  opt.time_step = 0.5 * Simulation(model, opt).time_step();
  Simulation sim(model, opt);
  const double e0 = sim.energies().initial;
  REQUIRE(e0 > 0.0);
  double worst = 0.0;
  for (int block = 0; block < 50; ++block) {
    sim.step(100);
    const Energies e = sim.energies();
    worst = std::max(worst, std::abs(e.kinetic + e.elastic - e0) / e0);
    REQUIRE(e.elastic > 0.0);
  }
  CAPTURE(worst);
  CHECK(worst <= 1e-6);
}

TEST_CASE("The energy balance closes with local damping", "[dem]") {
  // Compression by prescribed rows with alpha = 0.7: boundary work = kinetic + elastic + damping.
  // Tolerance 1e-8 of the boundary work: round-off over 20 000 steps plus the normals' rotation.
  Materials mat = uniform_materials(2e8, 2500.0, 0.5, 1e12, 1e12);
  Model model = lattice_model(10, 10, 1e-3, mat);
  LatticeSpec spec;
  spec.nx = 10, spec.ny = 10, spec.spacing = 1e-3;
  add_prescribed_rows(model, spec, {0.0, -0.01});
  shake(model, 0.001, 5);
  Simulation sim(model, {});
  sim.step(20000);
  const Energies e = sim.energies();
  CAPTURE(e.boundary_work, e.kinetic, e.elastic, e.damping, e.imbalance());
  REQUIRE(e.damping > 1e-4 * e.boundary_work);  // quasi-static: damping takes little, but some
  CHECK(std::abs(e.imbalance()) <= 1e-8 * e.boundary_work);
}

TEST_CASE("The energy balance closes when bonds break and contacts slip", "[dem]") {
  // Weak bonds with strengths spread over [20, 60] N, pulled apart by the top row until the
  // lattice fails (a perfect square lattice in compression never breaks: nu = 0, no shear):
  // breakage takes energy out, and the balance still closes. Tolerance 1e-6 of the boundary work:
  // a contact that opens or breaks mid-step is integrated across its kink.
  Materials mat = uniform_materials(2e8, 2500.0, 0.5, 40.0, 40.0);
  Model model = lattice_model(10, 10, 1e-3, mat);
  std::mt19937_64 rng(3);
  for (Bond& b : model.bonds) {
    b.n_strength = 20.0 + 40.0 * uniform01(rng);
    b.s_strength = 20.0 + 40.0 * uniform01(rng);
  }
  LatticeSpec spec;
  spec.nx = 10, spec.ny = 10, spec.spacing = 1e-3;
  add_prescribed_rows(model, spec, {0.0, 0.02});
  shake(model, 0.02, 9);
  SimulationOptions opt;
  opt.damping = 0.3;
  opt.time_step = 0.5 * Simulation(model, opt).time_step();  // as in the conservation test
  Simulation sim(model, opt);
  sim.step(12000);
  const Energies e = sim.energies();
  CAPTURE(e.boundary_work, e.kinetic, e.elastic, e.damping, e.friction, e.breakage, e.imbalance());
  REQUIRE(sim.intact_bonds()[1] + 10 < sim.initial_bonds()[1]);
  REQUIRE(e.breakage > 0.0);
  CHECK(std::abs(e.imbalance()) <= 1e-6 * e.boundary_work);
}
