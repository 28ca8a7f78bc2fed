// Tests of the 5-95 % band (prob/include/mixlab/prob/uncertainty.h).
#include <catch2/catch.hpp>

#include <vector>

#include "mixlab/prob/errors.h"
#include "mixlab/prob/uncertainty.h"

using namespace mixlab::prob;
using mixlab::stats::Distribution;
using mixlab::stats::Family;

namespace {
CrushingModel model() {
  return {ForcePdf(2.03, 64, 24, 49),
          StrengthModel(Distribution(Family::normal, {149, 60}), 0, 349)};
}
}  // namespace

TEST_CASE("a zero covariance gives a band equal to the curve", "[prob]") {
  const std::vector<double> fbar{40, 80};
  mixlab::stats::Engine engine(3);
  BandOptions o;
  o.draws = 5;
  const auto band = band_from_covariance(model(), std::vector<double>(36, 0.0), fbar, engine, o);
  CrushingProbability p(model());
  for (std::size_t i = 0; i < fbar.size(); ++i) {
    CHECK(band.lower[i] == p.probability(fbar[i]).probability);
    CHECK(band.upper[i] == p.probability(fbar[i]).probability);
  }
}

TEST_CASE("a strength-mean uncertainty widens the band around the curve", "[prob]") {
  const std::vector<double> fbar{80};
  std::vector<double> cov(36, 0.0);
  cov[4 * 6 + 4] = 10.0 * 10.0;  // sd 10 N on h's mean
  mixlab::stats::Engine engine(3);
  const auto band = band_from_covariance(model(), cov, fbar, engine);
  const double centre = CrushingProbability(model()).probability(80).probability;
  CHECK(band.lower[0] < centre);
  CHECK(band.upper[0] > centre);
  // Same seed, same band.
  mixlab::stats::Engine again(3);
  CHECK(band_from_covariance(model(), cov, fbar, again).upper[0] == band.upper[0]);
}

TEST_CASE("a covariance of the wrong size is an InputError", "[prob]") {
  mixlab::stats::Engine engine(1);
  const std::vector<double> fbar{80};
  CHECK_THROWS_AS(band_from_covariance(model(), std::vector<double>(16, 0.0), fbar, engine),
                  InputError);
}
