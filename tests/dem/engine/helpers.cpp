#include "helpers.h"

namespace mixlab::dem::test {

Materials uniform_materials(double kn_ball, double rho, double mu, double nb, double sb,
                            double kwall) {
  Materials m;
  m.source = "test";
  PhaseMaterial& p = m.phase[static_cast<std::size_t>(Phase::matrix)];
  p = {rho, kn_ball, kn_ball, true};
  m.phase[static_cast<std::size_t>(Phase::aggregate)] = p;
  m.wall_kn = m.wall_ks = kwall;
  m.has_wall = true;
  for (ContactType t : {ContactType::aggregate_aggregate, ContactType::matrix_matrix,
                        ContactType::aggregate_matrix}) {
    m.contacts[t] = ContactParams{0.5 * kn_ball, 0.5 * kn_ball, mu, nb, sb};
  }
  m.contacts[ContactType::aggregate_wall].friction = mu;
  m.contacts[ContactType::matrix_wall].friction = mu;
  return m;
}

Model lattice_model(std::size_t nx, std::size_t ny, double d, const Materials& m) {
  LatticeSpec spec;
  spec.nx = nx;
  spec.ny = ny;
  spec.spacing = d;
  return square_lattice(spec, m);
}

double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

void shake(Model& model, double v, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (Disk& d : model.disks) {
    if (d.fixity != Fixity::free) continue;
    d.velocity = {v * (2.0 * uniform01(rng) - 1.0), v * (2.0 * uniform01(rng) - 1.0)};
    d.spin = v / d.radius * (2.0 * uniform01(rng) - 1.0);
  }
}

Model breaking_lattice(std::size_t n, std::uint64_t strength_seed, std::uint64_t shake_seed) {
  Materials mat = uniform_materials(2e8, 2500.0, 0.5, 40.0, 40.0);
  Model model = lattice_model(n, n, 1e-3, mat);
  std::mt19937_64 rng(strength_seed);
  for (Bond& b : model.bonds) {
    b.n_strength = 20.0 + 40.0 * uniform01(rng);
    b.s_strength = 20.0 + 40.0 * uniform01(rng);
  }
  LatticeSpec spec;
  spec.nx = n, spec.ny = n, spec.spacing = 1e-3;
  add_prescribed_rows(model, spec, {0.0, 0.02});
  shake(model, 0.05, shake_seed);
  return model;
}

}  // namespace mixlab::dem::test
