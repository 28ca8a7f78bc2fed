// Tests of families as data (family.h): the built-in table's records, and a family that exists
// only in this file. The half-normal below is one FamilyTraits record and nothing else; it is
// built, fitted and tested for goodness of fit through the same public functions as a built-in
// family, which is what adding a family to stats/src/families.cpp amounts to.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include <boost/math/special_functions/erf.hpp>

#include "mixlab/stats/distribution.h"
#include "mixlab/stats/errors.h"
#include "mixlab/stats/family.h"
#include "mixlab/stats/fit.h"
#include "mixlab/stats/fit_report.h"
#include "mixlab/stats/gof.h"

using namespace mixlab::stats;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

// ---- the test-only family: half-normal, |Z| sigma for Z standard normal, x >= 0 ----------------
// f = sqrt(2/pi) / sigma exp(-x^2 / (2 sigma^2)), F = erf(x / (sigma sqrt 2)), mean sigma
// sqrt(2/pi), sd sigma sqrt(1 - 2/pi). MLE sigma^2 = mean(x^2); its observed information is
// 2n / sigma^2, so the standard error is sigma / sqrt(2n).

using Params = std::span<const double>;
constexpr double sqrt2 = std::numbers::sqrt2;

double half_normal_log_pdf(Params p, double y) {
  const double z = y / p[0];
  return 0.5 * std::log(2.0 / std::numbers::pi) - std::log(p[0]) - 0.5 * z * z;
}
double half_normal_pdf(Params p, double y) {
  return std::exp(half_normal_log_pdf(p, y));
}
double half_normal_cdf(Params p, double y) {
  return std::erf(y / (p[0] * sqrt2));
}
double half_normal_sf(Params p, double y) {
  return std::erfc(y / (p[0] * sqrt2));
}
double half_normal_quantile(Params p, double q) {
  return p[0] * sqrt2 * boost::math::erf_inv(q);
}
double half_normal_mean(Params p) {
  return p[0] * std::sqrt(2.0 / std::numbers::pi);
}
double half_normal_sd(Params p) {
  return p[0] * std::sqrt(1.0 - 2.0 / std::numbers::pi);
}
double mean_square(std::span<const double> x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return s / static_cast<double>(x.size());
}
ParameterEstimate half_normal_mle(std::span<const double> x, const FitOptions&) {
  return {{std::sqrt(mean_square(x))}, {true, 0, "closed form"}};
}
std::vector<double> half_normal_moments(std::span<const double> x) {
  double s = 0.0;
  for (double v : x) s += v;
  return {s / static_cast<double>(x.size()) / std::sqrt(2.0 / std::numbers::pi)};
}
double zero(Params) {
  return 0.0;
}
double infinity(Params) {
  return std::numeric_limits<double>::infinity();
}

constexpr std::array<std::string_view, 1> half_normal_names = {"sigma"};
constexpr std::array<ParameterKind, 1> half_normal_kinds = {ParameterKind::positive};

// The registration: one record, one handle.
constexpr FamilyTraits half_normal_traits{
    .name = "half_normal",
    .parameter_names = half_normal_names,
    .parameter_kinds = half_normal_kinds,
    .positive_data = true,
    .support_lower = zero,
    .support_upper = infinity,
    .pdf = half_normal_pdf,
    .log_pdf = half_normal_log_pdf,
    .cdf = half_normal_cdf,
    .sf = half_normal_sf,
    .quantile = half_normal_quantile,
    .mean = half_normal_mean,
    .sd = half_normal_sd,
    .mle = half_normal_mle,
    .moments = half_normal_moments,
};
constexpr Family half_normal{half_normal_traits};

std::vector<double> half_normal_sample(std::size_t n, double sigma, std::uint64_t seed) {
  Engine engine(seed);
  return Distribution(half_normal, {sigma}).sample(engine, n);
}

}  // namespace

// ---- the built-in table ------------------------------------------------------------------------

