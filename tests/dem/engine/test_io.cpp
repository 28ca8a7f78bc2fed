// Materials files (TOML, units in key names), VTK snapshots and CSV time series.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "helpers.h"
#include "mixlab/dem/errors.h"
#include "mixlab/dem/materials.h"
#include "mixlab/dem/output.h"
#include "mixlab/dem/simulation.h"

using namespace mixlab::dem;
using namespace mixlab::dem::test;
using Catch::Matchers::Contains;

namespace {
const std::string good = R"(
[matrix]
density_kg_per_m3 = 2400
kn_N_per_m = 2.0e8
ks_N_per_m = 1.0e8
[wall]
kn_N_per_m = 1e12
ks_N_per_m = 1e12
[contact.MM]
friction_coefficient = 0.5
bond_normal_kN = 1.5
bond_shear_N = 750
[contact.wall]
friction_coefficient = 0.0
)";
std::string replaced(const std::string& from, const std::string& to) {
  std::string s = good;
  s.replace(s.find(from), from.size(), to);
  return s;
}
}  // namespace

TEST_CASE("A materials file converts to series stiffnesses and SI strengths", "[dem]") {
  const Materials m = parse_materials(good, "good.toml");
  // Series of two equal balls: k/2 (docs/design.md "DEM contact-bond model"); kN converted to N.
  CHECK(m.contacts[ContactType::matrix_matrix].kn == 1.0e8);
  CHECK(m.contacts[ContactType::matrix_matrix].ks == 0.5e8);
  CHECK(m.contacts[ContactType::matrix_matrix].bond_normal == 1500.0);
  CHECK(m.contacts[ContactType::matrix_matrix].bond_shear == 750.0);
  CHECK(m.phase[static_cast<std::size_t>(Phase::matrix)].density == 2400.0);
}

TEST_CASE("The shipped lattice materials file parses", "[dem]") {
  const Materials m =
      load_materials(std::string(MIXLAB_SOURCE_DIR) + "/data/materials/lattice.toml");
  CHECK(m.contacts[ContactType::matrix_matrix].kn > 0.0);
  CHECK(m.has_wall);
}

TEST_CASE("A materials file with an unknown key is rejected naming the key", "[dem]") {
  CHECK_THROWS_WITH(
      parse_materials(replaced("ks_N_per_m = 1.0e8", "ks_N_per_m = 1.0e8\ncolour = 3"), "f.toml"),
      Contains("f.toml") && Contains("matrix.colour") && Contains("unknown key"));
}

TEST_CASE("A materials key without its unit is rejected with the spelling to use", "[dem]") {
  CHECK_THROWS_WITH(parse_materials(replaced("kn_N_per_m = 2.0e8", "kn = 2.0e8"), "f.toml"),
                    Contains("matrix.kn") && Contains("kn_N_per_m"));
}

TEST_CASE("A negative stiffness in a materials file is rejected", "[dem]") {
  CHECK_THROWS_AS(parse_materials(replaced("kn_N_per_m = 2.0e8", "kn_N_per_m = -2.0e8"), "f.toml"),
                  DemInputError);
  CHECK_THROWS_WITH(
      parse_materials(replaced("kn_N_per_m = 2.0e8", "kn_N_per_m = -2.0e8"), "f.toml"),
      Contains("matrix.kn_N_per_m") && Contains("must be > 0"));
}

TEST_CASE("A materials file missing a required key is rejected", "[dem]") {
  CHECK_THROWS_WITH(parse_materials(replaced("bond_shear_N = 750", ""), "f.toml"),
                    Contains("contact.MM") && Contains("bond_shear_N"));
}

namespace {
// A rock file with mineral grains (materials.h [mineral_grains]); `grains` is the table's body.
std::string rock_with_grains(const std::string& grains) {
  return R"(
[aggregate]
density_kg_per_m3 = 2650
kn_N_per_m = 4.0e9
ks_N_per_m = 2.0e9
[contact.AA]
friction_coefficient = 0.5
bond_normal_N = 100
bond_shear_N = 200
[mineral_grains]
)" + grains;
}
}  // namespace

TEST_CASE("A mineral grains table gives the grain size in mm as written and the bond factor",
          "[dem][mineral_grains]") {
  const Materials m =
      parse_materials(rock_with_grains("size_mm = 3\nbond_factor = 50\n"), "r.toml");
  REQUIRE(m.mineral_grains.has_value());
  CHECK(m.mineral_grains->size_mm == 3.0);
  CHECK(m.mineral_grains->bond_factor == 50.0);
  CHECK_FALSE(parse_materials(good, "good.toml").mineral_grains.has_value());
  // The plausible range's ends are accepted.
  CHECK_NOTHROW(parse_materials(rock_with_grains("size_mm = 0.01\nbond_factor = 1\n"), "r.toml"));
  CHECK_NOTHROW(parse_materials(rock_with_grains("size_mm = 100\nbond_factor = 1e9\n"), "r.toml"));
}

