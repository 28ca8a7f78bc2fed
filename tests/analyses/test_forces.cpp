// Force statistics of a load stage (apps/analyses/forces.h) on hand-made snapshots, where every
// expected value follows from the definitions in the header.
#include <catch2/catch.hpp>

#include "mixlab/analyses/blend_chart.h"
#include "mixlab/analyses/errors.h"
#include "mixlab/analyses/forces.h"

namespace an = mixlab::analyses;
namespace dem = mixlab::dem;

namespace {

dem::ContactSnapshot contact(std::size_t i, std::size_t j, dem::ContactType type, double fn,
                             double fs, bool wall = false) {
  dem::ContactSnapshot c;
  c.i = i, c.j = j, c.type = type, c.fn = fn, c.fs = fs, c.wall = wall, c.bonded = fn < 0;
  return c;
}

// Disks 0,1 in grain 0, disk 2 in grain 1, disk 3 matrix; contacts of every kind and one wall.
dem::Snapshot hand_snapshot() {
  dem::Snapshot s;
  s.disks.resize(4);
  s.disks[0].grain = 0, s.disks[1].grain = 0, s.disks[2].grain = 1, s.disks[3].grain = -1;
  s.disks[3].phase = dem::Phase::matrix;
  using T = dem::ContactType;
  s.contacts = {contact(0, 1, T::aggregate_aggregate, 100.0, 5.0),
                contact(1, 2, T::aggregate_aggregate, -20.0, 30.0),
                contact(2, 3, T::aggregate_matrix, 60.0, -10.0),
                contact(3, 3, T::matrix_matrix, -5.0, 0.0),
                contact(0, 0, T::aggregate_wall, 5000.0, 100.0, true)};
  return s;
}

}  // namespace

TEST_CASE("quantile_type7 matches R's default quantile", "[analyses]") {
  // tests/reference/analyses/quantile_type7.R: quantile(c(3,1,4,1,5,9,2,6), c(0,.25,.5,.75,1))
  // = 1, 1.75, 3.5, 5.25, 9 and quantile(c(10,20), .75) = 17.5; exact in binary, so exact here.
  const std::vector<double> x{3, 1, 4, 1, 5, 9, 2, 6};
  CHECK(an::quantile_type7(x, 0.0) == 1.0);
  CHECK(an::quantile_type7(x, 0.25) == 1.75);
  CHECK(an::quantile_type7(x, 0.5) == 3.5);
  CHECK(an::quantile_type7(x, 0.75) == 5.25);
  CHECK(an::quantile_type7(x, 1.0) == 9.0);
  CHECK(an::quantile_type7({10, 20}, 0.75) == 17.5);
  CHECK_THROWS_AS(an::quantile_type7({}, 0.5), an::AnalysisInputError);
  CHECK_THROWS_AS(an::quantile_type7(x, 1.5), an::AnalysisInputError);
}

TEST_CASE("stage_forces splits compression, shear and tension by contact type and skips walls",
          "[analyses]") {
  const an::StageForces f = an::stage_forces(hand_snapshot());
  using G = an::ContactGroup;
  using C = an::ForceComponent;
  // AA: compression {100}, tension {20}, shear {5, 30}
  CHECK(f.at(G::aa, C::compression).count == 1);
  CHECK(f.at(G::aa, C::compression).max == 100.0);
  CHECK(f.at(G::aa, C::tension).mean == 20.0);
  CHECK(f.at(G::aa, C::shear).mean == 17.5);
  CHECK(f.at(G::aa, C::shear).q3 == Approx(23.75).epsilon(1e-15));  // 5 + 0.75 * 25
  // MM: tension {5}; AM: compression {60}, shear {10}
  CHECK(f.at(G::mm, C::tension).max == 5.0);
  CHECK(f.at(G::mm, C::compression).count == 0);
  CHECK(f.at(G::am, C::shear).max == 10.0);
  // all: compression {100, 60} (the 5000 N wall contact is a load, not an internal force)
  CHECK(f.at(G::all, C::compression).count == 2);
  CHECK(f.at(G::all, C::compression).mean == 80.0);
  CHECK(f.at(G::all, C::shear).count == 4);
  CHECK(f.max_internal == 100.0);  // max over disk-disk contacts of max(|Fn|, |Fs|)
}

TEST_CASE("normalised_compression divides by strength times contact area and collects per grain",
          "[analyses]") {
  // sigma_c d t = 1e6 Pa * 1e-3 m * 0.05 m = 50 N: AA 100 N -> 2, AM 60 N -> 1.2; the tensile AA
  // and the MM contact are not compressed aggregate contacts.
  const auto n = an::normalised_compression(hand_snapshot(), 1e6, 1e-3, 0.05);
  REQUIRE(n.values.size() == 2);
  CHECK(n.values[0] == Approx(2.0).epsilon(1e-14));
  CHECK(n.values[1] == Approx(1.2).epsilon(1e-14));
  REQUIRE(n.grains.size() == 2);
  CHECK(n.grains[0].grain == 0);
  CHECK(n.grains[0].contacts == 1);
  CHECK(n.grains[1].max_normalised == Approx(1.2).epsilon(1e-14));
  CHECK_THROWS_AS(an::normalised_compression(hand_snapshot(), 0.0, 1e-3, 0.05),
                  an::AnalysisInputError);
}

TEST_CASE("competition_rank gives ties the best rank, as table 3.7 ranks granite and sandstone 2",
          "[analyses]") {
  // Table 3.7 order of normalised forces: gravel lowest (1), granite = sandstone (2), hard
  // limestone (4), soft limestone highest (5).
  const std::vector<double> v{0.4, 0.5, 0.2, 0.3, 0.3};  // hard, soft, gravel, granite, sandstone
  CHECK(an::competition_rank(v, true) == std::vector<int>{4, 5, 1, 2, 2});
  CHECK(an::competition_rank(v, false) == std::vector<int>{2, 1, 5, 3, 3});
}

TEST_CASE("mean_sd uses the n-1 divisor, as R's sd()", "[analyses]") {
  // tests/reference/analyses/quantile_type7.R: mean 4.9249999999999998, sd 3.2543240465571341
  const auto s = an::mean_sd({2.5, 7.25, 1.125, 9.0, 4.75});
  CHECK(s.mean == Approx(4.925).epsilon(1e-15));
  CHECK(s.sd == Approx(3.2543240465571341).epsilon(1e-14));  // a few ulps of summation order
}

TEST_CASE("reduction and percent change follow tables 4.1 and 4.2", "[analyses]") {
  // Table 4.2 CMHB-C: 206 psi at 0 %, 94 psi at 100 %: change 100 (94 - 206) / 206 = -54.37 %.
  CHECK(an::percent_change(94.0, 206.0) == Approx(-54.368932038834949).epsilon(1e-14));
  CHECK(an::reduction_percent(94.0, 206.0) == Approx(54.368932038834949).epsilon(1e-14));
  CHECK_THROWS_AS(an::percent_change(1.0, 0.0), an::AnalysisInputError);
}

TEST_CASE("first_crossing interpolates the soft percentage where a reduction level is reached",
          "[analyses]") {
  const std::vector<double> p{0, 10, 20, 30}, red{0, 4, 12, 30};
  CHECK(*an::first_crossing(p, red, 8.0) == Approx(15.0).epsilon(1e-15));  // halfway 4 -> 12
  CHECK(*an::first_crossing(p, red, 0.0) == 0.0);
  CHECK_FALSE(an::first_crossing(p, red, 31.0).has_value());
  CHECK_THROWS_AS(an::first_crossing({0, 0}, {1, 2}, 1.0), an::AnalysisInputError);
}
