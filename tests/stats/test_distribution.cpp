// Tests of mixlab::stats::Distribution: parameter conventions (the known traps), agreement with
// SciPy, support edges, tails, and properties every family must have.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <boost/math/quadrature/tanh_sinh.hpp>

#include "mixlab/stats/distribution.h"
#include "mixlab/stats/errors.h"

using mixlab::stats::Distribution;
using mixlab::stats::Engine;
using mixlab::stats::Family;
using mixlab::stats::InputError;

namespace {

struct Reference {
  Family family;
  std::vector<double> parameters;
  double x, pdf, log_pdf, cdf, sf, quantile_03, mean, sd;
};

// Produced by tests/reference/stats-fit/distribution_reference.py (SciPy 1.10.1; output recorded
// in distribution_reference.out, the parameter mapping to SciPy is documented in the script).
const std::vector<Reference>& scipy_references() {
  // One row per line of distribution_reference.out.
  // clang-format off
  static const std::vector<Reference> refs = {
      {Family::normal, {2.5, 0.7}, 3.1, 0.3947074079064296, -0.9296105280414506, 0.8043170308462241, 0.19568296915377592, 2.1329196411043716, 2.5, 0.7},
      {Family::lognormal, {0.3, 0.4}, 1.7, 0.49683718768288454, -0.6994928967301737, 0.7178852270573621, 0.28211477294263787, 1.0944366925974203, 1.4622845894342247, 0.6091093247024537},
      {Family::weibull, {2.7, 1.6}, 1.2, 0.6533034874111937, -0.4257134990030498, 0.36865456117293854, 0.6313454388270614, 1.0921820139674994, 1.4228529161781336, 0.5683147469251036},
      {Family::gamma, {3.2, 0.45}, 2.0, 0.28659051860270096, -1.2497008464706052, 0.789287594763139, 0.2107124052368609, 0.9367603703813536, 1.4400000000000002, 0.8049844718999244},
      {Family::exponential, {1.8}, 0.4, 0.876154060727949, -0.13221333509788102, 0.5132477440400283, 0.4867522559599717, 0.19815274663262913, 0.5555555555555556, 0.5555555555555556},
      {Family::logistic, {-1.0, 0.6}, -0.3, 0.3017861885315482, -1.1980364973418711, 0.7625419716560975, 0.2374580283439025, -1.5083787162323221, -1.0, 1.0882796185405308},
      {Family::gumbel, {10.0, 2.5}, 13.0, 0.08914554179901939, -2.417484943786357, 0.7399340547836062, 0.26006594521639376, 9.535933102844085, 11.443039162253832, 3.20637457540466},
      {Family::loglogistic, {4.5, 2.2}, 2.9, 0.2696325391715256, -1.3106952129705502, 0.7761101376071898, 0.2238898623928102, 1.8224266678009615, 2.389420266678755, 1.0737026509543597},
      {Family::rayleigh, {1.3}, 2.1, 0.3370496898017141, -1.0875249120162558, 0.7287552496357634, 0.27124475036423656, 1.097980560170769, 1.6293083785101503, 0.8516772908306437},
      {Family::inverse_gaussian, {1.5, 4.0}, 1.1, 0.6077148208878512, -0.4980495516441441, 0.4037894857569953, 0.5962105142430046, 0.9359454954515397, 1.5, 0.9185586535436918},
      {Family::uniform, {-2.0, 3.0}, 0.5, 0.2, -1.6094379124341003, 0.5, 0.5, -0.5, 0.5, 1.4433756729740643},
      {Family::weibull3, {1.7, 3.0, 5.0}, 7.5, 0.23952554297733805, -1.4290952165556368, 0.5197680627562962, 0.48023193724370394, 6.635882840294318, 7.676733507497972, 1.620707698881166},
      {Family::lognormal3, {1.1, 0.5, -2.0}, 1.0, 0.2659604959226605, -1.3244074927983183, 0.4988927679749297, 0.5011072320250703, 0.3112759784267727, 1.4041660827908191, 1.8142174637152637},
      {Family::gamma3, {2.2, 1.5, 10.0}, 13.5, 0.16218972682605345, -1.8189884757674923, 0.6231347197594292, 0.37686528024057075, 11.885139449831213, 13.3, 2.224859546128699},
  };
  // clang-format on
  return refs;
}

std::string name_of(Family f) {
  return std::string(mixlab::stats::to_string(f));
}

}  // namespace

