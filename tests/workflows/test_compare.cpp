// Comparison arithmetic of compare.h on hand-made curves whose answers follow from the
// definitions by hand (exact binary fractions, so the checks are exact or to 1e-12).
#include <catch2/catch.hpp>

#include <vector>

#include "mixlab/workflows/compare.h"

using mixlab::workflows::compare_curves;
using mixlab::workflows::first_crossing;

TEST_CASE("the curves part at the first force where the difference exceeds the tolerance",
          "[workflows]") {
  const std::vector<double> fbar{10, 20, 30, 40, 50};
  const std::vector<double> analytic{0.0, 0.1, 0.2, 0.3, 0.4};
  // differences: +0.01, -0.03, +0.02, +0.25, +0.5 -> parts at 40 N with tolerance 0.05
  const std::vector<double> dem{0.01, 0.07, 0.22, 0.55, 0.9};
  const auto c = compare_curves(fbar, dem, analytic, 0.05);
  REQUIRE(c.parting_index);
  CHECK(*c.parting_index == 3);
  CHECK(*c.parting_fbar == 40.0);
  CHECK(*c.agreement_upto_fbar == 30.0);
  CHECK(c.largest_agreement_difference == Approx(0.03).margin(1e-12));
  CHECK(c.largest_agreement_signed == Approx(-0.03).margin(1e-12));
  CHECK(c.largest_difference == Approx(0.5).margin(1e-12));
  CHECK(c.largest_difference_fbar == 50.0);
}

TEST_CASE("curves that never differ by more than the tolerance do not part", "[workflows]") {
  const std::vector<double> fbar{1, 2, 3};
  const std::vector<double> a{0.0, 0.5, 1.0};
  const std::vector<double> d{0.01, 0.5, 0.96};
  const auto c = compare_curves(fbar, d, a, 0.05);
  CHECK_FALSE(c.parting_index);
  CHECK_FALSE(c.parting_fbar);
  CHECK(*c.agreement_upto_fbar == 3.0);
  CHECK(c.largest_agreement_difference == Approx(0.04).margin(1e-12));
}

TEST_CASE("a DEM breakage limit is the linear interpolation at the first crossing", "[workflows]") {
  const std::vector<double> x{0, 10, 20, 30};
  const std::vector<double> y{0.0, 0.1, 0.3, 0.2};
  // level 0.05 between (0, 0) and (10, 0.1): x = 5; level 0.2 between (10, .1) and (20, .3): 15
  CHECK(*first_crossing(x, y, 0.05) == Approx(5.0).margin(1e-12));
  CHECK(*first_crossing(x, y, 0.2) == Approx(15.0).margin(1e-12));
  CHECK_FALSE(first_crossing(x, y, 0.5));
}

TEST_CASE("comparison inputs of different lengths or unsorted forces are rejected", "[workflows]") {
  const std::vector<double> f{1, 2}, g{2, 1}, one{0.5};
  CHECK_THROWS_AS(compare_curves(f, one, f, 0.05), std::invalid_argument);
  CHECK_THROWS_AS(compare_curves(g, f, f, 0.05), std::invalid_argument);
  CHECK_THROWS_AS(compare_curves(f, f, f, 0.0), std::invalid_argument);
}
