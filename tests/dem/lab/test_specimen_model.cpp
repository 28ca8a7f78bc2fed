// Specimen -> Model: disks from pixels, bonds between 4-neighbours by contact type, the resolution
// conversion of force-valued materials, the TOML writer, and mineral grains.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "mixlab/dem/errors.h"
#include "mixlab/dem/lab/calibration.h"
#include "mixlab/dem/lab/specimen_model.h"
#include "mixlab/dem/materials.h"
#include "mixlab/dem/specimen/mineral_cells.h"

namespace lab = mixlab::dem::lab;
namespace sp = mixlab::dem::specimen;
using mixlab::dem::ContactType;
using mixlab::dem::Materials;

namespace {

const char* two_phase_toml = R"(
[aggregate]
density_kg_per_m3 = 2560.0
kn_N_per_m = 4.0e9
ks_N_per_m = 4.0e9
[matrix]
density_kg_per_m3 = 2300.0
kn_N_per_m = 2.0e8
ks_N_per_m = 1.0e8
[wall]
kn_N_per_m = 5.0e10
ks_N_per_m = 5.0e10
[contact.AA]
friction_coefficient = 0.2
bond_normal_N = 200.0
bond_shear_N = 400.0
[contact.MM]
friction_coefficient = 0.2
bond_normal_N = 25.0
bond_shear_N = 50.0
[contact.AM]
friction_coefficient = 0.2
bond_normal_N = 20.0
bond_shear_N = 40.0
[contact.wall]
friction_coefficient = 0.5
[calibration]
pixel_mm = 0.5
thickness_mm = 50.0
)";

Materials two_phase() {
  return mixlab::dem::parse_materials(two_phase_toml, "two_phase.toml");
}

}  // namespace

TEST_CASE("Every aggregate or matrix pixel becomes a disk and every 4-neighbour pair a typed bond",
          "[dem]") {
  // 3 x 2 raster (row 0 on top):   A A M
  //                                M V A      (V = air void: no disk, no bonds)
  using P = sp::Phase;
  const sp::Raster raster(
      3, 2, 1e-3, {P::aggregate, P::aggregate, P::matrix, P::matrix, P::air_void, P::aggregate});
  const auto model = lab::specimen_model(raster, two_phase());
  REQUIRE(model.disks.size() == 5);
  // Pairs, counted by hand: horizontal A-A (AA), A-M (AM); vertical A-M (AM), M-A (AM); the void
  // breaks A-V and V-A; M-V has no partner. So 4 bonds: 1 AA + 3 AM.
  REQUIRE(model.bonds.size() == 4);
  int aa = 0, am = 0, mm = 0;
  for (const auto& b : model.bonds) {
    const ContactType t = model.type_of(b.i, b.j);
    aa += t == ContactType::aggregate_aggregate;
    am += t == ContactType::aggregate_matrix;
    mm += t == ContactType::matrix_matrix;
  }
  CHECK(aa == 1);
  CHECK(am == 3);
  CHECK(mm == 0);
  // Disk 0 is the top-left pixel: centre (-1 mm, +0.5 mm) with the origin at the raster centre.
  CHECK(model.disks[0].position.x == Approx(-1e-3));
  CHECK(model.disks[0].position.y == Approx(0.5e-3));
  CHECK(model.disks[0].radius == Approx(0.5e-3));
  // Mass rho*pi*r^2*t with the default thickness 50 mm (docs/design.md "Units and conventions").
  CHECK(model.disks[0].mass == Approx(2560.0 * M_PI * 0.25e-6 * 0.05));
  CHECK(model.disks[0].grain == 1);
  CHECK(model.disks[2].grain == -1);
}

TEST_CASE("Bond strengths scale with pixel times thickness and stiffnesses with thickness only",
          "[dem]") {
  // docs/design.md "Units and conventions": force ~ stress * d * t, Kn = E * t on a square lattice.
  lab::ResolutionConversion c;
  const Materials m = lab::at_resolution(two_phase(), 2e-3, 25e-3, &c);
  CHECK(c.calibrated);
  CHECK(c.strength_factor == Approx((2.0 / 0.5) * (25.0 / 50.0)));
  CHECK(c.stiffness_factor == Approx(0.5));
  CHECK(m.contacts[ContactType::matrix_matrix].bond_normal == Approx(25.0 * 2.0));
  CHECK(m.contacts[ContactType::aggregate_aggregate].bond_shear == Approx(400.0 * 2.0));
  CHECK(m.phase[0].kn == Approx(4.0e9 * 0.5));
  CHECK(m.contacts[ContactType::aggregate_matrix].kn ==
        Approx(mixlab::dem::series_stiffness(4.0e9, 2.0e8) * 0.5));
  CHECK(m.wall_kn == Approx(5.0e10 * 0.5));
  REQUIRE(m.pixel_mm.has_value());
  CHECK(*m.pixel_mm == Approx(2.0));
}

