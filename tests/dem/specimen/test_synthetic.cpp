// Synthetic specimens from the shipped gradations (dem/include/mixlab/dem/specimen/synthetic.h).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <catch2/catch.hpp>

#include "gradation_file.h"
#include "mixlab/dem/specimen/errors.h"
#include "mixlab/dem/specimen/synthetic.h"

using namespace mixlab::dem::specimen;
using mixlab::dem::specimen::testing::shipped_gradation;

namespace {

SyntheticSpecimen make(const std::string& gradation, std::uint64_t seed,
                       const SynthesisOptions& options = {}) {
  std::mt19937_64 engine(seed);
  return synthesize_specimen(shipped_gradation(gradation), options, engine);
}

double row_sieve_mm(const SieveRow& row) {
  return row.sieve_m * 1e3;
}

}  // namespace

TEST_CASE("A synthetic specimen is bit-identical for the same seed and differs for another",
          "[dem]") {
  const auto a = make("superpave-c", 7);
  const auto b = make("superpave-c", 7);
  const auto c = make("superpave-c", 8);
  CHECK(a.raster.phases() == b.raster.phases());
  CHECK(a.raster.grains() == b.raster.grains());
  CHECK(a.report.achieved_area_fraction == b.report.achieved_area_fraction);
  CHECK(a.raster.phases() != c.raster.phases());
}

TEST_CASE("Synthetic specimens of the four shipped gradations reach the default area fraction",
          "[dem]") {
  const std::string name = GENERATE("superpave-c", "cmhb-c", "pfc", "type-d");
  const std::uint64_t seed = GENERATE(1, 7, 2024);
  CAPTURE(name, seed);
  const auto s = make(name, seed);
  CAPTURE(s.report.achieved_area_fraction, s.report.grains);
  // Budget rule (synthetic.h): a polygon of area a is added while placed + a/2 <= budget, and the
  // last interval (2.36-4.75 mm) ends when draws no longer fit, so without placement failures the
  // total lands within half a last-interval grain of the target: a/2 < (pi/8) 4.75^2 = 8.86 mm^2,
  // 0.00113 of the 7854 mm^2 disk. Checked with 0.0012.
  int failures = 0;
  for (const auto& interval : s.report.intervals) failures += interval.failed_polygons;
  CHECK(failures == 0);
  CHECK(s.report.target_reached);
  CHECK(std::abs(s.report.achieved_area_fraction - 0.45) <= 0.0012);
}

TEST_CASE("An unreachable area fraction is reported as a shortfall with the achieved value",
          "[dem]") {
  SynthesisOptions options;
  options.target_area_fraction = 0.85;  // far beyond random sequential packing of polygons
  const auto s = make("superpave-c", 3, options);
  CHECK_FALSE(s.report.target_reached);
  CHECK(s.report.target_area_fraction == 0.85);
  CHECK(s.report.achieved_area_fraction < 0.85 - options.area_fraction_tolerance);
  CHECK(s.report.achieved_area_fraction > 0.45);  // it still packs as much as it can
  int failures = 0;
  for (const auto& interval : s.report.intervals) failures += interval.failed_polygons;
  CHECK(failures > 0);
}

TEST_CASE("Every placed polygon is its own grain: grains never overlap or touch", "[dem]") {
  const std::string name = GENERATE("superpave-c", "pfc");
  CAPTURE(name);
  const auto s = make(name, 11);
  const Raster& r = s.raster;
  int placed = 0;
  for (const auto& interval : s.report.intervals) placed += interval.grains;
  // Two polygons that touched would merge into one 4-connected component.
  CHECK(r.grain_count() == placed);
  // No pixel of one grain is an 8-neighbour of another grain's pixel (the one-pixel gap).
  int touching = 0;
  for (int row = 0; row < r.height(); ++row) {
    for (int col = 0; col < r.width(); ++col) {
      const auto g = r.grain(col, row);
      if (g == 0) continue;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int c = col + dc;
          const int rr = row + dr;
          if (c < 0 || rr < 0 || c >= r.width() || rr >= r.height()) continue;
          const auto h = r.grain(c, rr);
          touching += (h != 0 && h != g) ? 1 : 0;
        }
      }
    }
  }
  CHECK(touching == 0);
}

