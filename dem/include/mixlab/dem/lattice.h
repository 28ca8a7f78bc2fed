#pragma once
// The square-lattice specimen: nx x ny equal disks of diameter d (the pixel size) on a square grid,
// each bonded to its 4 neighbours. Elastically it is the engine's analytic check (docs/design.md
// "Analytic checks"): under uniaxial load along a lattice axis E = Kn/t and nu = 0 (no diagonal
// springs couple the axes). Its failure is anisotropic (docs/design.md "Known behaviour of pixel
// lattices").
#include <cstddef>

#include "mixlab/dem/materials.h"
#include "mixlab/dem/model.h"

namespace mixlab::dem {

struct LatticeSpec {
  std::size_t nx = 0;           // disks along x
  std::size_t ny = 0;           // disks along y
  double spacing = 0.0;         // m, centre distance = disk diameter (pixel size)
  double thickness = 1.0;       // m, out-of-plane thickness t
  Phase phase = Phase::matrix;  // every disk's phase (grain id 0 if aggregate, -1 if matrix)
  bool bonded = true;           // contact bonds between 4-neighbours, with the table's strengths
};

/// Disk (ix, iy) has index iy*nx + ix and centre ((ix + 1/2) d, (iy + 1/2) d), so the lattice
/// fills [0, nx d] x [0, ny d]. Density, ball stiffnesses and the contact table come from
/// `materials`. Throws DemInputError for nx or ny < 1 or a spacing that is not > 0.
Model square_lattice(const LatticeSpec& spec, const Materials& materials);

inline std::size_t lattice_index(const LatticeSpec& spec, std::size_t ix, std::size_t iy) {
  return iy * spec.nx + ix;
}

/// Loads by prescribed rows: the bottom row (group "bottom") held fixed and the top row (group
/// "top") moved at `top_velocity` (m/s). The `bench dem` reference problem and the modulus test use
/// this.
void add_prescribed_rows(Model& model, const LatticeSpec& spec, Vec2 top_velocity);

/// Loads by two segment platens, "bottom" (wall 0, fixed) and "top" (wall 1, moving at
/// `top_velocity`), wider than the lattice by one spacing on each side and touching the outer
/// disks; wall stiffness from `materials`.
void add_platens(Model& model, const LatticeSpec& spec, const Materials& materials,
                 Vec2 top_velocity);

}  // namespace mixlab::dem
