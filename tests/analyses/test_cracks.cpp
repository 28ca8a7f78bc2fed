// Crack counts and energy (apps/analyses/cracks.h): on a hand-made model, and on a coarse
// synthetic IDT against two independent counts (the engine's running count of broken bonds in the
// load curve, and the lab's failure classification).
#include <catch2/catch.hpp>

#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "mixlab/analyses/cracks.h"
#include "mixlab/analyses/errors.h"
#include "mixlab/dem/lab/failure.h"
#include "mixlab/dem/lab/protocol.h"
#include "mixlab/dem/lab/specimen_model.h"
#include "mixlab/dem/materials.h"
#include "mixlab/dem/specimen/synthetic.h"

namespace an = mixlab::analyses;
namespace dem = mixlab::dem;
namespace lab = mixlab::dem::lab;
namespace sp = mixlab::dem::specimen;

namespace {

// Two aggregate disks (0, 1) and two matrix disks (2, 3): bonds AA 0-1, AM 1-2, MM 2-3, AM 0-3.
dem::Model four_disks() {
  dem::Model m;
  m.add_disk({0, 0}, 5e-4, 2500, dem::Phase::aggregate, 0);
  m.add_disk({1e-3, 0}, 5e-4, 2500, dem::Phase::aggregate, 0);
  m.add_disk({1e-3, 1e-3}, 5e-4, 2300, dem::Phase::matrix);
  m.add_disk({0, 1e-3}, 5e-4, 2300, dem::Phase::matrix);
  m.add_bond(0, 1, 1, 1);
  m.add_bond(1, 2, 1, 1);
  m.add_bond(2, 3, 1, 1);
  m.add_bond(0, 3, 1, 1);
  return m;
}

dem::ContactSnapshot bonded(std::size_t i, std::size_t j, bool is_bonded) {
  dem::ContactSnapshot c;
  c.i = i, c.j = j, c.bonded = is_bonded, c.initially_bonded = true;
  return c;
}

sp::Gradation read_gradation_file(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::string line;
  std::getline(in, line);  // header sieve_mm,percent_passing
  std::vector<double> sieve, passing;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto comma = line.find(',');
    sieve.push_back(std::stod(line.substr(0, comma)) * 1e-3);
    passing.push_back(std::stod(line.substr(comma + 1)));
  }
  return sp::Gradation(sieve, passing);
}

}  // namespace

TEST_CASE("count_cracks counts broken bonds by type, including separated ones, as shares of 100",
          "[analyses]") {
  const dem::Model m = four_disks();
  dem::Snapshot s;
  s.disks.resize(4);
  // AA 0-1 intact; AM 1-2 listed but broken; MM 2-3 intact; AM 0-3 absent (disks separated)
  s.contacts = {bonded(0, 1, true), bonded(1, 2, false), bonded(2, 3, true)};
  const an::CrackCounts c = an::count_cracks(m, s);
  CHECK(c.initial == std::array<std::size_t, 3>{1, 1, 2});
  CHECK(c.broken == std::array<std::size_t, 3>{0, 0, 2});
  CHECK(c.total_broken == 2);
  CHECK(c.percent == std::array<double, 3>{0.0, 0.0, 100.0});
  CHECK(c.percent_of_initial[2] == 100.0);
  dem::Snapshot small;
  small.disks.resize(2);
  CHECK_THROWS_AS(an::count_cracks(m, small), an::AnalysisInputError);
}

TEST_CASE("energy_to_peak of a linear curve is half the peak stress times the peak strain",
          "[analyses]") {
  // P = k u up to u = 1 mm, k = 5 kN/mm; D = 0.1 m, t = 0.05 m. The trapezoid rule is exact for a
  // straight line: E = 1/2 * 2 P/(pi D t) * u/D.
  std::vector<lab::LoadPoint> curve;
  for (int i = 0; i <= 10; ++i) {
    lab::LoadPoint p;
    p.displacement = 1e-4 * i;
    p.load = 5e6 * p.displacement;
    curve.push_back(p);
  }
  curve.push_back(curve.back());  // a point after the peak does not count
  curve.back().displacement = 2e-3;
  const double peak_stress = 2 * 5000.0 / (M_PI * 0.1 * 0.05);
  const double expected = 0.5 * peak_stress * (1e-3 / 0.1);
  CHECK(an::energy_to_peak(curve, 10, lab::LabTest::idt, 0.1, 0.1, 0.05) ==
        Approx(expected).epsilon(1e-12));
  CHECK_THROWS_AS(an::energy_to_peak(curve, 99, lab::LabTest::idt, 0.1, 0.1, 0.05),
                  an::AnalysisInputError);
}

TEST_CASE("crack counts of a synthetic IDT add to 100 % and match the engine's own count",
          "[analyses]") {
  // PFC at 2 mm pixels (about 2000 disks, a few seconds), the uncalibrated hard-limestone preset.
  const std::string root = MIXLAB_SOURCE_DIR;
  sp::SynthesisOptions o;
  o.geometry = sp::Geometry::disk100;
  o.pixel_size_m = 2e-3;
  std::mt19937_64 engine(3);
  const sp::SyntheticSpecimen syn =
      sp::synthesize_specimen(read_gradation_file(root + "/data/gradations/pfc.csv"), o, engine);
  const dem::Materials raw =
      dem::load_materials(root + "/data/materials/presets/mixture-hard_limestone.toml");
  const dem::Materials mat = lab::at_resolution(raw, 2e-3, 0.05);
  dem::Model model = lab::specimen_model(syn.raster, mat, {});
  lab::add_loading_walls(model, lab::LabTest::idt, mat);
  lab::LabOptions lo;
  lo.stage_snapshots = false;
  lo.threads = 1;
  const lab::LabResult r = lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, lo);
  const an::CrackCounts c = an::count_cracks(model, r.final_snapshot);
  REQUIRE(c.total_broken > 0);
  CHECK(c.percent[0] + c.percent[1] + c.percent[2] == Approx(100.0).epsilon(1e-12));
  // The engine counts broken bonds as they break (LoadPoint::broken at the last record, which is
  // the final step: the run stops at a record).
  REQUIRE_FALSE(r.curve.empty());
  CHECK(r.curve.back().step == r.final_snapshot.step);
  for (std::size_t t = 0; t < 3; ++t) {
    CAPTURE(t);
    CHECK(c.broken[t] == r.curve.back().broken[t]);
    CHECK(c.broken[t] == r.failure_at_end.by_type[t].total());
    CHECK(c.initial[t] == r.failure_at_end.initial_bonds[t]);
  }
}