TEST_CASE("A materials file without calibration metadata is used as given", "[dem]") {
  Materials raw = two_phase();
  raw.pixel_mm.reset();
  raw.thickness_mm.reset();
  lab::ResolutionConversion c;
  const Materials m = lab::at_resolution(raw, 2e-3, 25e-3, &c);
  CHECK_FALSE(c.calibrated);
  CHECK(c.strength_factor == 1.0);
  CHECK(m.contacts[ContactType::matrix_matrix].bond_normal == 25.0);
}

TEST_CASE("The TOML writer gives a file the materials parser reads back to the same values",
          "[dem]") {
  const Materials a = two_phase();
  const Materials b = mixlab::dem::parse_materials(lab::materials_toml(a, {"round trip"}), "rt");
  for (std::size_t p = 0; p < 2; ++p) {
    CHECK(b.phase[p].kn == a.phase[p].kn);
    CHECK(b.phase[p].ks == a.phase[p].ks);
    CHECK(b.phase[p].density == a.phase[p].density);
  }
  for (ContactType t : mixlab::dem::all_contact_types) {
    CAPTURE(static_cast<int>(t));
    CHECK(b.contacts[t].bond_normal == a.contacts[t].bond_normal);
    CHECK(b.contacts[t].bond_shear == a.contacts[t].bond_shear);
    CHECK(b.contacts[t].friction == a.contacts[t].friction);
    CHECK(b.contacts[t].kn == a.contacts[t].kn);
  }
  CHECK(b.wall_kn == a.wall_kn);
  CHECK(*b.pixel_mm == *a.pixel_mm);
}

TEST_CASE("A specimen phase without a materials table is one clear input error", "[dem]") {
  const Materials m = mixlab::dem::parse_materials(R"(
[matrix]
density_kg_per_m3 = 2300.0
kn_N_per_m = 2.0e8
ks_N_per_m = 2.0e8
[contact.MM]
friction_coefficient = 0.2
bond_normal_N = 25.0
bond_shear_N = 50.0
)",
                                                   "matrix_only.toml");
  const sp::Raster raster = lab::uniform_raster(2, 2, 1e-3, sp::Phase::aggregate);
  CHECK_THROWS_WITH(lab::specimen_model(raster, m),
                    Catch::Contains("matrix_only.toml") && Catch::Contains("[aggregate]"));
  CHECK_THROWS_AS(lab::at_resolution(m, -1.0, 0.05), mixlab::dem::DemInputError);
  CHECK_THROWS_AS(lab::uniform_raster(0, 2, 1e-3), mixlab::dem::DemInputError);
}

// Mineral grains ([mineral_grains], specimen_model.h): AA bonds inside one mineral cell get
// bond_factor x the AA strengths, every other bond keeps the table's.
namespace {

const std::string rock_toml = R"(
[aggregate]
density_kg_per_m3 = 2650.0
kn_N_per_m = 4.0e9
ks_N_per_m = 2.0e9
[contact.AA]
friction_coefficient = 0.5
bond_normal_N = 100.0
bond_shear_N = 200.0
)";

const std::string grains_toml = R"(
[mineral_grains]
size_mm = 3.0
bond_factor = 50.0
)";

Materials rock(bool with_grains) {
  return mixlab::dem::parse_materials(rock_toml + (with_grains ? grains_toml : ""), "rock.toml");
}

// Disks of an all-disk raster are numbered row-major over the pixels (specimen_model.cpp).
struct Pixel {
  int col, row;
};
Pixel pixel_of(std::size_t disk, int width) {
  return {static_cast<int>(disk % static_cast<std::size_t>(width)),
          static_cast<int>(disk / static_cast<std::size_t>(width))};
}

