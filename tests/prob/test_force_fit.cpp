// Tests of the force-PDF fits (prob/include/mixlab/prob/force_fit.h).
#include <catch2/catch.hpp>

#include <boost/math/special_functions/gamma.hpp>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "mixlab/prob/errors.h"
#include "mixlab/prob/force_fit.h"

using namespace mixlab::prob;

namespace {

// tests/reference/prob/synthetic_forces.csv, written by tests/reference/prob/nls_scipy.py.
std::vector<double> synthetic_forces() {
  std::ifstream in(std::string(MIXLAB_SOURCE_DIR) + "/tests/reference/prob/synthetic_forces.csv");
  std::vector<double> f;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#' && line != "f") f.push_back(std::stod(line));
  return f;
}

}  // namespace

TEST_CASE("the density histogram integrates to 1 and counts every force", "[prob]") {
  const std::vector<double> f{0.1, 0.5, 0.5, 0.9, 1.0, 2.0};
  const auto h = density_histogram(f, 4);
  double total = 0.0, area = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    total += h.count[i];
    area += h.density[i] * h.width;
  }
  CHECK(total == 6);
  CHECK(area == Approx(1.0).epsilon(1e-15));
  CHECK(h.count[3] == 1);  // the maximum falls in the closed last bin (numpy's convention)
  CHECK(h.count[0] == 1);  // [0, 0.5): 0.1 only; 0.5 is the left edge of bin 1
  CHECK(h.count[1] == 3);  // [0.5, 1.0): 0.5, 0.5, 0.9
}

TEST_CASE("stage normalisation divides each force by its stage mean", "[prob]") {
  const std::vector<double> f{1, 3, 10, 30};
  const std::vector<std::string> s{"I", "I", "II", "II"};
  const auto n = normalize_by_stage_mean(f, s);
  CHECK(n == std::vector<double>{0.5, 1.5, 0.5, 1.5});
}

TEST_CASE("nls agrees with SciPy curve_fit on the same histogram", "[prob]") {
  const auto f = synthetic_forces();
  REQUIRE(f.size() == 3000);
  ForceFitOptions o;
  o.bins = 30;
  const auto r = fit_force_pdf(f, o);
  CAPTURE(r.pdf.a(), r.pdf.b(), r.pdf.c(), r.pdf.d(), r.summary.termination, r.summary.iterations);
  // tests/reference/prob/nls_scipy.txt (nls_scipy.py: scipy 1.10.1 curve_fit, method 'lm',
  // started at the generating coefficients):
  //   a b c d 2.0451092651366656 63.488643793454685 23.728965466233333 47.33858329733518
  //   sse 0.03915792810063181
  //   se 0.9422195239668552 44.672797986723275 8.296373807047766 61.08860682821992
  // Both minimise the same SSE, whose minimum value is sharp (agreement 1e-9 relative), but the
  // minimum lies in a long, nearly flat valley (b, c, d correlate above 0.99: standard errors
  // of 70 % of b and 130 % of d), so two solvers stop at points a few 1e-5 of a standard error
  // apart (measured: 1.2e-5 SE for each coefficient). The check is 1e-4 of a standard error.
  REQUIRE(r.summary.converged);
  CHECK(r.sse == Approx(0.03915792810063181).epsilon(1e-9));
  const double scipy[] = {2.0451092651366656, 63.488643793454685, 23.728965466233333,
                          47.33858329733518};
  const double scipy_se[] = {0.9422195239668552, 44.672797986723275, 8.296373807047766,
                             61.08860682821992};
  const double mine[] = {r.pdf.a(), r.pdf.b(), r.pdf.c(), r.pdf.d()};
  for (int i = 0; i < 4; ++i) {
    CAPTURE(i);
    CHECK(mine[i] == Approx(scipy[i]).margin(1e-4 * scipy_se[i]));
    // Standard errors depend on J at the optimum and on SSE: 1e-4 relative.
    CHECK(r.std_errors[i] == Approx(scipy_se[i]).epsilon(1e-4));
  }
  // The fitted curves themselves agree much more tightly than the coefficients do.
  const ForcePdf theirs(scipy[0], scipy[1], scipy[2], scipy[3]);
  for (double x : r.histogram.centre)
    CHECK(r.pdf.pdf(x) == Approx(theirs.pdf(x)).epsilon(1e-5).margin(1e-9));
  CHECK(r.r_squared > 0.95);
}

TEST_CASE("mle recovers a, b, c of a normalised g within their standard errors", "[prob]") {
  const ForcePdf truth = ForcePdf(2.03, 64, 24, 49).normalized();
  mixlab::stats::Engine engine(7);
  const auto f = truth.sample(engine, 20000);
  ForceFitOptions o;
  o.method = ForceFitMethod::mle;
  const auto r = fit_force_pdf(f, o);
  REQUIRE(r.summary.converged);
  const double t[] = {truth.a(), truth.b(), truth.c()};
  const double e[] = {r.pdf.a(), r.pdf.b(), r.pdf.c()};
  for (int i = 0; i < 3; ++i) {
    CAPTURE(i, e[i], t[i], r.std_errors[i]);
    // Asymptotic normality: |error| < 3 SE holds with 99.7 % probability for each coefficient;
    // the seed is fixed, so the outcome is deterministic.
    CHECK(std::fabs(e[i] - t[i]) < 3.0 * r.std_errors[i]);
    // ...and the standard errors are informative, not so wide that the check cannot fail.
    CHECK(r.std_errors[i] < 0.5 * t[i]);
  }
  CHECK(r.pdf.area() == Approx(1.0).epsilon(1e-12));  // d comes from the normalisation
}