TEST_CASE("A mineral grains table with an unknown key is rejected naming the key",
          "[dem][mineral_grains]") {
  CHECK_THROWS_AS(
      parse_materials(rock_with_grains("size_mm = 3\nbond_factor = 50\ncolour = 1\n"), "r.toml"),
      DemInputError);
  CHECK_THROWS_WITH(
      parse_materials(rock_with_grains("size_mm = 3\nbond_factor = 50\ncolour = 1\n"), "r.toml"),
      Contains("r.toml") && Contains("mineral_grains.colour") && Contains("unknown key"));
}

TEST_CASE("A mineral grains table missing its bond factor is rejected", "[dem][mineral_grains]") {
  CHECK_THROWS_AS(parse_materials(rock_with_grains("size_mm = 3\n"), "r.toml"), DemInputError);
  CHECK_THROWS_WITH(parse_materials(rock_with_grains("size_mm = 3\n"), "r.toml"),
                    Contains("mineral_grains") && Contains("missing key bond_factor"));
  CHECK_THROWS_WITH(parse_materials(rock_with_grains("bond_factor = 50\n"), "r.toml"),
                    Contains("mineral_grains") && Contains("missing key size_mm"));
}

TEST_CASE("A mineral bond factor below 1 or a grain size outside 0.01-100 mm is rejected",
          "[dem][mineral_grains]") {
  CHECK_THROWS_AS(parse_materials(rock_with_grains("size_mm = 3\nbond_factor = 0.5\n"), "r.toml"),
                  DemInputError);
  CHECK_THROWS_WITH(parse_materials(rock_with_grains("size_mm = 3\nbond_factor = 0.5\n"), "r.toml"),
                    Contains("mineral_grains.bond_factor") && Contains("plausible range"));
  CHECK_THROWS_WITH(parse_materials(rock_with_grains("size_mm = 3\nbond_factor = 0\n"), "r.toml"),
                    Contains("mineral_grains.bond_factor") && Contains("must be > 0"));
  CHECK_THROWS_WITH(
      parse_materials(rock_with_grains("size_mm = 0.003\nbond_factor = 50\n"), "r.toml"),
      Contains("mineral_grains.size_mm") && Contains("plausible range"));
  CHECK_THROWS_WITH(
      parse_materials(rock_with_grains("size_mm = 3000\nbond_factor = 50\n"), "r.toml"),
      Contains("mineral_grains.size_mm") && Contains("plausible range"));
  CHECK_THROWS_WITH(parse_materials(rock_with_grains("size_mm = -3\nbond_factor = 50\n"), "r.toml"),
                    Contains("mineral_grains.size_mm") && Contains("must be > 0"));
}

TEST_CASE("A mineral grain size without its unit is rejected with the spelling size_mm",
          "[dem][mineral_grains]") {
  CHECK_THROWS_AS(parse_materials(rock_with_grains("size = 3\nbond_factor = 50\n"), "r.toml"),
                  DemInputError);
  CHECK_THROWS_WITH(parse_materials(rock_with_grains("size = 3\nbond_factor = 50\n"), "r.toml"),
                    Contains("mineral_grains.size") && Contains("write size_mm"));
}

TEST_CASE("A mineral grains table without an aggregate table is rejected",
          "[dem][mineral_grains]") {
  // `good` has only [matrix]: grains belong to the rock.
  CHECK_THROWS_AS(
      parse_materials(good + "[mineral_grains]\nsize_mm = 3\nbond_factor = 50\n", "f.toml"),
      DemInputError);
  CHECK_THROWS_WITH(
      parse_materials(good + "[mineral_grains]\nsize_mm = 3\nbond_factor = 50\n", "f.toml"),
      Contains("f.toml") && Contains("mineral_grains") && Contains("[aggregate]"));
}

