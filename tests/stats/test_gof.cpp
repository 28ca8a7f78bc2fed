// Tests of mixlab::stats goodness of fit (gof.h): chi-square in both binnings, the EDF statistics
// and their parametric-bootstrap p-values. Analytic and property cases first, then reference values
// from R's fitdistrplus and from SciPy (scripts and outputs in tests/reference/stats-gof/).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "mixlab/stats/distribution.h"
#include "mixlab/stats/errors.h"
#include "mixlab/stats/fit.h"
#include "mixlab/stats/gof.h"
#include "reference_data.h"

using namespace mixlab::stats;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinRel;

namespace {

using mixlab::test::reference_dataset;

}  // namespace

// ---- names -------------------------------------------------------------------------------------

TEST_CASE("Binning names round-trip through to_string and parse_binning", "[stats]") {
  for (const Binning b : {Binning::equiprobable, Binning::r}) {
    CHECK(parse_binning(to_string(b)) == b);
  }
}

TEST_CASE("An unknown binning name is an InputError that lists the valid names", "[stats]") {
  CHECK_THROWS_MATCHES(parse_binning("quantile"), InputError,
                       Catch::Matchers::Predicate<InputError>([](const InputError& e) {
                         const std::string m = e.what();
                         return m.find("quantile") != std::string::npos &&
                                m.find("equiprobable") != std::string::npos &&
                                m.find(", r") != std::string::npos;
                       }));
}

// ---- input checks ------------------------------------------------------------------------------

TEST_CASE("chi_square rejects fewer than 2 bins, alpha outside (0, 1) and non-finite data",
          "[stats]") {
  const Distribution d(Family::normal, {0.0, 1.0});
  const std::vector<double> x{-1.0, 0.0, 0.5, 1.0};
  ChiSquareOptions one_bin;
  one_bin.bins = 1;
  CHECK_THROWS_AS(chi_square(d, x, 2, one_bin), InputError);
  ChiSquareOptions bad_alpha;
  bad_alpha.alpha = 1.0;
  CHECK_THROWS_AS(chi_square(d, x, 2, bad_alpha), InputError);
  const std::vector<double> with_nan{0.0, std::numeric_limits<double>::quiet_NaN(), 1.0};
  CHECK_THROWS_AS(chi_square(d, with_nan, 2), InputError);
  CHECK_THROWS_AS(edf_statistics(d, std::vector<double>{}), InputError);
}

TEST_CASE("The r binning needs at least 3 values, as fitdistrplus defines no cells below that",
          "[stats]") {
  // meancount = round(2 / 8^0.4) = 1 and 2 values are not more than ceiling(1.5) = 2 (gofstat.R).
  const Distribution d(Family::normal, {0.0, 1.0});
  ChiSquareOptions r;
  r.binning = Binning::r;
  CHECK_THROWS_WITH(chi_square(d, std::vector<double>{0.1, 0.2}, 2, r), Contains("at least 3"));
  CHECK_NOTHROW(chi_square(d, std::vector<double>{0.1, 0.2, 0.3}, 2, r));
}

// ---- chi-square: analytic and property cases
// -----------------------------------------------------

TEST_CASE("The default number of equiprobable cells is 2 n^(2/5) rounded, at least 3", "[stats]") {
  // Moore's guideline (gof.cpp): 2*112^0.4 = 13.20, 2*63^0.4 = 10.49, 2*23^0.4 = 7.01,
  // 2*100000^0.4 = 200 exactly, 2*3^0.4 = 3.10; 2*1^0.4 = 2 is raised to the minimum 3.
  CHECK(default_equiprobable_bins(112) == 13);
  CHECK(default_equiprobable_bins(63) == 10);
  CHECK(default_equiprobable_bins(23) == 7);
  CHECK(default_equiprobable_bins(100000) == 200);
  CHECK(default_equiprobable_bins(3) == 3);
  CHECK(default_equiprobable_bins(1) == 3);
}

