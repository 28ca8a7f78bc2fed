// Strength fields (apps/analyses/strength_field.h): per-contact draws for the variability study and
// soft grains for blends, on small hand-made models.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "mixlab/analyses/blend_chart.h"
#include "mixlab/analyses/errors.h"
#include "mixlab/analyses/strength_field.h"

namespace an = mixlab::analyses;
namespace dem = mixlab::dem;
namespace stats = mixlab::stats;

namespace {

// A row of `grains` two-disk grains along x (1 mm disks), each grain joined to the next by a
// matrix disk: bonds AA inside a grain, AM to the matrix disks. Strengths 100 N (normal), 50 N
// (shear).
dem::Model row_model(int grains) {
  dem::Model m;
  m.thickness = 0.05;
  double x = 0.0;
  for (int g = 0; g < grains; ++g) {
    const auto a = m.add_disk({x, 0}, 5e-4, 2500, dem::Phase::aggregate, g);
    const auto b = m.add_disk({x + 1e-3, 0}, 5e-4, 2500, dem::Phase::aggregate, g);
    m.add_bond(a, b, 100.0, 50.0);
    const auto c = m.add_disk({x + 2e-3, 0}, 5e-4, 2500, dem::Phase::matrix, -1);
    m.add_bond(b, c, 100.0, 50.0);
    x += 3e-3;
  }
  return m;
}

}  // namespace

TEST_CASE("choose_soft_grains picks round(n p / 100) distinct grains", "[analyses]") {
  std::vector<std::int32_t> grains(37);
  for (int i = 0; i < 37; ++i) grains[static_cast<std::size_t>(i)] = i * 3;
  for (double p : {0.0, 10.0, 50.0, 70.0, 100.0}) {
    CAPTURE(p);
    stats::Engine e(11);
    const auto soft = an::choose_soft_grains(grains, p, e);
    CHECK(soft.size() == static_cast<std::size_t>(std::lround(37 * p / 100)));  // 0, 4, 19, 26, 37
    CHECK(std::is_sorted(soft.begin(), soft.end()));
    CHECK(std::adjacent_find(soft.begin(), soft.end()) == soft.end());
    for (auto g : soft) CHECK(std::binary_search(grains.begin(), grains.end(), g));
  }
  stats::Engine e(1);
  CHECK_THROWS_AS(an::choose_soft_grains(grains, 101.0, e), an::AnalysisInputError);
}

TEST_CASE("with one seed the soft grains of a lower percentage are a subset of a higher one",
          "[analyses]") {
  // Partial Fisher-Yates: the first s picks do not depend on how many picks follow.
  std::vector<std::int32_t> grains(50);
  for (int i = 0; i < 50; ++i) grains[static_cast<std::size_t>(i)] = i;
  stats::Engine e20(5), e60(5), other(6);
  const auto s20 = an::choose_soft_grains(grains, 20, e20);
  const auto s60 = an::choose_soft_grains(grains, 60, e60);
  CHECK(std::includes(s60.begin(), s60.end(), s20.begin(), s20.end()));
  CHECK(an::choose_soft_grains(grains, 20, other) != s20);  // another seed, another blend
}

TEST_CASE("soften_grains scales only the AA bonds of soft grains", "[analyses]") {
  dem::Model m = row_model(3);
  CHECK(an::grain_ids(m) == std::vector<std::int32_t>{0, 1, 2});
  CHECK(an::soften_grains(m, {1}, 0.5, 0.25) == 1);
  // bonds in order: AA g0, AM, AA g1, AM, AA g2, AM
  CHECK(m.bonds[2].n_strength == 50.0);
  CHECK(m.bonds[2].s_strength == 12.5);
  for (std::size_t k : {0u, 1u, 3u, 4u, 5u}) CHECK(m.bonds[k].n_strength == 100.0);
  CHECK_THROWS_AS(an::soften_grains(m, {1}, 0.0, 1.0), an::AnalysisInputError);
}

TEST_CASE("central_soft_share counts soft aggregate disks within the radius", "[analyses]") {
  dem::Model m = row_model(3);  // aggregate disks at x = 0, 1, 3, 4, 6, 7 mm
  // radius 4.5 mm: aggregate disks at 0, 1, 3, 4 mm (grains 0 and 1); grain 1 soft -> 2 of 4
  CHECK(an::central_soft_share(m, {1}, 4.5e-3) == 0.5);
  CHECK(an::soft_area_share(m, {1}) == Approx(2.0 / 6.0).epsilon(1e-15));
  CHECK_THROWS_AS(an::central_soft_share(m, {1}, 0.0), an::AnalysisInputError);
}

TEST_CASE("drawn AA multipliers follow the distribution and repeat with the seed", "[analyses]") {
  dem::Model m = row_model(4000);
  dem::Model again = m;
  const stats::Distribution normal(stats::Family::normal, {1.0, 0.2});
  stats::Engine e(42), e2(42);
  CHECK(an::draw_aggregate_bond_strengths(m, normal, 0.0, e) == 4000);
  an::draw_aggregate_bond_strengths(again, normal, 0.0, e2);
  std::vector<double> x;
  for (std::size_t k = 0; k < m.bonds.size(); ++k) {
    CHECK(m.bonds[k].n_strength == again.bonds[k].n_strength);  // same seed, same bits
    if (k % 2 == 0) {
      x.push_back(m.bonds[k].n_strength / 100.0);
      CHECK(m.bonds[k].s_strength == Approx(50.0 * x.back()).epsilon(1e-15));  // one draw for both
    } else {
      CHECK(m.bonds[k].n_strength == 100.0);  // AM untouched
    }
  }
  const auto s = an::mean_sd(x);
  // n = 4000 draws of N(1, 0.2): the sample mean's sd is 0.2/sqrt(4000) = 0.0032, the sample sd's
  // about 0.2/sqrt(2*4000) = 0.0022; 4 of them each (a false alarm 1 in ~16000).
  CHECK(s.mean == Approx(1.0).margin(4 * 0.0032));
  CHECK(s.sd == Approx(0.2).margin(4 * 0.0022));
  CHECK(*std::min_element(x.begin(), x.end()) > 0.0);
}

TEST_CASE("the truncation bound keeps every multiplier above it", "[analyses]") {
  dem::Model m = row_model(2000);
  const stats::Distribution wide(stats::Family::normal, {1.0, 0.5});  // 2.3 % below 0 untruncated
  stats::Engine e(3);
  an::draw_aggregate_bond_strengths(m, wide, 0.2, e);
  for (std::size_t k = 0; k < m.bonds.size(); k += 2) CHECK(m.bonds[k].n_strength >= 20.0);
  CHECK_THROWS_AS(an::draw_aggregate_bond_strengths(m, wide, 1e9, e), an::AnalysisInputError);
}
