// Tests of the crushing probability P(Fbar) (prob/include/mixlab/prob/crushing.h).
#include <catch2/catch.hpp>

#include <cmath>

#include "mixlab/prob/crushing.h"
#include "mixlab/prob/errors.h"

using namespace mixlab::prob;
using mixlab::stats::Distribution;
using mixlab::stats::Family;

namespace {

// Hard limestone Superpave: Table 5.2 (a=2.03, b=64, c=24, d=49) and Table 5.5 (mean 149 N,
// sd 60 N, range [0, 349] N).
CrushingModel hard_limestone_superpave(ForcePdfConvention fc = ForcePdfConvention::as_given,
                                       StrengthConvention sc = StrengthConvention::truncated) {
  return {ForcePdf(2.03, 64, 24, 49),
          StrengthModel(Distribution(Family::normal, {149, 60}), 0, 349), fc, sc};
}

struct Reference {
  double fbar, as_given, normalized;
};

// tests/reference/prob/crush_mpmath.txt, produced by
//   /usr/bin/python3 tests/reference/prob/crush_mpmath.py
// (mpmath 1.2.1, 50 digits: inner integral by mpmath.gammainc, outer by tanh-sinh quadrature).
const Reference kMpmath[] = {
    {20, 0.0011029509087821354661, 0.0060387378225715651189},
    {40, 0.0032104156197754023181, 0.017577263026800512774},
    {60, 0.0069123816721508153742, 0.037845801037290651476},
    {80, 0.012740574038877184468, 0.069755585418388089001},
    {100, 0.020902541337507853818, 0.1144429602057722859},
    {150, 0.048988367336819451209, 0.26821493535875547936},
};

}  // namespace

TEST_CASE("P(Fbar) for hard limestone Superpave matches mpmath to 1e-10 with g as given",
          "[prob]") {
  CrushingProbability p(hard_limestone_superpave());
  for (const auto& r : kMpmath) {
    CAPTURE(r.fbar);
    const auto v = p.probability(r.fbar);
    // The acceptance tolerance: 1e-10 relative (the quadrature's requested tolerance).
    CHECK(v.probability == Approx(r.as_given).epsilon(1e-10));
    CHECK(v.error_estimate <= 1e-10 * v.probability);
  }
}

TEST_CASE("P(Fbar) for hard limestone Superpave matches mpmath to 1e-10 with g normalized",
          "[prob]") {
  CrushingProbability p(hard_limestone_superpave(ForcePdfConvention::normalized));
  for (const auto& r : kMpmath) {
    CAPTURE(r.fbar);
    CHECK(p.probability(r.fbar).probability == Approx(r.normalized).epsilon(1e-10));
  }
}

TEST_CASE("closed-form and nested quadrature of P agree to 1e-10", "[prob]") {
  CrushingProbability p(hard_limestone_superpave());
  for (const auto& r : kMpmath) {
    CAPTURE(r.fbar);
    CHECK(p.probability_nested(r.fbar).probability ==
          Approx(p.probability(r.fbar).probability).epsilon(1e-10));
  }
}

TEST_CASE("P approaches area times strength mass as Fbar grows", "[prob]") {
  CrushingProbability p(hard_limestone_superpave());
  const double area = ForcePdf(2.03, 64, 24, 49).area();
  const Distribution h(Family::normal, {149, 60});
  const double mass = h.cdf(349) - h.cdf(0);
  CHECK(p.limit() == Approx(area * mass).epsilon(1e-14));
  // At Fbar = 1e6 N, phi/Fbar <= 3.5e-4 and T(x) = T(0) - O(g(0) x): P within 1e-3 of the limit.
  CHECK(p.probability(1e6).probability == Approx(p.limit()).epsilon(1e-3));
  CHECK(p.probability(1e6).probability < p.limit());
}