TEST_CASE("Equiprobable cells have probability 1/K each, cover the support and count every value",
          "[stats]") {
  const Distribution d(Family::weibull, {2.0, 80.0});
  const std::vector<double> x = reference_dataset("bearings");
  const int k = GENERATE(2, 5, 7, 12);
  CAPTURE(k);
  ChiSquareOptions o;
  o.bins = k;
  const ChiSquareResult r = chi_square(d, x, 2, o);
  REQUIRE(r.cells.size() == static_cast<std::size_t>(k));
  CHECK(r.cells.front().lower == d.support_lower());
  CHECK(r.cells.back().upper == d.support_upper());
  double observed = 0.0;
  for (std::size_t i = 0; i < r.cells.size(); ++i) {
    CAPTURE(i);
    // Expected n/K by construction; the bound is the i/K quantile, so F there is i/K to the
    // quantile's round-trip accuracy (a few ulps; 1e-12 leaves room).
    CHECK(r.cells[i].expected == Approx(23.0 / k).epsilon(1e-15));
    if (i + 1 < r.cells.size()) {
      CHECK(d.cdf(r.cells[i].upper) == Approx(static_cast<double>(i + 1) / k).epsilon(1e-12));
      CHECK(r.cells[i].upper == r.cells[i + 1].lower);
    }
    observed += r.cells[i].observed;
  }
  CHECK(observed == 23.0);
  CHECK(r.df == k - 3);
}

TEST_CASE("Values below the fitted support fall in the first cell, so counts still add up to n",
          "[stats]") {
  // A moments fit of a positive family can leave data outside the support; the table must not
  // lose them.
  const Distribution d(Family::exponential, {1.0});
  const std::vector<double> x{-0.5, 0.1, 0.2, 0.7, 1.5, 3.0};
  ChiSquareOptions o;
  o.bins = 3;
  const ChiSquareResult r = chi_square(d, x, 1, o);
  CHECK(r.cells[0].observed == 3.0);  // -0.5, 0.1, 0.2 <= log(1.5) = 0.405
  CHECK(r.cells[0].observed + r.cells[1].observed + r.cells[2].observed == 6.0);
}

TEST_CASE("The chi-square statistic is sum (N - E)^2 / E with its p-value and critical value",
          "[stats]") {
  // Standard normal, K = 4: bounds at z = -0.6745, 0, 0.6745. Data with 3, 1, 1, 3 values per
  // cell: chi2 = (2*1^2 + 2*1^2) / 2 = 2, df = 4 - 1 - 0 = 3. Independent values: the chi-square
  // upper tail for 3 df is erfc(sqrt(x/2)) + sqrt(2x/pi) exp(-x/2) (Abramowitz & Stegun 26.4.5),
  // and the 0.95 quantile for 3 df is 7.814727903251178 (scipy.stats.chi2.ppf(0.95, 3)).
  const Distribution d(Family::normal, {0.0, 1.0});
  const std::vector<double> x{-2.0, -1.5, -1.0, -0.3, 0.3, 1.0, 1.5, 2.0};
  ChiSquareOptions o;
  o.bins = 4;
  const ChiSquareResult r = chi_square(d, x, 0, o);
  CHECK(r.statistic == Approx(2.0).epsilon(1e-14));
  CHECK(r.df == 3);
  const double p = std::erfc(1.0) + std::sqrt(4.0 / std::numbers::pi) * std::exp(-1.0);
  CHECK_THAT(r.p_value, WithinRel(p, 1e-12));  // both are double-precision evaluations
  CHECK_THAT(r.critical_value, WithinRel(7.814727903251178, 1e-12));
  CHECK_FALSE(r.rejected);
  CHECK(r.alpha == 0.05);
  CHECK(r.binning == Binning::equiprobable);
}

TEST_CASE("A statistic above the critical value is rejected", "[stats]") {
  // Every value in the top cell of 4: chi2 = 3*(2^2)/2 + (6^2)/2 = 24 > 7.81 (3 df).
  const Distribution d(Family::normal, {0.0, 1.0});
  const std::vector<double> x(8, 5.0);
  ChiSquareOptions o;
  o.bins = 4;
  const ChiSquareResult r = chi_square(d, x, 0, o);
  CHECK(r.statistic == Approx(24.0).epsilon(1e-14));
  CHECK(r.rejected);
  CHECK(r.p_value < r.alpha);
}

TEST_CASE("Zero or negative degrees of freedom give NaN p-value and critical value, not rejected",
          "[stats]") {
  const Distribution d(Family::normal, {0.0, 1.0});
  const std::vector<double> x = reference_dataset("glass");
  ChiSquareOptions o;
  o.bins = 3;  // df = 3 - 1 - 2 = 0
  const ChiSquareResult r = chi_square(d, x, 2, o);
  CHECK(r.df == 0);
  CHECK(std::isnan(r.p_value));
  CHECK(std::isnan(r.critical_value));
  CHECK_FALSE(r.rejected);
  CHECK(std::isfinite(r.statistic));
}

