// Determinism: the engine orders disks by position internally and gathers forces per disk in a
// fixed order, so renumbering the model or changing the thread count gives the same bits.
#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <numeric>

#include "helpers.h"
#include "mixlab/dem/simulation.h"

using namespace mixlab::dem;
using namespace mixlab::dem::test;

namespace {

// A lattice with per-bond random strengths, perturbed velocities, pulled until bonds break.
Model breaking(std::size_t n) {
  return test::breaking_lattice(n, 17, 23);
}

// How many disks (position, velocity or spin) and contacts (fn or fs) of two snapshots of the same
// model differ in any bit; the snapshots must have the same sizes.
std::pair<std::size_t, std::size_t> differences(const Snapshot& a, const Snapshot& b) {
  REQUIRE(a.disks.size() == b.disks.size());
  REQUIRE(a.contacts.size() == b.contacts.size());
  std::size_t disks = 0, contacts = 0;
  for (std::size_t k = 0; k < a.disks.size(); ++k)
    disks += a.disks[k].position.x != b.disks[k].position.x ||
             a.disks[k].position.y != b.disks[k].position.y ||
             a.disks[k].velocity.x != b.disks[k].velocity.x ||
             a.disks[k].velocity.y != b.disks[k].velocity.y || a.disks[k].spin != b.disks[k].spin;
  for (std::size_t c = 0; c < a.contacts.size(); ++c)
    contacts += a.contacts[c].fn != b.contacts[c].fn || a.contacts[c].fs != b.contacts[c].fs;
  return {disks, contacts};
}

}  // namespace

TEST_CASE("Renumbering the disks gives bit-identical results", "[dem]") {
  Model a = breaking(12);
  // b: the same disks in a shuffled order, bonds remapped and listed in reverse with i, j swapped.
  std::vector<std::size_t> perm(a.disks.size());
  std::iota(perm.begin(), perm.end(), std::size_t{0});
  std::mt19937_64 rng(99);
  for (std::size_t k = perm.size() - 1; k > 0; --k)
    std::swap(perm[k], perm[static_cast<std::size_t>(uniform01(rng) * static_cast<double>(k + 1))]);
  Model b = a;  // b.disks[perm[k]] = a.disks[k]
  for (std::size_t k = 0; k < perm.size(); ++k) b.disks[perm[k]] = a.disks[k];
  b.bonds.clear();
  for (auto it = a.bonds.rbegin(); it != a.bonds.rend(); ++it)
    b.bonds.push_back(Bond{perm[it->j], perm[it->i], it->n_strength, it->s_strength});
  for (DiskGroup& g : b.groups)
    for (std::size_t& k : g.disks) k = perm[k];
  Simulation sa(a, {}), sb(b, {});
  sa.step(3000);
  sb.step(3000);
  REQUIRE(sa.intact_bonds()[1] < sa.initial_bonds()[1]);
  const Snapshot pa = sa.snapshot(), pb = sb.snapshot();
  for (std::size_t k = 0; k < perm.size(); ++k) {
    CHECK(pa.disks[k].position.x == pb.disks[perm[k]].position.x);
    CHECK(pa.disks[k].position.y == pb.disks[perm[k]].position.y);
    CHECK(pa.disks[k].spin == pb.disks[perm[k]].spin);
  }
  CHECK(sa.energies().breakage == sb.energies().breakage);
  CHECK(sa.intact_bonds() == sb.intact_bonds());
}

TEST_CASE("One and two OpenMP threads give bit-identical results", "[dem]") {
  const Model model = breaking(40);
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    SimulationOptions opt;
    opt.min_parallel_disks = 0;  // 1600 disks: force the parallel loops on
    Simulation sim(model, opt);
    sim.step(1000);
    return std::make_pair(sim.snapshot(), sim.energies());
  };
  const auto [one, e1] = run(1);
  const auto [two, e2] = run(2);
  omp_set_num_threads(omp_get_num_procs());
  const auto [differing, differing_contacts] = differences(one, two);
  CHECK(differing == 0);
  CHECK(e1.kinetic == e2.kinetic);
  CHECK(e1.breakage == e2.breakage);
  CHECK(e1.friction == e2.friction);
  CHECK(differing_contacts == 0);
  CHECK(e1.breakage > 0.0);  // bonds broke: the run exercised the break path
}

TEST_CASE("Every SIMD width of the contact loop gives the general contact law's bits", "[dem]") {
  // simulation.h: the fast paths' lanes do the scalar operations in the scalar order, and a
  // group that is not all intact bonds goes through the general law. The reference is
  // Simd::none (every contact through the law). A width the CPU lacks falls back to a narrower
  // one, so on such a CPU the wider cases repeat a narrower check. Aggregate blocks with stiffer
  // AA and AM rows make groups of mixed contact types (the per-lane stiffness branch); the
  // breaking bonds send groups down the slow path part way through.
  Model model = breaking(40);
  for (std::size_t k = 0; k < model.disks.size(); ++k)
    if ((k / 7) % 3 == 0) model.disks[k].phase = Phase::aggregate, model.disks[k].grain = 0;
  model.contacts[ContactType::aggregate_aggregate].kn *= 2.0;
  model.contacts[ContactType::aggregate_aggregate].ks *= 2.0;
  model.contacts[ContactType::aggregate_matrix].kn *= 1.5;
  model.contacts[ContactType::aggregate_matrix].ks *= 1.5;
  auto run = [&](Simd simd) {
    SimulationOptions opt;
    opt.simd = simd;
    Simulation sim(model, opt);
    sim.step(1500);
    return std::make_pair(sim.snapshot(), sim.energies());
  };
  const auto [ref, eref] = run(Simd::none);
  REQUIRE(eref.breakage > 0.0);  // bonds broke: the slow path ran beside the fast one
  for (Simd simd : {Simd::sse2, Simd::avx, Simd::best}) {
    CAPTURE(static_cast<int>(simd));
    const auto [got, e] = run(simd);
    const auto [differing, differing_contacts] = differences(got, ref);
    CHECK(differing == 0);
    CHECK(e.kinetic == eref.kinetic);
    CHECK(e.elastic == eref.elastic);
    CHECK(e.breakage == eref.breakage);
    CHECK(differing_contacts == 0);
  }
}