TEST_CASE(
    "A Weibull built as (shape, scale) has the mean scale * Gamma(1 + 1/shape), unlike GSL's "
    "(scale, shape)",
    "[stats]") {
  // GSL's gsl_ran_weibull_pdf(x, a, b) takes the scale a first; ours takes the shape first.
  // mean = scale * Gamma(1 + 1/shape) (e.g. Johnson, Kotz & Balakrishnan vol. 1, eq. 21.7).
  const Distribution d(Family::weibull, {2.0, 3.0});
  CHECK(d.parameter("shape") == 2.0);
  CHECK(d.parameter("scale") == 3.0);
  // Boost's mean and std::tgamma each round to within a few ulp.
  CHECK_THAT(d.mean(), Catch::Matchers::WithinRel(3.0 * std::tgamma(1.5), 1e-14));
  // Swapped, the mean would be 2 * Gamma(4/3) = 1.786, far from 2.659.
  CHECK_THAT(Distribution(Family::weibull, {3.0, 2.0}).mean(),
             Catch::Matchers::WithinRel(2.0 * std::tgamma(4.0 / 3.0), 1e-14));
}

TEST_CASE("A gamma distribution takes a scale, not a rate: mean = shape * scale", "[stats]") {
  // With a rate the mean would be shape / rate = 2/3 instead of 6; sd = sqrt(shape) * scale.
  const Distribution d(Family::gamma, {2.0, 3.0});
  CHECK_THAT(d.mean(), Catch::Matchers::WithinRel(6.0, 1e-14));
  CHECK_THAT(d.sd(), Catch::Matchers::WithinRel(std::sqrt(2.0) * 3.0, 1e-14));
}

TEST_CASE("Every family reproduces SciPy's pdf, log pdf, cdf, sf, quantile, mean and sd",
          "[stats]") {
  const auto& ref = GENERATE(from_range(scipy_references()));
  CAPTURE(name_of(ref.family));
  const Distribution d(ref.family, ref.parameters);
  // Both libraries evaluate these with closed forms or special functions accurate to a few ulp;
  // 1e-12 relative leaves room for the different evaluation orders (the inverse Gaussian
  // quantile is iterative in both, and agrees far better than 1e-12 at p = 0.3).
  const double tol = 1e-12;
  CHECK_THAT(d.pdf(ref.x), Catch::Matchers::WithinRel(ref.pdf, tol));
  CHECK_THAT(d.log_pdf(ref.x), Catch::Matchers::WithinRel(ref.log_pdf, tol));
  CHECK_THAT(d.cdf(ref.x), Catch::Matchers::WithinRel(ref.cdf, tol));
  CHECK_THAT(d.sf(ref.x), Catch::Matchers::WithinRel(ref.sf, tol));
  CHECK_THAT(d.quantile(0.3), Catch::Matchers::WithinRel(ref.quantile_03, tol));
  CHECK_THAT(d.mean(), Catch::Matchers::WithinRel(ref.mean, tol));
  CHECK_THAT(d.sd(), Catch::Matchers::WithinRel(ref.sd, tol));
}