TEST_CASE("The r binning keeps tied values in one cell", "[stats]") {
  // n = 10: meancount = round(10 / 40^0.4) = round(2.29) = 2, and cells are cut while more than
  // ceiling(3) = 3 values remain. Sorted data 1 2 2 2 3 4 5 6 7 8: the 2nd value (2) is a break
  // and all three 2s leave with it; then 4 (2nd of 3 4 5 6 7 8), then 6; 7 8 remain (2 <= 3).
  // Cells (-inf,2] (2,4] (4,6] (6,inf) with 4, 2, 2, 2 values (gofstat.R algorithm).
  const Distribution d(Family::normal, {4.0, 2.0});
  const std::vector<double> x{8, 2, 1, 2, 3, 4, 5, 6, 7, 2};
  ChiSquareOptions o;
  o.binning = Binning::r;
  const ChiSquareResult r = chi_square(d, x, 2, o);
  REQUIRE(r.cells.size() == 4);
  CHECK(r.cells[0].upper == 2.0);
  CHECK(r.cells[1].upper == 4.0);
  CHECK(r.cells[2].upper == 6.0);
  CHECK(r.cells[3].upper == d.support_upper());
  CHECK(r.cells[0].observed == 4.0);
  CHECK(r.cells[1].observed == 2.0);
  CHECK(r.cells[2].observed == 2.0);
  CHECK(r.cells[3].observed == 2.0);
  // Expected counts are n times the fitted probability of each cell (normal(4, 2) CDF).
  CHECK_THAT(r.cells[0].expected, WithinRel(10.0 * d.cdf(2.0), 1e-14));
  CHECK_THAT(r.cells[3].expected, WithinRel(10.0 * d.sf(6.0), 1e-14));
  CHECK(r.df == 1);
}

TEST_CASE("The r binning drops the open last cell when data and model both end at the last break",
          "[stats]") {
  // Uniform(0, 3), n = 7: meancount = round(7 / 28^0.4) = round(1.85) = 2, cut while more than
  // ceiling(3) = 3 values remain. Sorted 0.5 1 1.5 3 3 3 3: break 1 leaves 1.5 3 3 3 3, break 3
  // (its 2nd value) leaves nothing. F(3) = 1 and the ECDF at 3 is 1, so fitdistrplus keeps no
  // (3, inf) cell: two cells, 2 and 5 values, expected 7/3 and 14/3 (gofstat.R algorithm).
  const Distribution d(Family::uniform, {0.0, 3.0});
  const std::vector<double> x{3, 0.5, 1, 3, 1.5, 3, 3};
  ChiSquareOptions o;
  o.binning = Binning::r;
  const ChiSquareResult r = chi_square(d, x, 2, o);
  REQUIRE(r.cells.size() == 2);
  CHECK(r.cells[1].upper == 3.0);
  CHECK(r.cells[0].observed == 2.0);
  CHECK(r.cells[1].observed == 5.0);
  CHECK_THAT(r.cells[0].expected, WithinRel(7.0 / 3.0, 1e-14));
  CHECK_THAT(r.cells[1].expected, WithinRel(14.0 / 3.0, 1e-14));
  CHECK(r.df == -1);
  CHECK(std::isnan(r.p_value));
}

// ---- EDF statistics: analytic cases ------------------------------------------------------------

TEST_CASE("EDF statistics of one value at the median are 1/2, 1/12 and 2 log 2 - 1", "[stats]") {
  // n = 1, u = 1/2: KS = max(1 - 1/2, 1/2 - 0) = 1/2; CvM = 1/12 + (1/2 - 1/2)^2;
  // AD = -1 - (log 1/2 + log 1/2) = 2 log 2 - 1 (formulas of gof.h).
  const Distribution d(Family::normal, {3.0, 2.0});
  const EdfStatistics s = edf_statistics(d, std::vector<double>{3.0});
  CHECK(s.ks == Approx(0.5).epsilon(1e-15));
  CHECK(s.cvm == Approx(1.0 / 12.0).epsilon(1e-15));
  CHECK(s.ad == Approx(2.0 * std::log(2.0) - 1.0).epsilon(1e-14));
}

TEST_CASE("EDF statistics of uniform data at the plotting positions follow the closed forms",
          "[stats]") {
  // x_i = (2i - 1) / (2n) under uniform(0, 1): u_i = x_i, so KS = 1/(2n) and CvM = 1/(12n)
  // exactly; AD = -n - (1/n) sum (2i-1) [log u_i + log(1 - u_{n+1-i})] = -n - (2/n) sum (2i-1) log
  // u_i because 1 - u_{n+1-i} = u_i; the sum is computed here term by term.
  const int n = 20;
  std::vector<double> x;
  double sum = 0.0;
  for (int i = 1; i <= n; ++i) {
    const double u = (2.0 * i - 1.0) / (2.0 * n);
    x.push_back(u);
    sum += (2.0 * i - 1.0) * std::log(u);
  }
  const Distribution d(Family::uniform, {0.0, 1.0});
  const EdfStatistics s = edf_statistics(d, x);
  CHECK(s.ks == Approx(1.0 / (2.0 * n)).epsilon(1e-13));
  CHECK(s.cvm == Approx(1.0 / (12.0 * n)).epsilon(1e-12));
  CHECK(s.ad == Approx(-n - 2.0 * sum / n).epsilon(1e-12));
}