TEST_CASE("The achieved gradation of the four shipped gradations follows the target at 0.5 mm",
          "[dem]") {
  const std::string name = GENERATE("superpave-c", "cmhb-c", "pfc", "type-d");
  const std::uint64_t seed = GENERATE(1, 7, 2024);
  CAPTURE(name, seed);
  const auto s = make(name, seed);
  const auto rows = compare_gradation(grain_sizes(s.raster), shipped_gradation(name), 2.36e-3);
  double total_m2 = 0.0;
  for (const auto& g : grain_sizes(s.raster)) total_m2 += g.area_m2;
  // Percent passing at sieve s_k is 100 - (area retained above s_k) / total. Budgets are
  // cumulative, so the retained area above s_k misses its target by at most half a grain of the
  // interval just above (upper size u: area < pi u^2 / 4), and every grain is measured in the
  // interval it was drawn for (shape redraws). Tolerance: 100 * (pi/8) u^2 / total plus 0.3
  // points for the total itself being within 0.0012 / 0.45 of its target.
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const double u = rows[k - 1].sieve_m;
    const double tolerance = 100.0 * (std::numbers::pi / 8.0) * u * u / total_m2 + 0.3;
    CAPTURE(row_sieve_mm(rows[k]), rows[k].target_percent, rows[k].achieved_percent, tolerance);
    CHECK(std::abs(rows[k].achieved_percent - rows[k].target_percent) <= tolerance);
  }
  // Nothing is coarser than the top sieve (ratio of equal sums: rounding only).
  CHECK(rows.front().achieved_percent == Approx(100.0).margin(1e-9));
}

TEST_CASE("Synthesis rejects options it cannot honour", "[dem]") {
  std::mt19937_64 engine(1);
  const Gradation g = shipped_gradation("superpave-c");
  SynthesisOptions o;
  SECTION("full geometry has no size") {
    o.geometry = Geometry::full;
  }
  SECTION("target fraction 0") {
    o.target_area_fraction = 0.0;
  }
  SECTION("target fraction above 0.9") {
    o.target_area_fraction = 1.2;
  }
  SECTION("pixel size 0") {
    o.pixel_size_m = 0.0;
  }
  SECTION("negative pixel size") {
    o.pixel_size_m = -0.5e-3;
  }
  SECTION("cut-off above the largest sieve") {
    o.cutoff_m = 25e-3;
  }
  SECTION("elongation below 1") {
    o.max_elongation = 0.5;
  }
  SECTION("negative void fraction") {
    o.void_fraction = -0.01;
  }
  SECTION("void fraction above 0.5") {
    o.void_fraction = 0.6;
  }
  SECTION("void cluster diameter 0") {
    o.void_cluster_diameter_m = 0.0;
  }
  CHECK_THROWS_AS(synthesize_specimen(g, o, engine), SpecimenInputError);
}