TEST_CASE("Every built-in family has one record with a unique name and one kind per parameter",
          "[stats]") {
  std::set<std::string_view> names;
  for (const Family f : all_families()) {
    const FamilyTraits& t = f.traits();
    CAPTURE(t.name);
    CHECK(names.insert(t.name).second);
    CHECK(t.parameter_names.size() == t.parameter_kinds.size());
    CHECK(parse_family(t.name) == f);
    // A shift parameter is the last one, and a shifted family does not demand positive data.
    for (std::size_t i = 0; i + 1 < t.parameter_kinds.size(); ++i) {
      CHECK(t.parameter_kinds[i] != ParameterKind::shift);
    }
    CHECK_FALSE((t.shifted() && t.positive_data));
  }
}

TEST_CASE("The family list of help texts is the table's names in order", "[stats]") {
  CHECK(family_names() ==
        "normal, lognormal, weibull, gamma, exponential, logistic, gumbel, loglogistic, rayleigh, "
        "inverse_gaussian, uniform, weibull3, lognormal3, gamma3");
  CHECK(family_names("|").find("weibull|gamma|") != std::string::npos);
}

TEST_CASE("A family defined outside the table is not one of the built-in families", "[stats]") {
  CHECK(std::find(all_families().begin(), all_families().end(), half_normal) ==
        all_families().end());
  CHECK_THROWS_AS(parse_family("half_normal"), InputError);
  CHECK(half_normal == Family(half_normal_traits));
  CHECK_FALSE(half_normal == Family::normal);
}

// ---- the test-only family through the public API -----------------------------------------------

TEST_CASE("A test-only family is a Distribution like any other", "[stats]") {
  const Distribution d(half_normal, {2.0});
  CHECK(to_string(d.family()) == "half_normal");
  CHECK(d.parameter("sigma") == 2.0);
  CHECK(parameter_count(half_normal) == 1);
  CHECK(d.support_lower() == 0.0);
  CHECK(d.pdf(-1.0) == 0.0);
  CHECK(d.cdf(-1.0) == 0.0);
  CHECK(d.quantile(0.0) == 0.0);
  CHECK(std::isinf(d.quantile(1.0)));
  CHECK_THAT(d.cdf(d.quantile(0.3)), WithinRel(0.3, 1e-14));
  CHECK_THAT(d.sf(d.quantile(0.3)), WithinRel(0.7, 1e-14));
  CHECK_THAT(d.pdf(1.0),
             WithinRel(std::sqrt(2.0 / std::numbers::pi) / 2.0 * std::exp(-0.125), 1e-14));
  CHECK_THAT(d.mean(), WithinRel(2.0 * std::sqrt(2.0 / std::numbers::pi), 1e-15));
}

TEST_CASE("A test-only family's parameters are checked by their kinds", "[stats]") {
  CHECK_THROWS_WITH(Distribution(half_normal, {-1.0}),
                    "Distribution: half_normal sigma is -1, but must be > 0");
  CHECK_THROWS_WITH(Distribution(half_normal, {1.0, 2.0}),
                    Contains("half_normal takes 1 parameters, but 2 were given"));
  const std::vector<double> with_negative = {-1.0, 0.5, 2.0, 3.0};
  const auto why = why_not_applicable(half_normal, with_negative);
  REQUIRE(why.has_value());
  CHECK_THAT(*why, Contains("the half_normal fit needs x > 0"));
}

TEST_CASE("A test-only family is fitted by maximum likelihood with observed-information errors",
          "[stats]") {
  const auto x = half_normal_sample(400, 2.0, 11);
  const FitResult r = fit(half_normal, x);
  CHECK(r.distribution.family() == half_normal);
  CHECK(r.distribution.parameter("sigma") == std::sqrt(mean_square(x)));
  CHECK(r.summary.converged);
  CHECK(r.summary.message == "closed form");
  const double sigma = r.distribution.parameters()[0];
  const double n = static_cast<double>(x.size());
  // The generic numerical Hessian against the analytic observed information 2n / sigma^2.
  REQUIRE(r.std_errors.size() == 1);
  CHECK_THAT(r.std_errors[0], WithinRel(sigma / std::sqrt(2.0 * n), 1e-6));
  CHECK(r.log_likelihood == log_likelihood(r.distribution, x));
  CHECK(r.aic == 2.0 - 2.0 * r.log_likelihood);
  CHECK_THAT(sigma, WithinRel(2.0, 0.1));
}