TEST_CASE("AD is +inf, not NaN, when a value sits at the end of the fitted support", "[stats]") {
  // u = 1 exactly for x = max of a uniform: log(1 - u) = log 0. KS and CvM stay finite.
  const Distribution d(Family::uniform, {0.0, 1.0});
  const EdfStatistics s = edf_statistics(d, std::vector<double>{0.2, 0.5, 1.0});
  CHECK(std::isinf(s.ad));
  CHECK(s.ad > 0.0);
  CHECK(std::isfinite(s.ks));
  CHECK(std::isfinite(s.cvm));
  const EdfStatistics low = edf_statistics(d, std::vector<double>{0.0, 0.5, 0.7});
  CHECK(std::isinf(low.ad));
  CHECK(low.ad > 0.0);
}

TEST_CASE("EDF statistics do not depend on the order of the data", "[stats]") {
  const Distribution d(Family::gamma, {4.0, 18.0});
  std::vector<double> x = reference_dataset("bearings");
  const EdfStatistics a = edf_statistics(d, x);
  std::reverse(x.begin(), x.end());
  const EdfStatistics b = edf_statistics(d, x);
  CHECK(a.ks == b.ks);
  CHECK(a.cvm == b.cvm);
  CHECK(a.ad == b.ad);
}

// ---- reference values: fitdistrplus gofstat ----------------------------------------------------

