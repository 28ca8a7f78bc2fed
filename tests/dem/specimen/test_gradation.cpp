// Gradations and the comparison of grains with one (gradation.h).
#include <cmath>
#include <numbers>
#include <vector>

#include <catch2/catch.hpp>

#include "gradation_file.h"
#include "mixlab/dem/specimen/errors.h"
#include "mixlab/dem/specimen/gradation.h"

using namespace mixlab::dem::specimen;

namespace {

GrainSize grain_of_diameter(double d_m) {
  GrainSize g;
  g.equivalent_diameter_m = d_m;
  g.area_m2 = std::numbers::pi * d_m * d_m / 4.0;
  return g;
}

}  // namespace

TEST_CASE("The four shipped gradations are valid sieve curves", "[dem]") {
  const std::string name = GENERATE("superpave-c", "cmhb-c", "pfc", "type-d");
  CAPTURE(name);
  CHECK_NOTHROW(testing::shipped_gradation(name));
}

TEST_CASE("A gradation that is not a sieve curve is rejected", "[dem]") {
  std::vector<double> sieves{19e-3, 12.5e-3, 4.75e-3};
  std::vector<double> percent{100, 80, 40};
  SECTION("sizes not descending") {
    sieves = {12.5e-3, 19e-3, 4.75e-3};
  }
  SECTION("a repeated size") {
    sieves = {19e-3, 19e-3, 4.75e-3};
  }
  SECTION("a size of zero") {
    sieves = {19e-3, 12.5e-3, 0.0};
  }
  SECTION("percent above 100") {
    percent = {100, 120, 40};
  }
  SECTION("negative percent") {
    percent = {100, 80, -1};
  }
  SECTION("percent increasing as the size falls") {
    percent = {100, 40, 80};
  }
  SECTION("largest sieve below 100 %") {
    percent = {95, 80, 40};
  }
  SECTION("one percent missing") {
    percent = {100, 80};
  }
  SECTION("a single sieve") {
    sieves = {19e-3};
    percent = {100};
  }
  CHECK_THROWS_AS(Gradation(sieves, percent), SpecimenInputError);
}

TEST_CASE("Percent passing is interpolated linearly in log size between sieves", "[dem]") {
  const Gradation g({20e-3, 5e-3}, {100, 40});
  CHECK(g.percent_passing_at(20e-3) == 100.0);
  CHECK(g.percent_passing_at(5e-3) == 40.0);
  // The geometric mean of the two sizes is half way on a semi-log chart.
  CHECK(g.percent_passing_at(10e-3) == Approx(70.0).epsilon(1e-12));
  CHECK_THROWS_AS(g.percent_passing_at(25e-3), SpecimenInputError);
  CHECK_THROWS_AS(g.percent_passing_at(1e-3), SpecimenInputError);
}

TEST_CASE("The coarse sieves end at the cut-off, added when it is not a sieve", "[dem]") {
  const Gradation g({19e-3, 9.5e-3, 4.75e-3, 2.36e-3}, {100, 60, 30, 20});
  CHECK(coarse_sieves(g, 2.36e-3) == std::vector<double>{19e-3, 9.5e-3, 4.75e-3, 2.36e-3});
  CHECK(coarse_sieves(g, 3e-3) == std::vector<double>{19e-3, 9.5e-3, 4.75e-3, 3e-3});
  CHECK_THROWS_AS(coarse_sieves(g, 1e-3), SpecimenInputError);   // below the smallest sieve
  CHECK_THROWS_AS(coarse_sieves(g, 19e-3), SpecimenInputError);  // nothing coarser
}

TEST_CASE("Grains are compared with the coarse part of the gradation rescaled to 100 %", "[dem]") {
  const Gradation g({19e-3, 9.5e-3, 4.75e-3, 2.36e-3}, {100, 60, 30, 20});
  // Two grains of equal area in 9.5-19 mm, two in 4.75-9.5 mm: areas a1 = a2 = pi/4 (12 mm)^2,
  // a3 = a4 = pi/4 (6 mm)^2, so passing 9.5 mm is 2 a3 / (2 a1 + 2 a3) = 36 / 180 = 20 %.
  const std::vector<GrainSize> grains{grain_of_diameter(12e-3), grain_of_diameter(12e-3),
                                      grain_of_diameter(6e-3), grain_of_diameter(6e-3)};
  const auto rows = compare_gradation(grains, g, 2.36e-3);
  REQUIRE(rows.size() == 4);
  CHECK(rows[0].achieved_percent == Approx(100.0));
  CHECK(rows[1].achieved_percent == Approx(20.0));
  CHECK(rows[2].achieved_percent == 0.0);
  CHECK(rows[3].achieved_percent == 0.0);
  // target_coarse(s) = 100 (P(s) - P(cut)) / (100 - P(cut)) with P(cut) = 20.
  CHECK(rows[0].target_percent == Approx(100.0));
  CHECK(rows[1].target_percent == Approx(50.0));
  CHECK(rows[2].target_percent == Approx(12.5));
  CHECK(rows[3].target_percent == Approx(0.0));
  CHECK(rows[1].gradation_percent == 60.0);
}