TEST_CASE("A snapshot is written as VTK PolyData with disks and contacts", "[dem]") {
  Materials mat = uniform_materials(2e8, 2500.0, 0.5, 1e12, 1e12);
  Model model = lattice_model(3, 2, 1e-3, mat);
  Simulation sim(model, {});
  sim.step(3);
  const Snapshot snap = sim.snapshot();
  REQUIRE(snap.contacts.size() == 7);  // 3x2 lattice: 2*2 horizontal + 3 vertical bonds
  const auto dir = std::filesystem::temp_directory_path() / "mixlab-dem-io-test";
  std::filesystem::remove_all(dir);
  write_vtp(snap, dir / "snap.vtp");
  std::ifstream in(dir / "snap.vtp");
  std::stringstream text;
  text << in.rdbuf();
  CHECK_THAT(text.str(), Contains("NumberOfPoints=\"13\"") && Contains("NumberOfLines=\"7\"") &&
                             Contains("Name=\"grain\"") && Contains("Name=\"bonded\""));
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) files += e.is_regular_file();
  CHECK(files == 1);  // no temporary file left behind
  std::filesystem::remove_all(dir);
}

TEST_CASE("A time series CSV has one row per recorded step", "[dem]") {
  Materials mat = uniform_materials(2e8, 2500.0, 0.5, 1e12, 1e12);
  LatticeSpec spec;
  spec.nx = 4, spec.ny = 4, spec.spacing = 1e-3;
  Model model = square_lattice(spec, mat);
  add_prescribed_rows(model, spec, {0.0, -0.01});
  Simulation sim(model, {});
  TimeSeries ts;
  RunOptions run;
  run.max_steps = 250;
  run.record_every = 100;
  sim.run(run, &ts);
  REQUIRE(ts.rows.size() == 3);  // steps 100, 200 and the last one, 250
  CHECK(ts.rows.back().step == 250);
  CHECK(ts.rows.back().energies_step == 250);
  const std::string csv = time_series_csv(ts);
  CHECK_THAT(
      csv, Contains("step,time_s,bottom_fx_N") && Contains("top_uy_m") && Contains("imbalance_J"));
}

TEST_CASE("A stop trigger ends a run when the load falls below a fraction of its peak", "[dem]") {
  // Weak bonds, tension: the load rises, the lattice fails, the load drops; the run must stop
  // at the first step the load is below half its peak, well before max_steps.
  Materials mat = uniform_materials(2e8, 2500.0, 0.5, 20.0, 20.0);
  LatticeSpec spec;
  spec.nx = 8, spec.ny = 8, spec.spacing = 1e-3;
  Model model = square_lattice(spec, mat);
  add_prescribed_rows(model, spec, {0.0, 0.01});
  Simulation sim(model, {});
  RunOptions run;
  run.max_steps = 200000;
  Trigger stop;
  stop.kind = Trigger::Kind::load_below_peak_fraction;
  stop.value = 0.5;
  stop.channel = {LoadChannel::Source::group, 1, {0.0, 1.0}};  // the top row pulls up
  stop.name = "post-peak";
  run.triggers.push_back(stop);
  const RunSummary s = sim.run(run);
  REQUIRE(s.stopped);
  CHECK(s.stopped_by == "post-peak");
  CHECK(s.steps < run.max_steps);
  CHECK(sim.load(stop.channel) < 0.5 * s.peak_load[0]);
  CHECK(s.peak_load[0] > 0.0);
}

TEST_CASE("A snapshot trigger hands a snapshot to the callback on its steps", "[dem]") {
  Materials mat = uniform_materials(2e8, 2500.0, 0.5, 1e12, 1e12);
  Model model = lattice_model(4, 4, 1e-3, mat);
  shake(model, 0.01, 5);
  Simulation sim(model, {});
  RunOptions run;
  run.max_steps = 1000;
  Trigger every;
  every.kind = Trigger::Kind::every_steps;
  every.action = Trigger::Action::snapshot;
  every.value = 250;
  run.triggers.push_back(every);
  std::vector<std::size_t> steps;
  run.on_snapshot = [&](const Trigger&, const Snapshot& s) {
    steps.push_back(s.step);
    CHECK(s.energies_step == s.step);  // steps a snapshot fires on are measured
    CHECK(s.disks.size() == 16);
  };
  sim.run(run);
  CHECK(steps == std::vector<std::size_t>{250, 500, 750, 1000});
}

TEST_CASE("A model with a bad value is rejected naming the item", "[dem]") {
  Materials mat = uniform_materials(2e8, 2500.0, 0.5, 1e12, 1e12);
  Model model = lattice_model(3, 3, 1e-3, mat);
  model.disks[4].radius = -1.0;
  CHECK_THROWS_WITH(Simulation(model, {}), Contains("disks[4].radius") && Contains("must be > 0"));
  Model self = lattice_model(3, 3, 1e-3, mat);
  self.add_bond(2, 2);
  CHECK_THROWS_AS(Simulation(self, {}), DemInputError);
  SimulationOptions bad;
  bad.damping = 1.5;
  CHECK_THROWS_WITH(Simulation(lattice_model(3, 3, 1e-3, mat), bad), Contains("options.damping"));
}