namespace {

struct GofstatCase {
  const char* dataset;
  Family family;
  std::vector<double> parameters;  // mixlab order; gamma scale = 1 / R's rate
  double ks, cvm, ad;
  double chisq;
  int chisqdf;
  double chisqpvalue;
  std::vector<double> breaks;
  std::vector<double> observed;
  std::vector<double> expected;
};

// Pasted from tests/reference/stats-gof/gofstat_reference.out, produced by
//   Rscript tests/reference/stats-gof/gofstat_reference.R
// (fitdistrplus 1.1.8, R 4.2.2): fitdist(x, family, control = list(reltol = 1e-15)), gofstat(fit).
// The parameters are R's own MLE printed to 17 digits, so both sides evaluate the same
// distribution.
const std::vector<GofstatCase>& gofstat_cases() {
  // clang-format off
  static const std::vector<GofstatCase> cases{
    {"glass", Family::normal, {1.5068253968253968, 0.3215430327260782},
     0.18104169207251319, 0.34538334136796844, 1.8988392282639097,
     17.618655169254414, 6, 0.0072593251722423251,
     {1.04, 1.29, 1.49, 1.55, 1.6100000000000001, 1.6599999999999999, 1.73, 1.8400000000000001},
     {7, 7, 8, 8, 7, 7, 7, 8, 4},
     {4.6163012856349166, 11.136941684860458, 14.43220230025706, 4.6791778947636216, 4.5637271352397546, 3.6066895431312793, 4.6044289428547227, 5.9067238538949454, 9.4538073593632408}},
    {"glass", Family::lognormal, {0.38106070751932281, 0.257824406420744},
     0.23127251826010475, 0.69182833574178171, 3.7736256744525463,
     32.331326685737267, 6, 1.4096269293298717e-05,
     {1.04, 1.29, 1.49, 1.55, 1.6100000000000001, 1.6599999999999999, 1.73, 1.8400000000000001},
     {7, 7, 8, 8, 7, 7, 7, 8, 4},
     {5.8238738300022019, 13.829036539042557, 13.572674128645257, 3.8044579015286151, 3.5412367648553946, 2.7185856692983972, 3.4243573834321683, 4.47175378183079, 11.814024001364618}},
    {"glass", Family::weibull, {5.7807010270449579, 1.628113481016447},
     0.15223556560164975, 0.21509309877741517, 1.2407502605358189,
     12.365402402528746, 6, 0.054296275686435309,
     {1.04, 1.29, 1.49, 1.55, 1.6100000000000001, 1.6599999999999999, 1.73, 1.8400000000000001},
     {7, 7, 8, 8, 7, 7, 7, 8, 4},
     {4.5493105461268595, 9.8926803543607651, 13.949496785595649, 4.9267248500507037, 5.0075161225896165, 4.0908235304191232, 5.3604040088677465, 6.935395742823248, 8.2876480591662869}},
    {"glass", Family::gamma, {17.439566753537132, 1.0 / 11.5737143237426},
     0.21638198528888741, 0.56590337998901297, 3.087289440232837,
     26.306735230399081, 6, 0.00019517187682286874,
     {1.04, 1.29, 1.49, 1.55, 1.6100000000000001, 1.6599999999999999, 1.73, 1.8400000000000001},
     {7, 7, 8, 8, 7, 7, 7, 8, 4},
     {5.3162920396261955, 12.994173214207288, 14.023704262120651, 4.1165865008097358, 3.8854907041650115, 3.0080270233098974, 3.8028985116699872, 4.9396000584409849, 10.913227685650247}},
    {"bearings", Family::normal, {72.224347826086955, 36.664669384796156},
     0.18851281823656951, 0.10662711564637752, 0.6108601569642893,
     2.3893092952198312, 3, 0.49562779661603928,
     {41.520000000000003, 51.840000000000003, 67.799999999999997, 84.120000000000005, 105.84},
     {4, 4, 4, 4, 4, 3},
     {4.6269907292828192, 2.0226931958749748, 3.7457634177667312, 4.03013545409756, 4.4433153284940676, 4.1311018744838464}},
    {"bearings", Family::lognormal, {4.1504544938938315, 0.52164933404568326},
     0.089786954411809616, 0.028965803643373804, 0.18881503565067348,
     0.91762234561666156, 3, 0.8211731831117558,
     {41.520000000000003, 51.840000000000003, 67.799999999999997, 84.120000000000005, 105.84},
     {4, 4, 4, 4, 4, 3},
     {4.784253763057345, 3.2446844791826788, 4.6307735631046025, 3.5660306676109408, 3.0155705566849438, 3.7586869703594901}},
    {"bearings", Family::weibull, {2.102059017010526, 81.878333611018491},
     0.15108756716723037, 0.05796512306982346, 0.32860976672819575,
     1.5596985358858191, 3, 0.66856202799958386,
     {41.520000000000003, 51.840000000000003, 67.799999999999997, 84.120000000000005, 105.84},
     {4, 4, 4, 4, 4, 3},
     {4.9062302243045464, 2.4056320142600036, 3.9494352519216367, 3.7576124798004376, 3.8431530833676573, 4.1379369463457181}},
    {"bearings", Family::gamma, {4.025414689494978, 1.0 / 0.055734872242266559},
     0.12297175108237768, 0.039098646374895088, 0.21536522191820495,
     0.8247002907647385, 3, 0.8435503824022802,
     {41.520000000000003, 51.840000000000003, 67.799999999999997, 84.120000000000005, 105.84},
     {4, 4, 4, 4, 4, 3},
     {4.5884151840697394, 2.8404384835754062, 4.4595356987710622, 3.8425015202275592, 3.5094502383779371, 3.7596588749782951}},
  };
  // clang-format on
  return cases;
}

}  // namespace

TEST_CASE("KS, CvM and AD agree with fitdistrplus gofstat at R's MLE", "[stats]") {
  // Tolerance: the required agreement is 1e-6 relative. Both sides are double-precision evaluations
  // of the same CDFs (Boost.Math here, R's nmath there, each good to ~1e-15) at the same
  // parameters, and the statistics are well-conditioned sums, so 1e-9 is checked, tighter than
  // required (observed: every value agrees to better than 1e-12).
  const auto c = GENERATE(from_range(gofstat_cases()));
  CAPTURE(c.dataset, to_string(c.family));
  const Distribution d(c.family, c.parameters);
  const EdfStatistics s = edf_statistics(d, reference_dataset(c.dataset));
  CHECK_THAT(s.ks, WithinRel(c.ks, 1e-9));
  CHECK_THAT(s.cvm, WithinRel(c.cvm, 1e-9));
  CHECK_THAT(s.ad, WithinRel(c.ad, 1e-9));
}