namespace {

// FNV-1a (64 bit) over the phase bytes: a fingerprint of a raster, to compare with a recorded one.
std::uint64_t fingerprint(const Raster& r) {
  std::uint64_t h = 14695981039346656037ull;
  for (const Phase p : r.phases()) {
    h ^= static_cast<std::uint64_t>(p);
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

TEST_CASE("With void_fraction 0 a synthetic specimen has the same bits as before voids existed",
          "[dem]") {
  // Recorded with the generator before void_fraction was added: synthetic.cpp of commit 139899c
  // compiled with this fingerprint() and printing it (g++ -std=c++20, x86-64): superpave-c seed 7
  // at the default 0.5 mm, pfc seed 3 at 2 mm. Exact: the same bits or a change.
  SynthesisOptions coarse;
  coarse.pixel_size_m = 2e-3;
  const auto a = make("superpave-c", 7);
  const auto b = make("pfc", 3, coarse);
  CHECK(count_phases(a.raster).air_void == 0);
  CHECK(count_phases(b.raster).air_void == 0);
  CHECK(fingerprint(a.raster) == 0x5fa79ef13d0d361dull);
  CHECK(fingerprint(b.raster) == 0x572b09d6c9daca9bull);
}

namespace {

SynthesisOptions with_voids(double void_fraction, double pixel_m,
                            VoidPlacement placement = VoidPlacement::interstitial) {
  SynthesisOptions o;
  o.pixel_size_m = pixel_m;
  o.void_fraction = void_fraction;
  o.void_placement = placement;
  return o;
}

const char* name_of(VoidPlacement p) {
  return p == VoidPlacement::interstitial ? "interstitial" : "clustered";
}

// 4-connected components of the solid (matrix or aggregate) pixels: the DEM bodies.
int solid_components(const Raster& r) {
  const int w = r.width();
  const int h = r.height();
  auto solid = [&](int c, int rr) {
    const Phase p = r.phase(c, rr);
    return p == Phase::matrix || p == Phase::aggregate;
  };
  std::vector<int> label(static_cast<std::size_t>(w * h), 0);
  int count = 0;
  std::vector<std::pair<int, int>> stack;
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      if (!solid(col, row) || label[static_cast<std::size_t>(row * w + col)] != 0) continue;
      ++count;
      label[static_cast<std::size_t>(row * w + col)] = count;
      stack.assign(1, {col, row});
      while (!stack.empty()) {
        const auto [c, rr] = stack.back();
        stack.pop_back();
        const int nb[4][2] = {{c - 1, rr}, {c + 1, rr}, {c, rr - 1}, {c, rr + 1}};
        for (const auto& q : nb) {
          if (q[0] < 0 || q[1] < 0 || q[0] >= w || q[1] >= h || !solid(q[0], q[1])) continue;
          int& l = label[static_cast<std::size_t>(q[1] * w + q[0])];
          if (l == 0) {
            l = count;
            stack.push_back({q[0], q[1]});
          }
        }
      }
    }
  }
  return count;
}

}  // namespace

TEST_CASE("A synthetic void fraction is reached to within one pixel for the four gradations",
          "[dem]") {
  const std::string name = GENERATE("superpave-c", "cmhb-c", "pfc", "type-d");
  const double fraction = GENERATE(0.04, 0.20);
  const double pixel_m = GENERATE(2e-3, 0.5e-3);
  const auto placement = GENERATE(VoidPlacement::interstitial, VoidPlacement::clustered);
  CAPTURE(name, fraction, pixel_m, name_of(placement));
  const auto s = make(name, 5, with_voids(fraction, pixel_m, placement));
  const PhaseCounts counts = count_phases(s.raster);
  // The grower stops at llround(fraction * inside) void pixels (synthetic.cpp) and the matrix
  // (at least 1 - 0.45 - 0.20 = 0.35 of the inside) has room, so the count is exact to rounding:
  // within 0.5 pixel of fraction * inside.
  CHECK(std::abs(static_cast<double>(counts.air_void) -
                 fraction * static_cast<double>(counts.inside())) <= 0.5);
  CHECK(s.report.void_target_reached);
  CHECK(s.report.achieved_void_fraction == counts.void_fraction());
  CHECK(s.report.target_void_fraction == fraction);
}

TEST_CASE("Synthetic voids replace matrix only: aggregates and grains are those without voids",
          "[dem]") {
  const std::string name = GENERATE("superpave-c", "pfc");
  const auto placement = GENERATE(VoidPlacement::interstitial, VoidPlacement::clustered);
  CAPTURE(name, name_of(placement));
  SynthesisOptions dense;
  dense.pixel_size_m = 1e-3;
  const auto without = make(name, 9, dense);
  const auto with = make(name, 9, with_voids(0.2, 1e-3, placement));
  // The aggregates are placed before any void draw, from the same engine sequence, so every
  // aggregate pixel and grain id must be identical; every void pixel was matrix before.
  CHECK(with.raster.grains() == without.raster.grains());
  int voids_on_non_matrix = 0;
  int changed_non_void = 0;
  for (std::size_t i = 0; i < with.raster.phases().size(); ++i) {
    const Phase a = with.raster.phases()[i];
    const Phase b = without.raster.phases()[i];
    if (a == Phase::air_void && b != Phase::matrix) ++voids_on_non_matrix;
    if (a != Phase::air_void && a != b) ++changed_non_void;
  }
  CHECK(voids_on_non_matrix == 0);
  CHECK(changed_non_void == 0);
  CHECK(count_phases(with.raster).air_void > 0);
  CHECK(with.report.achieved_area_fraction == without.report.achieved_area_fraction);
}

TEST_CASE("A specimen with synthetic voids stays one 4-connected body of disks", "[dem]") {
  const std::string name = GENERATE("superpave-c", "cmhb-c", "pfc", "type-d");
  const std::uint64_t seed = GENERATE(1, 2, 3);
  const auto placement = GENERATE(VoidPlacement::interstitial, VoidPlacement::clustered);
  CAPTURE(name, seed, name_of(placement));
  // 2 mm pixels and 20 % voids: the thinnest matrix of the analyses (one-pixel gaps between
  // grains), where a careless void would cut a grain or a matrix island loose.
  const auto s = make(name, seed, with_voids(0.2, 2e-3, placement));
  REQUIRE(count_phases(s.raster).air_void > 0);
  CHECK(solid_components(s.raster) == 1);
}

TEST_CASE("A void fraction the matrix cannot hold is reported as a shortfall, still one body",
          "[dem]") {
  const auto placement = GENERATE(VoidPlacement::interstitial, VoidPlacement::clustered);
  CAPTURE(name_of(placement));
  SynthesisOptions o = with_voids(0.5, 2e-3, placement);
  o.target_area_fraction = 0.55;  // PFC reaches about 0.53 at 2 mm: matrix about 0.47 < 0.5
  const auto s = make("pfc", 4, o);
  CAPTURE(s.report.achieved_area_fraction, s.report.achieved_void_fraction);
  CHECK_FALSE(s.report.void_target_reached);
  CHECK(s.report.achieved_void_fraction < 0.5 - o.void_fraction_tolerance);
  CHECK(s.report.achieved_void_fraction > 0.2);  // it still removes what it can
  CHECK(solid_components(s.raster) == 1);
}

TEST_CASE("A synthetic specimen with voids is bit-identical for the same seed", "[dem]") {
  const auto placement = GENERATE(VoidPlacement::interstitial, VoidPlacement::clustered);
  CAPTURE(name_of(placement));
  const auto a = make("pfc", 21, with_voids(0.2, 1e-3, placement));
  const auto b = make("pfc", 21, with_voids(0.2, 1e-3, placement));
  const auto c = make("pfc", 22, with_voids(0.2, 1e-3, placement));
  CHECK(a.raster.phases() == b.raster.phases());
  CHECK(a.report.void_pores == b.report.void_pores);
  CHECK(a.raster.phases() != c.raster.phases());
}

TEST_CASE("Clustered synthetic voids grow as clusters of the requested size", "[dem]") {
  // At 0.5 mm a 3 mm cluster is round(pi/4 * 6^2) = 28 pixels; clusters stop early only where
  // the frontier runs out of matrix, so the number of clusters started lies between the void
  // pixels over 28 and (with a 10 % allowance for clusters cut short by grains; seeds 1, 2, 3, 6
  // measured 1-3 % more clusters than voids / 28) a little more.
  const auto s = make("superpave-c", 6, with_voids(0.1, 0.5e-3, VoidPlacement::clustered));
  const auto voids = static_cast<double>(count_phases(s.raster).air_void);
  CAPTURE(voids, s.report.void_clusters);
  CHECK(s.report.void_clusters >= static_cast<int>(std::floor(voids / 28.0)));
  CHECK(s.report.void_clusters <= static_cast<int>(std::ceil(1.1 * voids / 28.0)));
}

TEST_CASE("Interstitial voids sit farther from the aggregates than the matrix they leave",
          "[dem]") {
  const auto without = make("pfc", 12, [] {
    SynthesisOptions o;
    o.pixel_size_m = 1e-3;
    return o;
  }());
  const auto with = make("pfc", 12, with_voids(0.2, 1e-3));
  // Squared Euclidean distance (pixels) from a pixel to the nearest aggregate pixel, brute force
  // over the aggregate pixels: an independent check of the chamfer ordering.
  std::vector<std::pair<int, int>> aggregate;
  const Raster& r = with.raster;
  for (int row = 0; row < r.height(); ++row)
    for (int col = 0; col < r.width(); ++col)
      if (r.phase(col, row) == Phase::aggregate) aggregate.emplace_back(col, row);
  auto nearest = [&](int col, int row) {
    int best = 1 << 30;
    for (const auto& [c, rr] : aggregate)
      best = std::min(best, (c - col) * (c - col) + (rr - row) * (rr - row));
    return std::sqrt(static_cast<double>(best));
  };
  double void_sum = 0.0, matrix_sum = 0.0;
  int voids = 0, matrix = 0, void_touching = 0;
  for (int row = 0; row < r.height(); ++row) {
    for (int col = 0; col < r.width(); ++col) {
      const Phase p = r.phase(col, row);
      if (p == Phase::air_void) {
        const double d = nearest(col, row);
        void_sum += d;
        ++voids;
        void_touching += d <= 1.0 ? 1 : 0;
      } else if (p == Phase::matrix) {
        matrix_sum += nearest(col, row);
        ++matrix;
      }
    }
  }
  REQUIRE(voids > 0);
  REQUIRE(matrix > 0);
  CAPTURE(void_sum / voids, matrix_sum / matrix, void_touching);
  // Voids take the pixels of largest distance (up to a 1-pixel jitter and the 8 % chamfer
  // error), so every remaining matrix pixel is on average closer to a stone than every void.
  CHECK(void_sum / voids > matrix_sum / matrix + 1.0);
  // A pixel edge-adjacent to a stone is void only where the connectivity rule left no choice;
  // with 0.2 voids and about 0.23 matrix the coat of matrix around the stones stays: fewer than
  // 5 % of the void pixels touch a stone.
  CHECK(void_touching < voids / 20);
}

namespace {

SynthesisOptions touching(double p, double pixel_m = 2e-3) {
  SynthesisOptions o;
  o.pixel_size_m = pixel_m;
  o.touch_probability = p;
  return o;
}

}  // namespace

TEST_CASE("With touch_probability 0 a synthetic specimen has the bits it had before contacts",
          "[dem]") {
  // The same fingerprints as the void test above (recorded before stones could touch).
  const auto b = make("pfc", 3, touching(0.0));
  CHECK(fingerprint(b.raster) == 0x572b09d6c9daca9bull);
  CHECK(b.report.touching_pairs == 0);
  CHECK(b.report.contacts_per_grain == 0.0);
}

TEST_CASE("Grains slid into contact stay separate grains that share pixel edges", "[dem]") {
  const std::string name = GENERATE("superpave-c", "pfc");
  CAPTURE(name);
  const auto s = make(name, 11, touching(1.0));
  int placed = 0;
  for (const auto& interval : s.report.intervals) placed += interval.grains;
  // Every placed polygon is still one grain (labels, not connectivity, separate them) ...
  CHECK(s.raster.grain_count() == placed);
  // ... and most of them now touch another: each slide ends in edge contact unless a corner or
  // the geometry's edge stops it, so at p = 1 the pairs are at least 0.8 x the grains (measured
  // 168 pairs for 161 grains on superpave-c seed 1 at 2 mm).
  const GrainContacts c = grain_contacts(s.raster);
  CHECK(c.touching_pairs == s.report.touching_pairs);
  CHECK(static_cast<double>(c.touching_pairs) >= 0.8 * placed);
  CHECK(s.report.contacts_per_grain ==
        Approx(2.0 * static_cast<double>(c.touching_pairs) / placed));
  CHECK(s.report.contact_length_m == Approx(static_cast<double>(c.contact_edges) * 2e-3));
}

TEST_CASE("More grains touch as touch_probability rises, at the same area fraction", "[dem]") {
  const auto none = make("cmhb-c", 5, touching(0.0));
  const auto half = make("cmhb-c", 5, touching(0.5));
  const auto all = make("cmhb-c", 5, touching(1.0));
  CHECK(none.report.touching_pairs == 0);
  CHECK(half.report.touching_pairs > 0);
  CHECK(all.report.touching_pairs > half.report.touching_pairs);
  for (const auto* s : {&none, &half, &all}) CHECK(s->report.target_reached);
}

TEST_CASE("A synthetic specimen with touching grains is bit-identical for the same seed", "[dem]") {
  const auto a = make("pfc", 9, touching(0.7));
  const auto b = make("pfc", 9, touching(0.7));
  CHECK(a.raster.phases() == b.raster.phases());
  CHECK(a.raster.grains() == b.raster.grains());
}

TEST_CASE("touch_probability outside [0, 1] is refused", "[dem]") {
  std::mt19937_64 engine(1);
  for (const double p : {-0.1, 1.5, std::nan("")}) {
    CAPTURE(p);
    CHECK_THROWS_AS(synthesize_specimen(shipped_gradation("pfc"), touching(p), engine),
                    SpecimenInputError);
  }
}