// Counts of the bonds inside one mineral cell and across a cell boundary; checks each bond's
// strengths against (normal, shear) x (factor inside, 1 across).
struct BondKinds {
  int inside = 0, across = 0;
};
BondKinds check_bond_strengths(const mixlab::dem::Model& model, const sp::MineralCells& cells,
                               double normal, double shear, double factor) {
  BondKinds kinds;
  for (const auto& b : model.bonds) {
    const Pixel p = pixel_of(b.i, cells.width), q = pixel_of(b.j, cells.width);
    CAPTURE(b.i, b.j, p.col, p.row, q.col, q.row);
    REQUIRE(std::abs(p.col - q.col) + std::abs(p.row - q.row) == 1);  // 4-neighbours
    const bool inside = cells.at(p.col, p.row) == cells.at(q.col, q.row);
    (inside ? kinds.inside : kinds.across) += 1;
    CHECK(b.n_strength == (inside ? factor * normal : normal));
    CHECK(b.s_strength == (inside ? factor * shear : shear));
  }
  return kinds;
}

}  // namespace

TEST_CASE(
    "AA bonds inside one mineral cell get bond_factor times the AA strengths and the others "
    "keep them",
    "[dem][mineral_grains]") {
  const sp::Raster raster = lab::uniform_raster(20, 20, 1e-3, sp::Phase::aggregate);
  const Materials m = rock(true);
  REQUIRE(m.mineral_grains.has_value());
  CHECK(m.mineral_grains->size_mm == 3.0);
  CHECK(m.mineral_grains->bond_factor == 50.0);
  for (const std::uint64_t seed : {std::uint64_t{1}, std::uint64_t{77}}) {
    CAPTURE(seed);
    lab::SpecimenModelOptions o;
    o.mineral_seed = seed;
    const auto model = lab::specimen_model(raster, m, o);
    REQUIRE(model.disks.size() == 400);
    REQUIRE(model.bonds.size() == 2 * 20 * 19);
    const sp::MineralCells cells =
        sp::mineral_cells(20, 20, m.mineral_grains->size_mm * 1e-3 / raster.pixel_size_m(), seed);
    CHECK(cells.count == 44);  // round(400 / 9)
    // Strengths exactly (100, 200) or (5000, 10000).
    const BondKinds kinds = check_bond_strengths(model, cells, 100.0, 200.0, 50.0);
    CHECK(kinds.inside > 0);
    CHECK(kinds.across > 0);
    CHECK(kinds.inside + kinds.across == 760);
  }
  // The default seed is 1, and another seed gives another tessellation (so another bond pattern).
  const auto by_default = lab::specimen_model(raster, m);
  lab::SpecimenModelOptions o77;
  o77.mineral_seed = 77;
  const auto seeded = lab::specimen_model(raster, m, o77);
  const sp::MineralCells cells1 = sp::mineral_cells(20, 20, m.mineral_grains->size_mm, 1);
  check_bond_strengths(by_default, cells1, 100.0, 200.0, 50.0);
  bool differs = false;
  for (std::size_t k = 0; k < seeded.bonds.size(); ++k)
    differs = differs || seeded.bonds[k].n_strength != by_default.bonds[k].n_strength;
  CHECK(differs);
}

TEST_CASE("Without mineral grains every AA bond has the table's strengths",
          "[dem][mineral_grains]") {
  const sp::Raster raster = lab::uniform_raster(20, 20, 1e-3, sp::Phase::aggregate);
  const Materials m = rock(false);
  CHECK_FALSE(m.mineral_grains.has_value());
  lab::SpecimenModelOptions o;
  o.mineral_seed = 77;  // ignored without the table
  for (const auto& model : {lab::specimen_model(raster, m), lab::specimen_model(raster, m, o)}) {
    REQUIRE(model.bonds.size() == 760);
    for (const auto& b : model.bonds) {
      CHECK(b.n_strength == 100.0);
      CHECK(b.s_strength == 200.0);
    }
  }
}

TEST_CASE("strength_scale multiplies the strengths of bonds inside and across mineral cells",
          "[dem][mineral_grains]") {
  const sp::Raster raster = lab::uniform_raster(20, 20, 1e-3, sp::Phase::aggregate);
  const Materials m = rock(true);
  lab::SpecimenModelOptions o;
  o.strength_scale = 10.0;
  const auto model = lab::specimen_model(raster, m, o);
  const sp::MineralCells cells =
      sp::mineral_cells(20, 20, m.mineral_grains->size_mm * 1e-3 / raster.pixel_size_m(), 1);
  // (1000, 2000) across a cell boundary, (50000, 100000) inside a cell.
  const BondKinds kinds = check_bond_strengths(model, cells, 1000.0, 2000.0, 50.0);
  CHECK(kinds.inside > 0);
  CHECK(kinds.across > 0);
}