TEST_CASE("The r-binning chi-square reproduces fitdistrplus gofstat's cells, statistic, df and p",
          "[stats]") {
  // Breaks and observed counts are data values and integers: exact. Expected counts, statistic
  // and p-value: 1e-9 relative for the reason given in the KS/CvM/AD case (required: 1e-6).
  const auto c = GENERATE(from_range(gofstat_cases()));
  CAPTURE(c.dataset, to_string(c.family));
  const Distribution d(c.family, c.parameters);
  ChiSquareOptions o;
  o.binning = Binning::r;
  const ChiSquareResult r = chi_square(d, reference_dataset(c.dataset), 2, o);
  CHECK(r.binning == Binning::r);
  REQUIRE(r.cells.size() == c.observed.size());
  for (std::size_t i = 0; i < r.cells.size(); ++i) {
    CAPTURE(i);
    if (i < c.breaks.size()) CHECK(r.cells[i].upper == c.breaks[i]);
    CHECK(r.cells[i].observed == c.observed[i]);
    CHECK_THAT(r.cells[i].expected, WithinRel(c.expected[i], 1e-9));
  }
  CHECK(r.df == c.chisqdf);
  CHECK_THAT(r.statistic, WithinRel(c.chisq, 1e-9));
  CHECK_THAT(r.p_value, WithinRel(c.chisqpvalue, 1e-9));
}

// ---- reference values: equiprobable chi-square against SciPy
// --------------------------------------

namespace {

struct EquiprobableCase {
  const char* dataset;
  Family family;
  int bins;
  std::vector<double> bounds;  // the K - 1 inner bounds
  std::vector<double> observed;
  double statistic;
  int df;
  double p_value;
  double critical_value;
};

// Pasted from tests/reference/stats-gof/equiprobable_reference.out, produced by
//   /usr/bin/python3 tests/reference/stats-gof/equiprobable_reference.py
// (SciPy 1.10.1): bounds = dist.ppf(i/K), counts by searchsorted, statistic checked there against
// scipy.stats.chisquare(ddof = 2), p = chi2.sf, critical = chi2.ppf(0.95). Same R parameters as
// above; K = 10 (glass) and 7 (bearings) are the default rule, K = 5 an explicit --bins.
const std::vector<EquiprobableCase>& equiprobable_cases() {
  // clang-format off
  static const std::vector<EquiprobableCase> cases{
    {"glass", Family::normal, 10, {1.0947514198453328, 1.2362079529756991, 1.338208065606143, 1.4253634009507452, 1.5068253968253968, 1.5882873927000485, 1.6754427280446507, 1.7774428406750946, 1.9188993738054609},
     {7, 2, 6, 3, 6, 7, 14, 9, 6, 3}, 17.158730158730162, 7, 0.016400837517565613, 14.067140449340169},
    {"glass", Family::lognormal, 10, {1.051949843434421, 1.1782970434193987, 1.2787172878450399, 1.3712759284265024, 1.463836468593072, 1.562644805733485, 1.6757552487573086, 1.8185713176064806, 2.036995604074749},
     {7, 2, 3, 4, 2, 12, 15, 11, 6, 1}, 33.666666666666664, 7, 1.9882934056615959e-05, 14.067140449340169},
    {"glass", Family::weibull, 10, {1.1031086925566411, 1.2560203286837675, 1.3621739746507131, 1.4495023952875188, 1.5280908119059164, 1.6036767564378114, 1.681243053315348, 1.7678162548471426, 1.8808066291752883},
     {7, 4, 5, 2, 8, 7, 14, 6, 6, 4}, 14.936507936507939, 7, 0.036821947231404681, 14.067140449340169},
    {"glass", Family::gamma, 10, {1.0668344275915285, 1.1978567365055608, 1.2988473684758828, 1.3895695174782512, 1.4781244310482149, 1.5703706822383237, 1.6732146514572521, 1.7991117271728623, 1.9837725099342269},
     {7, 2, 5, 2, 2, 12, 15, 10, 5, 3}, 30.49206349206349, 7, 7.7118712660787997e-05, 14.067140449340169},
    {"glass", Family::normal, 5, {1.2362079529756991, 1.4253634009507452, 1.5882873927000485, 1.7774428406750946},
     {9, 9, 13, 23, 9}, 11.682539682539684, 2, 0.0029051512016562537, 5.991464547107979},
    {"glass", Family::lognormal, 5, {1.1782970434193987, 1.3712759284265024, 1.562644805733485, 1.8185713176064806},
     {9, 7, 14, 26, 7}, 20.412698412698411, 2, 3.6935064290386313e-05, 5.991464547107979},
    {"glass", Family::weibull, 5, {1.2560203286837675, 1.4495023952875188, 1.6036767564378114, 1.7678162548471426},
     {11, 7, 15, 20, 10}, 8.0317460317460316, 2, 0.018027209638810337, 5.991464547107979},
    {"glass", Family::gamma, 5, {1.1978567365055608, 1.3895695174782512, 1.5703706822383237, 1.7991117271728623},
     {9, 7, 14, 25, 8}, 17.555555555555557, 2, 0.00015412019425736881, 5.991464547107979},
    {"bearings", Family::normal, 7, {33.08222752314127, 51.474021381203656, 65.624253802463755, 78.824441849710155, 92.974674270970254, 111.36646812903263},
     {3, 4, 4, 4, 1, 4, 3}, 2.2608695652173916, 4, 0.6879021325090926, 9.487729036781154},
    {"bearings", Family::lognormal, 7, {36.363191521134986, 47.239370602027059, 57.774711409455939, 69.710979238435769, 85.257945993852388, 110.75847688535045},
     {3, 3, 5, 4, 1, 4, 3}, 2.8695652173913047, 4, 0.57988519546381023, 9.487729036781154},
    {"bearings", Family::weibull, 7, {33.639933178586936, 48.767150035747662, 62.120392159660305, 75.671796226103979, 91.14389559255099, 112.38585468299902},
     {3, 4, 4, 4, 1, 4, 3}, 2.2608695652173916, 4, 0.6879021325090926, 9.487729036781154},
    {"bearings", Family::gamma, 7, {36.211630130604114, 48.815846622759643, 60.367726978941022, 72.696519022894833, 87.663013753472001, 109.95382186522619},
     {3, 4, 4, 4, 1, 4, 3}, 2.2608695652173916, 4, 0.6879021325090926, 9.487729036781154},
    {"bearings", Family::normal, 5, {41.366583549911752, 62.935460050017006, 81.513235602156911, 103.08211210226216},
     {3, 8, 4, 3, 5}, 3.7391304347826093, 2, 0.1541906866724424, 5.991464547107979},
    {"bearings", Family::lognormal, 5, {40.911996699751157, 55.606280096874173, 72.429439634420063, 98.443782568932846},
     {3, 8, 4, 2, 6}, 5.0434782608695663, 2, 0.080319798606200518, 5.991464547107979},
    {"bearings", Family::weibull, 5, {40.112054670368614, 59.482237171757824, 78.542970191494774, 102.68071709389244},
     {3, 8, 4, 3, 5}, 3.7391304347826093, 2, 0.1541906866724424, 5.991464547107979},
    {"bearings", Family::gamma, 5, {41.564721434602774, 58.042916845187264, 75.398555289209284, 99.507101671460106},
     {4, 7, 4, 3, 5}, 2.0000000000000004, 2, 0.36787944117144228, 5.991464547107979},
  };
  // clang-format on
  return cases;
}

Distribution reference_fit(const char* dataset, Family family) {
  for (const GofstatCase& c : gofstat_cases()) {
    if (std::string(c.dataset) == dataset && c.family == family) {
      return Distribution(c.family, c.parameters);
    }
  }
  throw std::logic_error(std::string("no reference fit for ") + dataset);
}

}  // namespace

