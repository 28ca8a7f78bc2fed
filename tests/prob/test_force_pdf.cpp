// Tests of the force PDF g and its closed-form tail (prob/include/mixlab/prob/force_pdf.h).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mixlab/prob/errors.h"
#include "mixlab/prob/force_pdf.h"
#include "mixlab/prob/quadrature.h"

using mixlab::prob::ForcePdf;

namespace {

struct Table52Row {
  std::string aggregate, mixture;
  double a, b, c, d;
};

// data/seed-tables/table_5_2_force_pdf_coefficients.csv (seed Table 5.2).
std::vector<Table52Row> table_5_2() {
  std::ifstream in(std::string(MIXLAB_SOURCE_DIR) +
                   "/data/seed-tables/table_5_2_force_pdf_coefficients.csv");
  std::vector<Table52Row> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    Table52Row r;
    std::string cell;
    std::getline(ss, r.aggregate, ',');
    std::getline(ss, r.mixture, ',');
    std::getline(ss, cell, ',');
    r.a = std::stod(cell);
    std::getline(ss, cell, ',');
    r.b = std::stod(cell);
    std::getline(ss, cell, ',');
    r.c = std::stod(cell);
    std::getline(ss, cell, ',');
    r.d = std::stod(cell);
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

TEST_CASE("g is evaluated in log space as b log(f + a) - c f - d", "[prob]") {
  const ForcePdf g(2.03, 64, 24, 49);
  // Direct formula at f = 0.7: 64 log(2.73) - 24 * 0.7 - 49, exact to rounding (a few ulp).
  CHECK(g.log_pdf(0.7) == Approx(64 * std::log(2.73) - 16.8 - 49).epsilon(1e-14));
  CHECK(g.pdf(-0.1) == 0.0);
  CHECK(std::isinf(g.log_pdf(-0.1)));
}

TEST_CASE("the closed-form tail of g matches adaptive quadrature of g", "[prob]") {
  const ForcePdf g(2.03, 64, 24, 49);
  mixlab::prob::Integrator quad({1e-13, 0.0, 1000, mixlab::prob::KronrodRule::gk61});
  const double x = GENERATE(0.0, 0.3, 0.69, 1.5, 3.0, 6.0);
  CAPTURE(x);
  auto density = [&](double u) { return g.pdf(u); };
  const auto r = quad.integrate(density, x, INFINITY);
  // QAGIU to 1e-13 relative, the closed form to rounding of lgamma/gamma_q (~1e-14 relative).
  CHECK(g.tail(x) == Approx(r.value).epsilon(1e-11));
}

TEST_CASE("area and mean of the hard limestone Superpave g match mpmath", "[prob]") {
  // tests/reference/prob/crush_mpmath.txt (crush_mpmath.py, mpmath at 50 digits):
  //   area 0.18264593383397617908, mean 0.68994759486297102273
  const ForcePdf g(2.03, 64, 24, 49);
  CHECK(g.area() == Approx(0.18264593383397617908).epsilon(1e-12));
  CHECK(g.mean() == Approx(0.68994759486297102273).epsilon(1e-12));
}

TEST_CASE("the eight Table 5.2 force PDFs have areas 0.05-0.21 and means 0.69-0.86", "[prob]") {
  // docs/design.md "Probability model" states these ranges for the published coefficients.
  const auto rows = table_5_2();
  REQUIRE(rows.size() == 8);
  for (const auto& r : rows) {
    CAPTURE(r.aggregate, r.mixture);
    const ForcePdf g(r.a, r.b, r.c, r.d);
    CHECK(g.area() > 0.045);
    CHECK(g.area() < 0.215);
    CHECK(g.mean() > 0.685);
    CHECK(g.mean() < 0.865);
  }
}

TEST_CASE("normalized g has area 1 and the same mean", "[prob]") {
  const ForcePdf g(1.42, 24, 12, 12);
  const ForcePdf n = g.normalized();
  CHECK(n.area() == Approx(1.0).epsilon(1e-14));
  CHECK(n.is_normalized());
  CHECK(n.mean() == Approx(g.mean()).epsilon(1e-14));
  CHECK(n.d() == Approx(12 + std::log(g.area())).epsilon(1e-15));
}

TEST_CASE("log_tail stays finite where the tail underflows", "[prob]") {
  const ForcePdf g(2.03, 64, 24, 49);
  // At x = 60, c (x + a) = 1488.7: T ~ e^-1250, below the double range; the log must be finite
  // and continue the trend of log T, which is asymptotically -c x + b log x + const.
  const double l60 = g.log_tail(60.0), l61 = g.log_tail(61.0);
  REQUIRE(std::isfinite(l60));
  // d log T / dx -> -c + b / (x + a) - 1/(x+a) * ..., here -24 + 64/62 ~ -22.97 (to 0.05).
  CHECK(l61 - l60 == Approx(-24.0 + 64.0 / 62.53).margin(0.05));
  CHECK(g.tail(60.0) == 0.0);
}

TEST_CASE("log_gamma_q agrees with log of the regularised gamma where both are representable",
          "[prob]") {
  // Continued fraction vs Boost gamma_q at the switch-over region: same function, two methods.
  // Q(65, 300) ~ 1e-80 is representable; check the continued fraction branch by continuity:
  // log Q(65, x) is smooth, so values at x just below and above the 1e-280 switch differ by the
  // derivative (about -1 + 64/x) times the step.
  const double x1 = 760.0, x2 = 762.0;  // Q(65, 760) ~ 1e-268 (gamma_q), Q(65, 762) via CF
  const double l1 = mixlab::prob::log_gamma_q(65, x1), l2 = mixlab::prob::log_gamma_q(65, x2);
  CHECK(l2 - l1 == Approx(2.0 * (-1.0 + 64.0 / 761.0)).margin(1e-3));
  CHECK_THROWS_AS(mixlab::prob::log_gamma_q(0.0, 1.0), mixlab::prob::InputError);
}

TEST_CASE("invalid force PDF coefficients are rejected with the coefficient named", "[prob]") {
  using mixlab::prob::InputError;
  CHECK_THROWS_WITH(ForcePdf(2.0, -1.0, 24, 49), Catch::Contains("coefficient b is -1"));
  CHECK_THROWS_WITH(ForcePdf(2.0, 64, 0.0, 49), Catch::Contains("coefficient c is 0"));
  CHECK_THROWS_AS(ForcePdf(-0.5, 64, 24, 49), InputError);
  CHECK_THROWS_AS(ForcePdf(2.0, 64, 24, NAN), InputError);
}

TEST_CASE("samples from normalized g have its mean", "[prob]") {
  const ForcePdf g(2.03, 64, 24, 49);
  mixlab::stats::Engine engine(42);
  const auto f = g.sample(engine, 20000);
  double sum = 0.0;
  for (double x : f) sum += x;
  // sd of f is about sqrt(65)/24 = 0.34, so the standard error of the mean of 20000 draws is
  // 0.0024; 4 standard errors.
  CHECK(sum / 20000.0 == Approx(g.mean()).margin(4 * 0.0024));
  mixlab::stats::Engine again(42);
  CHECK(g.sample(again) == f.front());  // same seed, same bits
}

// Coefficients for which g, its area or its mean cannot be represented in double are refused
// before anything is computed, with the coefficient whose term dominates named. The thresholds:
// lgamma(x) overflows double for x above about 2.5e305 (x log x > 1.8e308), and exp overflows
// above 709.78 (the largest double is 1.8e308 = e^709.78).
TEST_CASE("coefficients that put g's normalising constant beyond double range are refused by name",
          "[prob]") {
  using Catch::Matchers::Contains;
  using mixlab::prob::InputError;
  // b = 1e308: lgamma(b+1) overflows (Boost threw overflow_error here before the check).
  CHECK_THROWS_WITH(ForcePdf(2.03, 1e308, 24.0, 49.0), Contains("coefficient b is 1e+308"));
  CHECK_THROWS_AS(ForcePdf(2.03, 1e308, 24.0, 49.0), InputError);
  // c = 1e-300 with b = 64: -(b+1) log c = 65 x 690.8 = 44,900, so the area is about e^44,900.
  CHECK_THROWS_WITH(ForcePdf(2.03, 64.0, 1e-300, 49.0), Contains("coefficient c is 1e-300"));
  // d = -1e6: the area is e^(1e6 + ...).
  CHECK_THROWS_WITH(ForcePdf(2.03, 64.0, 24.0, -1e6), Contains("coefficient d is -1000000"));
  // a = 1e308: c a overflows to inf.
  CHECK_THROWS_WITH(ForcePdf(1e308, 64.0, 24.0, 49.0), Contains("coefficient a is 1e+308"));
}

TEST_CASE("an area below the smallest double still normalises through its logarithm", "[prob]") {
  // d = 1000: log area = log(area at d = 49) - 951, far below log(4.9e-324) = -744.4, so the area
  // itself underflows to 0 but normalized() shifts d by log area, not by log(0).
  const ForcePdf g(2.03, 64.0, 24.0, 1000.0);
  CHECK(g.area() == 0.0);
  const ForcePdf n = g.normalized();
  CHECK(n.area() == Approx(1.0).epsilon(1e-12));
  CHECK(n.mean() == Approx(ForcePdf(2.03, 64.0, 24.0, 49.0).mean()).epsilon(1e-12));
}
