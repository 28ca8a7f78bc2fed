// Analytic checks of the engine (docs/design.md "Analytic checks"), each with its formula.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "helpers.h"
#include "mixlab/dem/benchmark.h"
#include "mixlab/dem/errors.h"
#include "mixlab/dem/simulation.h"

using namespace mixlab::dem;
using namespace mixlab::dem::test;

TEST_CASE("Two disks collide for pi*sqrt(m_eff/Kn) without damping", "[dem]") {
  // r = 1 mm, rho = 2500 kg/m^3, t = 1 m: m = rho*pi*r^2*t; ball stiffness 2e6 N/m so Kn = 1e6 N/m
  // in series; m_eff = m/2. Linear spring, half a period of sqrt(Kn/m_eff): T = pi*sqrt(m_eff/Kn).
  const double r = 1e-3, rho = 2500.0;
  Materials mat = uniform_materials(2e6, rho, 0.0, 0.0, 0.0);
  Model model;
  model.contacts = mat.contacts;
  model.add_disk({0.0, 0.0}, r, rho, Phase::matrix);
  model.add_disk({2.0 * r + 1e-6, 0.0}, r, rho, Phase::matrix);
  model.disks[0].velocity = {0.05, 0.0};
  model.disks[1].velocity = {-0.05, 0.0};
  const double m = rho * std::numbers::pi * r * r;
  const double expected = std::numbers::pi * std::sqrt(0.5 * m / 1e6);
  SimulationOptions opt;
  opt.damping = 0.0;
  opt.time_step = expected / 2000.0;
  Simulation sim(model, opt);
  std::size_t first = 0, last = 0;
  for (std::size_t s = 1; s <= 6000; ++s) {
    sim.step();
    const bool touching = sim.snapshot().contacts.size() == 1;
    if (touching && first == 0) first = s;
    if (touching) last = s;
  }
  REQUIRE(first > 0);
  REQUIRE(last < 6000);
  const double duration = static_cast<double>(last - first + 1) * opt.time_step;
  CAPTURE(duration, expected);
  // The contact is sampled once per step, so its start and end are each known to one step:
  // tolerance 2 dt = 1e-3 relative (leapfrog's own period error, (w dt)^2/24 ~ 1e-7, is smaller).
  CHECK(duration == Approx(expected).epsilon(1e-3));
  // Elastic, undamped: the disks leave with the speed they came in with.
  const auto snap = sim.snapshot();
  CHECK(snap.disks[1].velocity.x == Approx(0.05).epsilon(1e-6));
}

TEST_CASE("A square lattice under uniaxial load has E = Kn/t and no lateral strain", "[dem]") {
  // 10 x 10 disks, d = 1 mm, Kn = 1e8 N/m (series), t = 1 m: E = Kn/t = 1e8 Pa (docs/design.md).
  // Bottom and top rows prescribed; the top row starts displaced by the axial strain, the rest
  // relaxes with damping to static equilibrium. Between the prescribed rows each column is ny-1
  // springs in series, so stress = Kn*delta/((ny-1) d t) exactly = E*strain.
  const std::size_t nx = 10, ny = 10;
  const double d = 1e-3, strain = 1e-4;
  Materials mat = uniform_materials(2e8, 2500.0, 0.5, 1e12, 1e12);
  Model model = lattice_model(nx, ny, d, mat);
  LatticeSpec spec;
  spec.nx = nx, spec.ny = ny, spec.spacing = d;
  add_prescribed_rows(model, spec, {0.0, 0.0});
  const double delta = strain * static_cast<double>(ny - 1) * d;
  for (std::size_t k : model.groups[1].disks) model.disks[k].position.y -= delta;
  Model initial = model;
  SimulationOptions opt;
  opt.damping = 0.7;
  Simulation sim(model, opt);
  sim.step(20000);
  REQUIRE(sim.energies().kinetic < 1e-12 * sim.energies().elastic);
  const double load = -sim.group_load(1).force.y;  // compression the top row exerts
  const double stress = load / (static_cast<double>(nx) * d * model.thickness);
  // Axial strain measured between the prescribed rows, lateral strain between the side columns.
  const auto snap = sim.snapshot();
  double left = 0.0, right = 0.0;
  for (std::size_t iy = 0; iy < ny; ++iy) {
    const std::size_t kl = lattice_index(spec, 0, iy), kr = lattice_index(spec, nx - 1, iy);
    left += snap.disks[kl].position.x - initial.disks[kl].position.x;
    right += snap.disks[kr].position.x - initial.disks[kr].position.x;
  }
  const double lateral =
      (right - left) / static_cast<double>(ny) / (static_cast<double>(nx - 1) * d);
  CAPTURE(stress / strain, lateral);
  CHECK(stress / strain == Approx(1e8).epsilon(0.005));  // the required 0.5 %
  CHECK(std::abs(lateral) <= 0.005 * strain);
}