TEST_CASE("The equiprobable chi-square agrees with an independent SciPy computation", "[stats]") {
  // Counts and the statistic are exact (integers and n/K; the script's "min gap" shows no value
  // closer than 3e-4 relative to of a bound, so quantile differences of ~1e-15 cannot move one).
  // Bounds, p-value and critical value: Boost against SciPy, both ~1e-15 accurate; 1e-9 relative.
  const auto c = GENERATE(from_range(equiprobable_cases()));
  CAPTURE(c.dataset, to_string(c.family), c.bins);
  const Distribution d = reference_fit(c.dataset, c.family);
  const std::vector<double> x = reference_dataset(c.dataset);
  ChiSquareOptions o;
  if (c.bins != default_equiprobable_bins(x.size())) o.bins = c.bins;
  const ChiSquareResult r = chi_square(d, x, 2, o);
  REQUIRE(r.cells.size() == static_cast<std::size_t>(c.bins));
  for (std::size_t i = 0; i < r.cells.size(); ++i) {
    CAPTURE(i);
    if (i < c.bounds.size()) CHECK_THAT(r.cells[i].upper, WithinRel(c.bounds[i], 1e-9));
    CHECK(r.cells[i].observed == c.observed[i]);
  }
  CHECK_THAT(r.statistic, WithinRel(c.statistic, 1e-12));
  CHECK(r.df == c.df);
  CHECK_THAT(r.p_value, WithinRel(c.p_value, 1e-9));
  CHECK_THAT(r.critical_value, WithinRel(c.critical_value, 1e-9));
  CHECK(r.rejected == (c.statistic > c.critical_value));
}

// ---- parametric bootstrap p-values
// ---------------------------------------------------------------