TEST_CASE("renormalized strength divides P by the mass of h on the range", "[prob]") {
  CrushingProbability truncated(hard_limestone_superpave());
  CrushingProbability renorm(
      hard_limestone_superpave(ForcePdfConvention::as_given, StrengthConvention::renormalized));
  const double mass = truncated.model().strength.mass();
  CHECK(renorm.probability(80).probability ==
        Approx(truncated.probability(80).probability / mass).epsilon(1e-12));
  CHECK(renorm.limit() == Approx(ForcePdf(2.03, 64, 24, 49).area()).epsilon(1e-14));
}

TEST_CASE("P increases with Fbar", "[prob]") {
  CrushingProbability p(hard_limestone_superpave());
  double last = 0.0;
  for (double f = 5; f <= 400; f += 5) {
    const double v = p.probability(f).probability;
    CHECK(v > last);
    last = v;
  }
}

TEST_CASE("breakage limits give back their probability level", "[prob]") {
  CrushingProbability p(hard_limestone_superpave());
  const double level = GENERATE(0.01, 0.05, 0.10);
  CAPTURE(level);
  const auto lim = p.breakage_limit(level);
  REQUIRE(lim.fbar.has_value());
  // The root is found to ~1e-12 in log Fbar; P itself is accurate to 1e-10 relative.
  CHECK(p.probability(*lim.fbar).probability == Approx(level).epsilon(1e-8));
}

TEST_CASE("a breakage level at or above the limit has no Fbar", "[prob]") {
  CrushingProbability p(hard_limestone_superpave());
  CHECK_FALSE(p.breakage_limit(0.5).fbar.has_value());  // limit is about 0.18
}

TEST_CASE("an unbounded strength range is integrated to infinity", "[prob]") {
  // normal(149, 60) on [0, inf) vs [0, 349] plus the part above 349, which is at most
  // area * (1 - H(349)) = 0.18 * 4.3e-4.
  CrushingModel m = hard_limestone_superpave();
  m.strength = StrengthModel(Distribution(Family::normal, {149, 60}));
  CrushingProbability unbounded(m);
  CrushingProbability bounded(hard_limestone_superpave());
  const double diff = unbounded.probability(100).probability - bounded.probability(100).probability;
  CHECK(diff > 0.0);
  CHECK(diff < 0.1827 * Distribution(Family::normal, {149, 60}).sf(349));
}

TEST_CASE("grain probability is 1 - (1 - P)^N", "[prob]") {
  CHECK(grain_probability(0.1, 3) == Approx(1 - 0.9 * 0.9 * 0.9).epsilon(1e-15));
  CHECK(grain_probability(1e-12, 10) == Approx(1e-11).epsilon(1e-10));
  CHECK_THROWS_AS(grain_probability(0.1, 0), InputError);
  CHECK_THROWS_AS(grain_probability(1.5, 2), InputError);
}

TEST_CASE("bad crushing inputs are rejected as InputError", "[prob]") {
  const Distribution h(Family::normal, {149, 60});
  CHECK_THROWS_WITH(StrengthModel(h, 349, 0), Catch::Contains("MIN must be < MAX"));
  CHECK_THROWS_AS(StrengthModel(h, 10, 10), InputError);
  CHECK_THROWS_AS(StrengthModel(h, -1, 10), InputError);
  CrushingProbability p(hard_limestone_superpave());
  CHECK_THROWS_WITH(p.probability(0.0), Catch::Contains("fbar"));
  CHECK_THROWS_AS(p.probability(-5.0), InputError);
  CHECK_THROWS_AS(p.breakage_limit(1.0), InputError);
}

TEST_CASE("a strength density that is not a double on its range is refused with its parameters",
          "[prob]") {
  using Catch::Matchers::Contains;
  // sd = 1e-320 (a denormal): the normal density at its mean is 1 / (sd sqrt(2 pi)) = inf.
  const Distribution h(Family::normal, {149.0, 1e-320});
  CHECK_THROWS_AS(StrengthModel(h, 0.0, 349.0), InputError);
  CHECK_THROWS_WITH(StrengthModel(h, 0.0, 349.0), Contains("normal:mean=149,sd="));
}
