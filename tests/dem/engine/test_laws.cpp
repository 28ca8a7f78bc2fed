// Contact laws on their own (laws.h): the thresholds are exact because the evaluators compare the
// trial force with the strength directly. Stiffnesses and strengths are powers of two here so that
// kn*overlap is exact in floating point and "exactly at the strength" is a representable case.
#include <catch2/catch.hpp>

#include <cmath>

#include "mixlab/dem/laws.h"

using namespace mixlab::dem;
using Law = laws::PfcContactBondModel;

namespace {
const Law::Params p{{1024.0}, {512.0, 0.5}};    // Kn = 1024 N/m, Ks = 512 N/m, mu = 0.5
const laws::ContactBond::State bond{2.0, 4.0};  // n_bond = 2 N, s_bond = 4 N
// Kinematics of a step from overlap o_old to o with tangential increment dus.
laws::Kinematics kin(double o, double o_old, double dus) {
  return {o, o_old, o - o_old, dus};
}
}  // namespace

TEST_CASE("A contact bond holds a tension just below its normal strength", "[dem]") {
  // -Fn = 1024 * overlap; overlap = -2/1024 gives -Fn = 2 N = n_bond exactly.
  const double at = -2.0 / 1024.0;
  const double below = std::nextafter(at, 0.0);
  const auto r = Law::evaluate(p, bond, true, 0.0, kin(below, 0.0, 0.0));
  CHECK(r.broken == BondOutcome::intact);
  CHECK(r.fn == 1024.0 * below);
  CHECK(-r.fn < 2.0);
}

TEST_CASE("A contact bond breaks in tension exactly at its normal strength", "[dem]") {
  const double at = -2.0 / 1024.0;
  const auto r = Law::evaluate(p, bond, true, 0.0, kin(at, 0.0, 0.0));
  CHECK(r.broken == BondOutcome::broken_tension);
  // After a tensile break the contact is open: Fn = Fs = 0 (docs/design.md "DEM contact-bond
  // model").
  CHECK(r.fn == 0.0);
  CHECK(r.fs == 0.0);
}

TEST_CASE("A contact bond breaks in shear exactly at its shear strength", "[dem]") {
  // Fs_trial = 0 - Ks*dus = -512 * dus; dus = -4/512 gives Fs_trial = 4 N = s_bond.
  const double dus_at = -4.0 / 512.0;
  const auto held = Law::evaluate(p, bond, true, 0.0, kin(0.001, 0.0, std::nextafter(dus_at, 0.0)));
  CHECK(held.broken == BondOutcome::intact);
  const auto r = Law::evaluate(p, bond, true, 0.0, kin(0.001, 0.0, dus_at));
  CHECK(r.broken == BondOutcome::broken_shear);
  // From the breaking step the slip rule applies: 4 N > mu*Fn = 0.5 * 1024 * 0.001 = 0.512 N.
  CHECK(r.fn == 1024.0 * 0.001);
  CHECK(r.slipped);
  CHECK(r.fs == 0.5 * r.fn);
}

TEST_CASE("An unbonded contact slips at exactly mu times its normal force", "[dem]") {
  const double overlap = 0.003;
  const auto r = Law::evaluate(p, bond, false, 1.0, kin(overlap, overlap, 0.05));  // trial -24.6 N
  CHECK(r.slipped);
  CHECK(r.fs == -(0.5 * (1024.0 * overlap)));
  // Below the limit it sticks: the trial force is kept.
  const auto s = Law::evaluate(p, bond, false, 0.0, kin(overlap, overlap, -0.001));
  CHECK_FALSE(s.slipped);
  CHECK(s.fs == 0.512);
}

TEST_CASE("An unbonded contact carries no tension", "[dem]") {
  const auto r = Law::evaluate(p, bond, false, 0.0, kin(-0.001, -0.001, 0.0));
  CHECK(r.fn == 0.0);
  CHECK(r.energy == 0.0);
}

TEST_CASE("An elastic step dissipates nothing and a slip dissipates the trapezoid excess",
          "[dem]") {
  // Sticking: the cut energy is zero by construction.
  const auto stick = Law::evaluate(p, bond, false, 0.1, kin(0.002, 0.001, 0.0001));
  CHECK(stick.dissipated == 0.0);
  // Slipping from Fs_old = 1 N: trial = 1 - 512*0.01 = -4.12 N, limit 0.5*1024*0.002 = 1.024 N.
  // D = (f_trial - f_new)(f_old + f_new)/(2 Ks) = (-4.12 + 1.024)(1 - 1.024)/1024.
  const auto slip = Law::evaluate(p, bond, false, 1.0, kin(0.002, 0.002, 0.01));
  CHECK(slip.fs == -1.024);
  CHECK(slip.dissipated == Approx((-4.12 + 1.024) * (1.0 - 1.024) / 1024.0).epsilon(1e-14));
}

TEST_CASE("The law's stiffness gives the time step's stiffness and the spring energy", "[dem]") {
  // Kn = 1024 N/m, Ks = 512 N/m: the translational stiffness is the larger, the rotational Ks r^2.
  CHECK(laws::LinearNormal::stiffness(p.normal) == 1024.0);
  CHECK(laws::CoulombShear::stiffness(p.shear) == 512.0);
  CHECK(Law::translational_stiffness(p) == 1024.0);
  CHECK(Law::translational_stiffness(Law::Params{{256.0}, {512.0, 0.5}}) == 512.0);
  CHECK(Law::rotational_stiffness(p, 0.25) == 512.0 * 0.25 * 0.25);
  CHECK(Law::rotational_stiffness(p, 1.0) == 512.0);
  // Fn = 2 N, Fs = 4 N: 4 / 2048 + 16 / 1024 J.
  CHECK(Law::spring_energy(p, 2.0, 4.0) == 4.0 / 2048.0 + 16.0 / 1024.0);
}