TEST_CASE(
    "Mineral grains leave the MM and AM bonds of a two-phase specimen at the table's "
    "strengths",
    "[dem][mineral_grains]") {
  // Columns 0-9 aggregate, 10-19 matrix: AA bonds on the left, MM on the right, AM between.
  using P = sp::Phase;
  std::vector<P> phases;
  for (int row = 0; row < 20; ++row)
    for (int col = 0; col < 20; ++col) phases.push_back(col < 10 ? P::aggregate : P::matrix);
  const sp::Raster raster(20, 20, 1e-3, phases);
  Materials m = two_phase();
  m.mineral_grains = mixlab::dem::MineralGrains{3.0, 50.0};
  const auto model = lab::specimen_model(raster, m);
  const sp::MineralCells cells = sp::mineral_cells(20, 20, 3.0, 1);
  int aa_inside = 0, mm_inside = 0, am_inside = 0;
  for (const auto& b : model.bonds) {
    const Pixel p = pixel_of(b.i, 20), q = pixel_of(b.j, 20);
    const bool inside = cells.at(p.col, p.row) == cells.at(q.col, q.row);
    const ContactType t = model.type_of(b.i, b.j);
    const auto& row = m.contacts[t];
    CAPTURE(static_cast<int>(t), inside);
    const double f = (t == ContactType::aggregate_aggregate && inside) ? 50.0 : 1.0;
    CHECK(b.n_strength == f * row.bond_normal);
    CHECK(b.s_strength == f * row.bond_shear);
    aa_inside += t == ContactType::aggregate_aggregate && inside;
    mm_inside += t == ContactType::matrix_matrix && inside;
    am_inside += t == ContactType::aggregate_matrix && inside;
  }
  // The cells straddle both phases, so the MM and AM rows are checked inside cells too.
  CHECK(aa_inside > 0);
  CHECK(mm_inside > 0);
  CHECK(am_inside > 0);
}

TEST_CASE("Mineral grains smaller than one pixel are an input error", "[dem][mineral_grains]") {
  const sp::Raster raster = lab::uniform_raster(20, 20, 1e-3, sp::Phase::aggregate);
  Materials m = mixlab::dem::parse_materials(rock_toml + R"(
[mineral_grains]
size_mm = 0.5
bond_factor = 50.0
)",
                                             "fine.toml");
  CHECK_THROWS_AS(lab::specimen_model(raster, m), mixlab::dem::DemInputError);
  CHECK_THROWS_WITH(lab::specimen_model(raster, m),
                    Catch::Contains("fine.toml") && Catch::Contains("mineral_grains.size_mm"));
  // A grain of exactly one pixel is accepted.
  m.mineral_grains->size_mm = 1.0;
  CHECK_NOTHROW(lab::specimen_model(raster, m));
  // Also when size / pixel rounds to just below 1: 0.09 / (9e-5 * 1e3) = 0.99999999999999989.
  m.mineral_grains->size_mm = 0.09;
  CHECK_NOTHROW(lab::specimen_model(lab::uniform_raster(20, 20, 9e-5, sp::Phase::aggregate), m));
}

TEST_CASE("The TOML writer keeps the mineral grain size and bond factor", "[dem][mineral_grains]") {
  const Materials a = rock(true);
  const std::string text = lab::materials_toml(a, {"round trip"});
  CAPTURE(text);
  CHECK(text.find("[mineral_grains]") != std::string::npos);
  const Materials b = mixlab::dem::parse_materials(text, "rt");
  REQUIRE(b.mineral_grains.has_value());
  CHECK(b.mineral_grains->size_mm == a.mineral_grains->size_mm);
  CHECK(b.mineral_grains->bond_factor == a.mineral_grains->bond_factor);
  CHECK(b.contacts[ContactType::aggregate_aggregate].bond_normal == 100.0);
  // The size is kept in mm as written, so sizes whose mm -> m -> mm trip is inexact (0.12 gave
  // 0.12000000000000001 when the size was held in m) read back exactly.
  for (const double size : {0.12, 0.03, 0.21, 0.45}) {
    Materials c = a;
    c.mineral_grains->size_mm = size;
    const Materials d = mixlab::dem::parse_materials(lab::materials_toml(c), "rt");
    CHECK(d.mineral_grains->size_mm == size);
  }
  // And a file without the table is written without it.
  const std::string plain = lab::materials_toml(rock(false));
  CHECK(plain.find("mineral_grains") == std::string::npos);
  CHECK_FALSE(mixlab::dem::parse_materials(plain, "rt").mineral_grains.has_value());
}