TEST_CASE("Bootstrap EDF p-values lie in 0 < p <= 1 on the grid k / (1 + replicates)", "[stats]") {
  const std::vector<double> x = reference_dataset("glass");
  const FitResult f = fit(Family::normal, x);
  Engine engine(42);
  const EdfPValues p = edf_bootstrap_p_values(f, x, 49, engine);
  CHECK(p.replicates == 49);
  CHECK(p.failed == 0);  // the normal MLE is closed form: no refit can fail
  for (const double v : {p.ks, p.cvm, p.ad}) {
    CAPTURE(v);
    CHECK(v > 0.0);
    CHECK(v <= 1.0);
    // p = (1 + count) / 50 (gof.h), so 50 p is an integer up to rounding.
    CHECK(std::abs(50.0 * v - std::round(50.0 * v)) < 1e-9);
  }
}

TEST_CASE("Bootstrap p-values are bit-identical for a seed and use n draws per replicate",
          "[stats]") {
  const std::vector<double> x = reference_dataset("bearings");
  const FitResult f = fit(Family::lognormal, x);
  Engine a(7);
  Engine b(7);
  const EdfPValues pa = edf_bootstrap_p_values(f, x, 30, a);
  const EdfPValues pb = edf_bootstrap_p_values(f, x, 30, b);
  CHECK(pa.ks == pb.ks);
  CHECK(pa.cvm == pb.cvm);
  CHECK(pa.ad == pb.ad);
  // Each variate is one engine output (inversion, distribution.h), 23 per replicate.
  Engine expected(7);
  expected.discard(30 * 23);
  CHECK(a == expected);
}

TEST_CASE("Bootstrap p-values for data drawn from the fitted family are not systematically small",
          "[stats]") {
  // 40 samples of n = 30 from the family, each fitted and tested with 99 refitting replicates:
  // the normal (closed-form refits) and the Weibull (iterative refits, parameters from the
  // glass-fibre fit).
  // Under the null hypothesis a bootstrap p-value is (close to) uniform on {1/100, ..., 1}, so the
  // number of p <= 0.05 among 40 is about Binomial(40, 0.05): mean 2, P(count >= 9) = 1.3e-4
  // (scipy.stats.binom.sf(8, 40, 0.05)). The mean of 40 uniform p-values is 0.5 with standard
  // deviation 0.29/sqrt(40) = 0.046, so a mean outside (0.3, 0.7) is a 4-sigma event. Comparing the
  // wrong way makes the p-values small; not refitting the replicates makes them large (statistics
  // with estimated parameters are smaller than with the true ones, Lilliefors' effect), so each
  // fails one of the bounds.
  const Distribution truth = GENERATE(Distribution(Family::normal, {10.0, 2.0}),
                                      Distribution(Family::weibull, {5.78, 1.63}));
  CAPTURE(to_string(truth.family()));
  Engine engine(2024);
  int small_ks = 0, small_cvm = 0, small_ad = 0;
  double sum_ks = 0.0, sum_ad = 0.0;
  const int samples = 40;
  for (int s = 0; s < samples; ++s) {
    const std::vector<double> x = truth.sample(engine, 30);
    const EdfPValues p = edf_bootstrap_p_values(fit(truth.family(), x), x, 99, engine);
    CHECK(p.failed == 0);
    small_ks += p.ks <= 0.05;
    small_cvm += p.cvm <= 0.05;
    small_ad += p.ad <= 0.05;
    sum_ks += p.ks;
    sum_ad += p.ad;
  }
  CHECK(small_ks < 9);
  CHECK(small_cvm < 9);
  CHECK(small_ad < 9);
  CHECK(sum_ks / samples > 0.3);
  CHECK(sum_ad / samples > 0.3);
  CHECK(sum_ks / samples < 0.7);
  CHECK(sum_ad / samples < 0.7);
}

TEST_CASE("Bootstrap p-values reject a normal fit to clearly exponential data", "[stats]") {
  // Power check, so the property test above cannot pass by always answering "large": n = 200
  // exponential values have skewness 2; no normal sample of that size looks like that, so no
  // replicate's statistic reaches the observed one and p = 1/100.
  const Distribution truth(Family::exponential, {1.0});
  Engine engine(99);
  const std::vector<double> x = truth.sample(engine, 200);
  const EdfPValues p = edf_bootstrap_p_values(fit(Family::normal, x), x, 99, engine);
  CHECK(p.ks <= 0.05);
  CHECK(p.ad <= 0.05);
  CHECK(p.cvm <= 0.05);
}

TEST_CASE("A bootstrap with fewer than one replicate is an InputError", "[stats]") {
  const std::vector<double> x = reference_dataset("glass");
  const FitResult f = fit(Family::normal, x);
  Engine engine(1);
  CHECK_THROWS_AS(edf_bootstrap_p_values(f, x, 0, engine), InputError);
}