TEST_CASE("A test-only family is fitted by the method of moments", "[stats]") {
  const auto x = half_normal_sample(200, 3.0, 12);
  FitOptions o;
  o.method = FitMethod::moments;
  const FitResult r = fit(half_normal, x, o);
  double m = 0.0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  CHECK_THAT(r.distribution.mean(), WithinRel(m, 1e-14));
  CHECK(std::isnan(r.std_errors[0]));
  CHECK_THAT(r.summary.message, Contains("method of moments (mean, variance dividing by n)"));
}

TEST_CASE("A family without a moment estimator says so when fitted by the method of moments",
          "[stats]") {
  FamilyTraits without_moments = half_normal_traits;
  without_moments.moments = nullptr;
  const Family family(without_moments);
  FitOptions o;
  o.method = FitMethod::moments;
  CHECK_THROWS_WITH(fit(family, half_normal_sample(50, 1.0, 15), o),
                    "fit: half_normal has no method-of-moments estimator");
  CHECK(fit(family, half_normal_sample(50, 1.0, 15)).summary.converged);
}

TEST_CASE("A test-only family is tested for goodness of fit by chi-square and EDF statistics",
          "[stats]") {
  const auto x = half_normal_sample(300, 1.5, 13);
  const FitResult r = fit(half_normal, x);
  for (const Binning binning : {Binning::equiprobable, Binning::r}) {
    CAPTURE(to_string(binning));
    ChiSquareOptions o;
    o.binning = binning;
    const ChiSquareResult c = chi_square(r.distribution, x, parameter_count(half_normal), o);
    double observed = 0.0, expected = 0.0;
    for (const ChiSquareCell& cell : c.cells) {
      observed += cell.observed;
      expected += cell.expected;
    }
    CHECK(observed == 300.0);
    CHECK_THAT(expected, WithinRel(300.0, 1e-12));
    CHECK(c.df == static_cast<int>(c.cells.size()) - 2);
    CHECK(c.p_value > 0.0);
    CHECK(c.p_value <= 1.0);
  }
  const EdfStatistics edf = edf_statistics(r.distribution, x);
  CHECK(edf.ks > 0.0);
  CHECK(edf.ks < 0.1);  // a sample of 300 from the family itself
  CHECK(std::isfinite(edf.ad));
  // The bootstrap refits the test-only family through fit(), by the Family the result carries.
  Engine engine(5);
  const EdfPValues p = edf_bootstrap_p_values(r, x, 49, engine);
  CHECK(p.failed == 0);
  CHECK(p.ks > 0.0);
  CHECK(p.ks <= 1.0);
  CHECK(p.ad > 0.0);
  CHECK(p.ad <= 1.0);
}

TEST_CASE("The fit report fits, tests and ranks a test-only family with built-in ones", "[stats]") {
  const auto x = half_normal_sample(500, 2.0, 14);
  FitReportOptions o;
  o.families = {Family::normal, half_normal, Family::rayleigh};
  o.bootstrap = 20;
  const FitReport report = fit_report(x, o);
  REQUIRE(report.fits.size() == 3);
  CHECK(report.skipped.empty());
  CHECK(report.fits[1].fit.distribution.family() == half_normal);
  REQUIRE(report.fits[1].intervals.has_value());
  CHECK(report.fits[1].intervals->intervals.size() == 1);
  // Data drawn from the half-normal: by AIC it beats the normal and the Rayleigh.
  CHECK(report.fits[report.ranking.front()].fit.distribution.family() == half_normal);
  const std::vector<double> with_zero_or_less = {-0.5, 1.0, 2.0, 3.0};
  FitReportOptions only;
  only.families = {half_normal};
  const FitReport skipped = fit_report(with_zero_or_less, only);
  REQUIRE(skipped.skipped.size() == 1);
  CHECK(skipped.skipped[0].family == half_normal);
}