namespace {
// Disk 0 fixed at the origin, disk 1 touching it on +x, moving at `v`; both prescribed, so the
// contact's displacement is known exactly: Kn = Ks = 1e8 N/m.
Simulation pulled_pair(Vec2 v, double overlap, bool bonded, double nb, double sb, double mu,
                       double dt) {
  const double r = 0.5e-3;
  Materials mat = uniform_materials(2e8, 2500.0, mu, nb, sb);
  Model model;
  model.contacts = mat.contacts;
  model.add_disk({0.0, 0.0}, r, 2500.0, Phase::matrix);
  model.add_disk({2.0 * r - overlap, 0.0}, r, 2500.0, Phase::matrix);
  for (Disk& disk : model.disks) disk.fixity = Fixity::prescribed;
  model.disks[1].velocity = v;
  if (bonded) model.add_bond(0, 1);
  SimulationOptions opt;
  opt.time_step = dt;
  return Simulation(model, opt);
}
}  // namespace

TEST_CASE("A bond pulled apart breaks at its tensile strength", "[dem]") {
  // Tension grows by Kn*v*dt = 1e8 * 1e-3 * 1e-7 = 1e-2 N per step toward n_bond = 5 N.
  Simulation sim = pulled_pair({1e-3, 0.0}, 0.0, true, 5.0, 1e9, 0.5, 1e-7);
  double last_tension = 0.0;
  std::size_t steps = 0;
  while (sim.intact_bonds()[1] == 1 && steps < 10000) {
    const auto snap = sim.snapshot();
    if (!snap.contacts.empty()) last_tension = -snap.contacts[0].fn;
    sim.step();
    ++steps;
  }
  REQUIRE(sim.intact_bonds()[1] == 0);
  // The last tension carried is below n_bond by less than one step's increment (1e-2 N).
  CHECK(last_tension < 5.0);
  CHECK(last_tension > 5.0 - 1e-2 * (1.0 + 1e-9));
  const auto snap = sim.snapshot();
  CHECK(snap.contacts.empty());  // open after a tensile break: Fn = Fs = 0
}

TEST_CASE("A bond sheared breaks at its shear strength, then slips", "[dem]") {
  // Disk 1 moves along +y (tangential); |Fs| grows by Ks*v*dt = 1e-2 N per step to s_bond = 3 N.
  // The disks overlap by 1e-8 m so that after the break the Coulomb limit mu*Fn = 0.5 N holds.
  Simulation sim = pulled_pair({0.0, 1e-3}, 1e-8, true, 1e9, 3.0, 0.5, 1e-7);
  double last_shear = 0.0;
  std::size_t steps = 0;
  while (sim.intact_bonds()[1] == 1 && steps < 10000) {
    const auto snap = sim.snapshot();
    if (!snap.contacts.empty()) last_shear = std::abs(snap.contacts[0].fs);
    sim.step();
    ++steps;
  }
  REQUIRE(sim.intact_bonds()[1] == 0);
  CHECK(last_shear < 3.0);
  CHECK(last_shear > 3.0 - 1e-2 * (1.0 + 1e-9));
  const auto snap = sim.snapshot();
  REQUIRE(snap.contacts.size() == 1);
  CHECK(snap.contacts[0].broke == BondOutcome::broken_shear);
  CHECK(std::abs(snap.contacts[0].fs) == 0.5 * snap.contacts[0].fn);
}

TEST_CASE("An unbonded contact dragged sideways slips at exactly mu*Fn", "[dem]") {
  // Overlap 1e-6 m: Fn = Kn*1e-6 = 100 N, limit mu*Fn = 30 N with mu = 0.3; the shear spring
  // reaches it after 30 / (Ks v dt) = 30 / 1e-2 = 3000 steps.
  Simulation sim = pulled_pair({0.0, 1e-3}, 1e-6, false, 0.0, 0.0, 0.3, 1e-7);
  sim.step(5000);
  const auto snap = sim.snapshot();
  REQUIRE(snap.contacts.size() == 1);
  const auto& c = snap.contacts[0];
  CAPTURE(c.fn, c.fs);
  CHECK(c.fn == Approx(100.0).epsilon(1e-3));  // the overlap shrinks as disk 1 moves around 0
  // |Fs| is set to mu*Fn by the slip rule on the same step: equal to the last bit.
  CHECK(std::abs(c.fs) == 0.3 * c.fn);
}