TEST_CASE("quantile inverts cdf for every family across the body and the tails", "[stats]") {
  const auto& ref = GENERATE(from_range(scipy_references()));
  CAPTURE(name_of(ref.family));
  const Distribution d(ref.family, ref.parameters);
  for (double p : {1e-10, 1e-4, 0.05, 0.3, 0.5, 0.7, 0.95, 0.9999}) {
    CAPTURE(p);
    const double x = d.quantile(p);
    // Round trip p -> x -> p: cdf and quantile are each accurate to a few ulp, but x itself is
    // rounded to a double, an error of up to eps*|x|/2 that the cdf turns into pdf(x)*eps*|x|/2.
    // That term dominates where x sits far from the support's origin (the shifted families and
    // the uniform at p = 1e-10). Allowed: 1e-12 relative plus 4 times that rounding term.
    const double eps = std::numeric_limits<double>::epsilon();
    CHECK(std::abs(d.cdf(x) - p) <= 1e-12 * p + 4.0 * eps * std::abs(x) * d.pdf(x));
    // And x -> p -> x, for x inside the support.
    CHECK_THAT(d.quantile(d.cdf(x)),
               Catch::Matchers::WithinRel(x, 1e-9) || Catch::Matchers::WithinAbs(x, 1e-12));
  }
}

TEST_CASE("The density of every family integrates to one over its support", "[stats]") {
  const auto& ref = GENERATE(from_range(scipy_references()));
  CAPTURE(name_of(ref.family));
  const Distribution d(ref.family, ref.parameters);
  // tanh-sinh handles infinite ranges and end-point singularities; its error estimate is far
  // below the 1e-9 asked, which allows for the truncation at the finite ends of the quadrature.
  boost::math::quadrature::tanh_sinh<double> integrator;
  const double lo = d.support_lower(), hi = d.support_upper();
  const double area = integrator.integrate([&d](double x) { return d.pdf(x); }, lo, hi);
  CHECK_THAT(area, Catch::Matchers::WithinAbs(1.0, 1e-9));
}

TEST_CASE("A gamma density with shape below one, infinite at zero, still integrates to one",
          "[stats]") {
  const Distribution d(Family::gamma, {0.5, 2.0});
  CHECK(d.pdf(0.0) == std::numeric_limits<double>::infinity());
  boost::math::quadrature::tanh_sinh<double> integrator;
  const double area = integrator.integrate([&d](double x) { return d.pdf(x); }, 0.0,
                                           std::numeric_limits<double>::infinity());
  // The x^-1/2 singularity is integrable; tanh-sinh converges on it (same 1e-9 as above).
  CHECK_THAT(area, Catch::Matchers::WithinAbs(1.0, 1e-9));
}

TEST_CASE("log_pdf stays finite far in the tail where pdf underflows", "[stats]") {
  const Distribution d(Family::normal, {0.0, 1.0});
  CHECK(d.pdf(40.0) == 0.0);
  // -40^2/2 - log(2 pi)/2; SciPy norm.logpdf(40) = -800.9189385332047 (distribution_reference.out).
  CHECK_THAT(d.log_pdf(40.0), Catch::Matchers::WithinRel(-800.9189385332047, 1e-15));
}

TEST_CASE("sf keeps its digits in the upper tail where 1 - cdf would round to zero", "[stats]") {
  // SciPy norm.sf(10) = 7.61985302416047e-24 and gumbel_r.sf(40) = 4.248354255291589e-18
  // (distribution_reference.out); 1 - cdf would give exactly 0 in double precision.
  CHECK_THAT(Distribution(Family::normal, {0.0, 1.0}).sf(10.0),
             Catch::Matchers::WithinRel(7.61985302416047e-24, 1e-12));
  CHECK_THAT(Distribution(Family::gumbel, {0.0, 1.0}).sf(40.0),
             Catch::Matchers::WithinRel(4.248354255291589e-18, 1e-12));
  // Log-logistic closed form: sf(x) = 1 / (1 + (x/scale)^shape) = 1 / (1 + 1e12) at x = 1e6.
  CHECK_THAT(Distribution(Family::loglogistic, {2.0, 1.0}).sf(1e6),
             Catch::Matchers::WithinRel(1.0 / (1.0 + 1e12), 1e-14));
}