TEST_CASE("nls puts a on its bound 0 when the unconstrained optimum has a < 0", "[prob]") {
  // A gamma quantile sample (g with a = 0): skewed like the DEM's tension-or-shear forces, whose
  // least-squares optimum lies just outside a >= 0. The forces and the reference fit:
  // tests/workflows/reference/nls_bound_scipy.py (output nls_bound_scipy.txt; scipy 1.10.1):
  //   upper 4.8256502276920665 bins 29 binned 2970
  //   unconstrained a = -0.05230360056420431
  //   a=0: b c d -0.42359621736643643 0.6666777831194294 0.5783260650787494
  //   a=0: se b c d 0.008270183058805749 0.019311034391847906 0.019998832205219714
  //   a=0: sse 0.0015991987318827105
  // (curve_fit 'trf' with the bound a >= 0 lands on the same point: a = 1e-32, same SSE.)
  const double k = 0.7, rate = 0.8;
  const int n = 3000;
  std::vector<double> f;
  for (int i = 1; i <= n; ++i) f.push_back(boost::math::gamma_p_inv(k, (i - 0.5) / n) / rate);
  ForceFitOptions o;
  o.fit_quantile = 0.99;
  const auto r = fit_force_pdf(f, o);
  CAPTURE(r.summary.termination, r.pdf.b(), r.pdf.c(), r.pdf.d());
  CHECK(r.histogram.upper == Approx(4.8256502276920665).epsilon(1e-12));  // type-7 quantile
  CHECK(r.histogram.centre.size() == 29);
  REQUIRE(r.summary.a_at_bound);
  CHECK(r.pdf.a() == 0.0);
  CHECK(std::isnan(r.std_errors[0]));
  // Same 3-coefficient least-squares problem, well conditioned (SEs 1-3 % of the values): the
  // two solvers agree to 1e-8 of a standard error (measured: 1e-10 absolute); the check allows
  // 1e-4 SE, and 1e-4 relative for the SEs (measured 2e-8).
  const double scipy[] = {-0.42359621736643643, 0.6666777831194294, 0.5783260650787494};
  const double scipy_se[] = {0.008270183058805749, 0.019311034391847906, 0.019998832205219714};
  const double mine[] = {r.pdf.b(), r.pdf.c(), r.pdf.d()};
  for (int i = 0; i < 3; ++i) {
    CAPTURE(i);
    CHECK(mine[i] == Approx(scipy[i]).margin(1e-4 * scipy_se[i]));
    CHECK(r.std_errors[i + 1] == Approx(scipy_se[i]).epsilon(1e-4));
  }
  CHECK(r.sse == Approx(0.0015991987318827105).epsilon(1e-8));
}

TEST_CASE("the density histogram to an upper edge bins only the forces below it", "[prob]") {
  const std::vector<double> f{0.1, 0.5, 0.5, 0.9, 1.0, 2.0, 9.0, 10.0};
  const auto h = density_histogram(f, 4, 2.0);
  CHECK(h.n == 8);  // the two forces above still count in n
  CHECK(h.width == Approx(0.5));
  CHECK(h.count == std::vector<double>{1, 3, 1, 1});  // 2.0 falls in the closed last bin
  CHECK(h.density[1] == Approx(3.0 / (8 * 0.5)));
  // numpy.quantile(f, 0.5) = 0.95 (type 7: halfway between the 4th and 5th order statistics).
  CHECK(force_quantile(f, 0.5) == Approx(0.95).epsilon(1e-15));
  CHECK_THROWS_AS(density_histogram(f, 4, 0.0), InputError);
}

TEST_CASE("mle reports no maximum when the likelihood rises toward b = -1", "[prob]") {
  // A 50/50 mixture of exponentials with rates 2.5 and 0.6 (stratified quantile sample, 1000
  // each): log-convex like the DEM's pooled forces. With a > 0 the likelihood of g grows as b
  // falls toward -1: tests/workflows/reference/mix_mle_scipy.py (SciPy Nelder-Mead on the same
  // log L, 12 starts, the sample scaled to mean 1, which g's family absorbs in a and c) ends at
  // a = 0.318, b = -1 + 1e-13, c = 0.427. Only that outcome, no maximum with b > -1, is asserted.
  std::vector<double> f;
  const int m = 1000;
  for (double rate : {2.5, 0.6})
    for (int i = 1; i <= m; ++i) f.push_back(-std::log(1.0 - (i - 0.5) / m) / rate);
  ForceFitOptions o;
  o.method = ForceFitMethod::mle;
  CHECK_THROWS_WITH(fit_force_pdf(f, o), Catch::Contains("rises toward the boundary b = -1"));
}

TEST_CASE("force fits reject empty, negative and constant inputs", "[prob]") {
  CHECK_THROWS_AS(fit_force_pdf(std::vector<double>{}), InputError);
  CHECK_THROWS_AS(fit_force_pdf(std::vector<double>(20, 1.0)), InputError);
  std::vector<double> neg(20, 1.0);
  neg[3] = -0.5;
  CHECK_THROWS_WITH(fit_force_pdf(neg), Catch::Contains("force 3 is -0.5"));
  CHECK_THROWS_AS(parse_force_fit_method("spss"), InputError);
  ForceFitOptions o;
  o.fit_quantile = 0.0;  // an empty histogram range
  CHECK_THROWS_WITH(fit_force_pdf(std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, o),
                    Catch::Contains("fit_quantile is 0"));
}