TEST_CASE("with_aggregate takes the mineral grains of the aggregate file",
          "[dem][mineral_grains]") {
  const Materials mixture = two_phase();  // records pixel 0.5 mm, thickness 50 mm
  REQUIRE_FALSE(mixture.mineral_grains.has_value());
  // Without [calibration] the aggregate file is taken as is.
  const Materials out = lab::with_aggregate(mixture, rock(true));
  REQUIRE(out.mineral_grains.has_value());
  CHECK(out.mineral_grains->size_mm == rock(true).mineral_grains->size_mm);
  CHECK(out.mineral_grains->bond_factor == 50.0);
  CHECK(out.contacts[ContactType::aggregate_aggregate].bond_normal == 100.0);
  // With [calibration] the strengths are converted to the mixture's resolution, the grain size (a
  // length) and the factor (a ratio) are not.
  const Materials calibrated = mixlab::dem::parse_materials(
      rock_toml + grains_toml + "[calibration]\npixel_mm = 1.0\nthickness_mm = 50.0\n",
      "rock.toml");
  const Materials converted = lab::with_aggregate(mixture, calibrated);
  REQUIRE(converted.mineral_grains.has_value());
  CHECK(converted.mineral_grains->size_mm == calibrated.mineral_grains->size_mm);
  CHECK(converted.mineral_grains->bond_factor == 50.0);
  CHECK(converted.contacts[ContactType::aggregate_aggregate].bond_normal == Approx(50.0));
  // An aggregate file without the table replaces the mixture's grains by none.
  Materials grained = mixture;
  grained.mineral_grains = mixlab::dem::MineralGrains{2.0, 10.0};
  CHECK_FALSE(lab::with_aggregate(grained, rock(false)).mineral_grains.has_value());
}

namespace {

// Two 2-pixel stones side by side in one row, sharing one pixel edge: labels 1 1 2 2.
sp::Raster two_touching_stones() {
  const sp::Phase a = sp::Phase::aggregate;
  return sp::Raster(4, 1, 0.5e-3, {a, a, a, a}, {1, 1, 2, 2});
}

}  // namespace

TEST_CASE("A stone-on-stone contact is unbonded unless the materials give [stone_contacts]",
          "[dem]") {
  const sp::Raster r = two_touching_stones();
  REQUIRE(r.grain_count() == 2);
  const auto plain = lab::specimen_model(r, two_phase());
  // Bonds inside each stone only: (0,1) and (2,3); the shared edge (1,2) has none.
  REQUIRE(plain.bonds.size() == 2);
  for (const auto& b : plain.bonds) CHECK(plain.disks[b.i].grain == plain.disks[b.j].grain);

  Materials glued = mixlab::dem::parse_materials(
      std::string(two_phase_toml) + "[stone_contacts]\nbond_normal_N = 7.0\nbond_shear_N = 9.0\n",
      "glued.toml");
  const auto model = lab::specimen_model(r, glued);
  REQUIRE(model.bonds.size() == 3);
  int across = 0;
  for (const auto& b : model.bonds) {
    if (model.disks[b.i].grain == model.disks[b.j].grain) {
      CHECK(b.n_strength == 200.0);  // the AA strengths inside a stone
    } else {
      ++across;
      CHECK(b.n_strength == 7.0);
      CHECK(b.s_strength == 9.0);
    }
  }
  CHECK(across == 1);
}

TEST_CASE("Stone-contact strengths convert with the resolution like every bond strength", "[dem]") {
  Materials glued = mixlab::dem::parse_materials(
      std::string(two_phase_toml) +
          "[stone_contacts]\nbond_normal_kN = 0.01\nbond_shear_N = 20.0\n",
      "glued.toml");
  // Calibrated at 0.5 mm, 50 mm thick; at 1 mm and 25 mm: x (1 / 0.5) (25 / 50) = 1.
  // At 2 mm and 50 mm: x 4 (the rule of specimen_model.h).
  const Materials at2 = lab::at_resolution(glued, 2e-3, 0.05);
  REQUIRE(at2.stone_contacts);
  CHECK(at2.stone_contacts->bond_normal == Approx(40.0));
  CHECK(at2.stone_contacts->bond_shear == Approx(80.0));
  // The TOML writer keeps the table.
  const Materials back = mixlab::dem::parse_materials(lab::materials_toml(at2), "back.toml");
  REQUIRE(back.stone_contacts);
  CHECK(back.stone_contacts->bond_normal == at2.stone_contacts->bond_normal);
}