TEST_CASE("Contact forces are equal and opposite: an isolated packing keeps its momentum",
          "[dem]") {
  // A bonded lattice with random velocities and spins and no boundaries: by Newton's third law
  // the net force is zero at every step, so total momentum stays at its initial value up to
  // round-off (tolerance 1e-12 of the momentum scale sum m|v|).
  Materials mat = uniform_materials(2e8, 2500.0, 0.5, 1e12, 1e12);
  Model model = lattice_model(12, 12, 1e-3, mat);
  shake(model, 0.05, 7);
  SimulationOptions opt;
  opt.damping = 0.0;
  Simulation sim(model, opt);
  auto momentum = [](const Snapshot& s, const Model& m) {
    double px = 0, py = 0, scale = 0;
    for (std::size_t k = 0; k < s.disks.size(); ++k) {
      px += m.disks[k].mass * s.disks[k].velocity.x;
      py += m.disks[k].mass * s.disks[k].velocity.y;
      scale += m.disks[k].mass * std::hypot(s.disks[k].velocity.x, s.disks[k].velocity.y);
    }
    return std::array<double, 3>{px, py, scale};
  };
  const auto p0 = momentum(sim.snapshot(), model);
  sim.step(2000);
  const auto snap = sim.snapshot();
  const auto p1 = momentum(snap, model);
  CHECK(std::abs(p1[0] - p0[0]) <= 1e-12 * p0[2]);
  CHECK(std::abs(p1[1] - p0[1]) <= 1e-12 * p0[2]);
  // And the per-disk net forces of the snapshot sum to zero (round-off of the force scale).
  double fx = 0, fy = 0, scale = 0;
  for (const auto& d : snap.disks)
    fx += d.force.x, fy += d.force.y, scale += std::abs(d.force.x) + std::abs(d.force.y);
  REQUIRE(scale > 0.0);
  CHECK(std::abs(fx) <= 1e-12 * scale);
  CHECK(std::abs(fy) <= 1e-12 * scale);
}

TEST_CASE("A time step far above the stable one stops with an instability error", "[dem]") {
  Materials mat = uniform_materials(2e8, 2500.0, 0.5, 1e12, 1e12);
  Model model = lattice_model(6, 6, 1e-3, mat);
  shake(model, 0.01, 3);
  SimulationOptions stable;
  stable.damping = 0.0;
  const double dt_stable = Simulation(model, stable).time_step();
  SimulationOptions opt = stable;
  opt.time_step = 5.0 * dt_stable;
  Simulation sim(model, opt);
  CHECK_THROWS_AS(sim.step(2000), DemInstabilityError);
}

TEST_CASE("Density scaling gives every free disk the requested stable time step", "[dem]") {
  // With density scaling a free disk's mass becomes k*(dt/safety)^2 (simulation.h), so a step
  // 10x the physical stable one is stable: a damped lattice under load settles without error.
  Materials mat = uniform_materials(2e8, 2500.0, 0.5, 1e12, 1e12);
  Model model = lattice_model(6, 6, 1e-3, mat);
  LatticeSpec spec;
  spec.nx = 6, spec.ny = 6, spec.spacing = 1e-3;
  add_prescribed_rows(model, spec, {0.0, -1e-3});
  const double physical = Simulation(model, {}).time_step();
  SimulationOptions opt;
  opt.density_scaling = true;
  opt.time_step = 10.0 * physical;
  Simulation sim(model, opt);
  CHECK(sim.time_step() == opt.time_step);
  CHECK_NOTHROW(sim.step(5000));
  CHECK(sim.group_load(1).force.y < 0.0);  // the top row pushes down on the lattice
  // Without scaling the same step is unstable.
  SimulationOptions plain;
  plain.time_step = opt.time_step;
  Simulation unstable(model, plain);
  CHECK_THROWS_AS(unstable.step(5000), DemInstabilityError);
}

TEST_CASE("The benchmark problem is the reference lattice", "[dem]") {
  // n x n disks, 2 n (n - 1) lattice pairs, all bonded at 1000 N; m = rho pi r^2 t with
  // r = 0.25 mm, rho = 2560, t = 1 m; dt = 0.2 sqrt(m/Kn) with Kn = 1e8 N/m (the `bench dem`
  // reference problem).
  const BenchmarkProblem p = reference_benchmark(20);
  REQUIRE(p.model.disks.size() == 400);
  CHECK(p.model.bonds.size() == 760);
  const double m = 2560.0 * std::numbers::pi * 0.25e-3 * 0.25e-3;
  CHECK(p.model.disks[0].mass == Approx(m).epsilon(1e-15));
  CHECK(p.time_step == Approx(0.2 * std::sqrt(m / 1e8)).epsilon(1e-15));
  CHECK(p.model.contacts[ContactType::matrix_matrix].kn == 1e8);
  CHECK(p.model.bonds[0].n_strength == 1000.0);
  SimulationOptions opt;
  opt.time_step = p.time_step;
  opt.damping = 0.0;
  Simulation sim(p.model, opt);
  CHECK(sim.contact_count() == 760);
  CHECK(sim.candidate_count() == 760);  // the skin (0.05 mm) keeps the diagonals (gap 0.2 mm) out
}

TEST_CASE("The full benchmark lattice runs 200 steps with its energy balance closed",
          "[dem][slow]") {
  const BenchmarkProblem p = reference_benchmark(200);
  SimulationOptions opt;
  opt.time_step = p.time_step;
  opt.damping = 0.0;
  Simulation sim(p.model, opt);
  REQUIRE(sim.contact_count() == 79600);
  sim.step(200);
  const Energies e = sim.energies();
  CHECK(std::abs(e.imbalance()) <= 1e-8 * e.boundary_work);
  CHECK(sim.intact_bonds()[1] == 79600);  // 200 steps at 0.05 m/s stretch nothing to 1000 N
}
