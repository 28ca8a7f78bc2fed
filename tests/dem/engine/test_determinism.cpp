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
Model breaking(std::size_t n) { return test::breaking_lattice(n, 17, 23); }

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
  REQUIRE(one.disks.size() == two.disks.size());
  std::size_t differing = 0;
  for (std::size_t k = 0; k < one.disks.size(); ++k)
    differing += one.disks[k].position.x != two.disks[k].position.x ||
                 one.disks[k].position.y != two.disks[k].position.y ||
                 one.disks[k].velocity.x != two.disks[k].velocity.x ||
                 one.disks[k].spin != two.disks[k].spin;
  CHECK(differing == 0);
  CHECK(e1.kinetic == e2.kinetic);
  CHECK(e1.breakage == e2.breakage);
  CHECK(e1.friction == e2.friction);
  REQUIRE(one.contacts.size() == two.contacts.size());
  std::size_t differing_contacts = 0;
  for (std::size_t c = 0; c < one.contacts.size(); ++c)
    differing_contacts +=
        one.contacts[c].fn != two.contacts[c].fn || one.contacts[c].fs != two.contacts[c].fs;
  CHECK(differing_contacts == 0);
  CHECK(e1.breakage > 0.0);  // bonds broke: the run exercised the break path
}