TEST_CASE("Outside the support the density is zero and the cdf is 0 or 1", "[stats]") {
  const Distribution w(Family::weibull3, {2.0, 1.0, 5.0});
  CHECK(w.support_lower() == 5.0);
  CHECK(w.support_upper() == std::numeric_limits<double>::infinity());
  CHECK(w.pdf(4.0) == 0.0);
  CHECK(w.log_pdf(4.0) == -std::numeric_limits<double>::infinity());
  CHECK(w.cdf(4.0) == 0.0);
  CHECK(w.sf(4.0) == 1.0);
  const Distribution u(Family::uniform, {1.0, 3.0});
  CHECK(u.pdf(0.5) == 0.0);
  CHECK(u.pdf(1.0) == 0.5);  // the support is the closed interval [min, max]
  CHECK(u.cdf(3.5) == 1.0);
  CHECK(u.sf(3.5) == 0.0);
}

TEST_CASE("quantile(0) and quantile(1) are the ends of the support", "[stats]") {
  const Distribution n(Family::normal, {0.0, 1.0});
  CHECK(n.quantile(0.0) == -std::numeric_limits<double>::infinity());
  CHECK(n.quantile(1.0) == std::numeric_limits<double>::infinity());
  const Distribution g(Family::gamma3, {2.0, 1.0, -3.0});
  CHECK(g.quantile(0.0) == -3.0);
  const Distribution u(Family::uniform, {1.0, 3.0});
  CHECK(u.quantile(1.0) == 3.0);
}

TEST_CASE("quantile rejects a probability outside [0, 1] naming the value", "[stats]") {
  const Distribution n(Family::normal, {0.0, 1.0});
  CHECK_THROWS_WITH(n.quantile(1.5), Catch::Matchers::Contains("p is 1.5, but must be in [0, 1]"));
  CHECK_THROWS_AS(n.quantile(std::numeric_limits<double>::quiet_NaN()), InputError);
}

TEST_CASE("The Weibull and gamma densities at zero follow the shape: infinite, 1/scale or zero",
          "[stats]") {
  // f(0) = (shape/scale) (0)^(shape-1) for the Weibull; x^(shape-1) e^(-x/scale) / (...) for gamma.
  CHECK(Distribution(Family::weibull, {0.5, 2.0}).pdf(0.0) ==
        std::numeric_limits<double>::infinity());
  CHECK_THAT(Distribution(Family::weibull, {1.0, 2.0}).pdf(0.0),
             Catch::Matchers::WithinRel(0.5, 1e-15));
  CHECK(Distribution(Family::weibull, {2.0, 2.0}).pdf(0.0) == 0.0);
  CHECK_THAT(Distribution(Family::gamma, {1.0, 2.0}).log_pdf(0.0),
             Catch::Matchers::WithinRel(std::log(0.5), 1e-15));
  CHECK(Distribution(Family::gamma, {2.0, 2.0}).log_pdf(0.0) ==
        -std::numeric_limits<double>::infinity());
}

TEST_CASE("A parameter out of range is rejected with a message naming family, parameter and value",
          "[stats]") {
  CHECK_THROWS_AS(Distribution(Family::weibull, {-1.0, 2.0}), InputError);
  CHECK_THROWS_WITH(Distribution(Family::weibull, {-1.0, 2.0}),
                    Catch::Matchers::Contains("weibull shape is -1, but must be > 0"));
  CHECK_THROWS_WITH(Distribution(Family::normal, {0.0, 0.0}),
                    Catch::Matchers::Contains("normal sd is 0, but must be > 0"));
  CHECK_THROWS_WITH(Distribution(Family::uniform, {2.0, 1.0}),
                    Catch::Matchers::Contains("uniform max is 1, but must be > min = 2"));
  CHECK_THROWS_WITH(Distribution(Family::gamma3, {2.0, -0.5, 1.0}),
                    Catch::Matchers::Contains("gamma3 scale is -0.5, but must be > 0"));
  CHECK_THROWS_WITH(Distribution(Family::logistic, {std::numeric_limits<double>::quiet_NaN(), 1.0}),
                    Catch::Matchers::Contains("logistic location is nan, but must be finite"));
}

TEST_CASE("Every positive parameter of every family is checked", "[stats]") {
  const auto& ref = GENERATE(from_range(scipy_references()));
  CAPTURE(name_of(ref.family));
  const auto names = mixlab::stats::parameter_names(ref.family);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < ref.parameters.size(); ++i) {
    const bool location_like = names[i] == "location" || names[i] == "meanlog" ||
                               (ref.family == Family::normal && names[i] == "mean") ||
                               ref.family == Family::uniform;
    if (location_like) continue;
    auto p = ref.parameters;
    p[i] = 0.0;
    CAPTURE(names[i]);
    CHECK_THROWS_WITH(Distribution(ref.family, p),
                      Catch::Matchers::Contains(std::string(names[i]) + " is 0, but must be > 0"));
    ++checked;
  }
  // Only the uniform family (min, max: both locations) has no parameter that must be positive.
  CHECK((checked > 0) == (ref.family != Family::uniform));
}

TEST_CASE("A wrong number of parameters is rejected", "[stats]") {
  CHECK_THROWS_WITH(Distribution(Family::weibull3, {1.0, 2.0}),
                    Catch::Matchers::Contains("weibull3 takes 3 parameters, but 2 were given"));
}

TEST_CASE("Family names round-trip and an unknown name lists the known ones", "[stats]") {
  for (Family f : mixlab::stats::all_families()) {
    CHECK(mixlab::stats::parse_family(mixlab::stats::to_string(f)) == f);
  }
  CHECK(mixlab::stats::all_families().size() == 14);
  CHECK_THROWS_WITH(mixlab::stats::parse_family("weibul"),
                    Catch::Matchers::Contains("unknown distribution 'weibul'") &&
                        Catch::Matchers::Contains("inverse_gaussian"));
}

TEST_CASE("The mean of 100000 seeded draws is within 5 standard errors of the mean", "[stats]") {
  const auto& ref = GENERATE(from_range(scipy_references()));
  CAPTURE(name_of(ref.family));
  const Distribution d(ref.family, ref.parameters);
  Engine engine(20240601);
  const std::size_t n = 100000;
  const auto xs = d.sample(engine, n);
  double sum = 0.0;
  for (double x : xs) sum += x;
  const double se = d.sd() / std::sqrt(static_cast<double>(n));
  // Every family here has a finite variance, so the sample mean is asymptotically normal with
  // standard error sd/sqrt(n); |error| > 5 se has probability 6e-7 for a correct sampler.
  CHECK(std::abs(sum / static_cast<double>(n) - d.mean()) < 5.0 * se);
}

TEST_CASE("The same seed gives bit-identical draws and another seed different ones", "[stats]") {
  const Distribution d(Family::gamma3, {2.2, 1.5, 10.0});
  Engine a(7), b(7), c(8);
  const auto xa = d.sample(a, 1000);
  const auto xb = d.sample(b, 1000);
  const auto xc = d.sample(c, 1000);
  CHECK(xa == xb);  // exact equality of doubles on purpose
  CHECK(xa != xc);
}

TEST_CASE("pdf and exp(log_pdf) agree inside the support of every family", "[stats]") {
  const auto& ref = GENERATE(from_range(scipy_references()));
  CAPTURE(name_of(ref.family));
  const Distribution d(ref.family, ref.parameters);
  for (double p : {0.01, 0.2, 0.5, 0.8, 0.99}) {
    const double x = d.quantile(p);
    CAPTURE(p, x);
    // Boost's pdf and our closed-form log pdf: both within a few ulp, the exp adds |log f| ulp.
    CHECK_THAT(std::exp(d.log_pdf(x)), Catch::Matchers::WithinRel(d.pdf(x), 1e-13));
  }
}

TEST_CASE("log_likelihood sums log_pdf and is -inf when a value is outside the support",
          "[stats]") {
  const Distribution d(Family::exponential, {2.0});
  const std::vector<double> xs = {0.5, 1.0, 2.0};
  // n log(rate) - rate * sum(x) = 3 log 2 - 2 * 3.5.
  CHECK_THAT(mixlab::stats::log_likelihood(d, xs),
             Catch::Matchers::WithinRel(3.0 * std::log(2.0) - 7.0, 1e-15));
  const std::vector<double> bad = {0.5, -1.0};
  CHECK(mixlab::stats::log_likelihood(d, bad) == -std::numeric_limits<double>::infinity());
}
