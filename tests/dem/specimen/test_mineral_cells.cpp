// Mineral-grain cells: the seeded Poisson-Voronoi tessellation of a raster
// (dem/include/mixlab/dem/specimen/mineral_cells.h). The centres are recomputed here from the
// header's recipe, so the bucket search is checked against a brute-force nearest-centre scan.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "mixlab/dem/specimen/errors.h"
#include "mixlab/dem/specimen/mineral_cells.h"

using namespace mixlab::dem::specimen;

namespace {

// K = max(1, round(width height / cell_px^2)) (header).
std::int32_t expected_count(int width, int height, double cell_px) {
  const double area = static_cast<double>(width) * static_cast<double>(height);
  return static_cast<std::int32_t>(std::max(1.0, std::round(area / (cell_px * cell_px))));
}

// The header's recipe, written out independently: per centre two uniforms, x then y, each the top
// 53 bits of one mt19937_64 output, times width resp. height; then every pixel centre
// (col + 0.5, row + 0.5) goes to its nearest centre by squared distance, a tie to the lower index.
std::vector<std::int32_t> brute_force_cells(int width, int height, double cell_px,
                                            std::uint64_t seed) {
  const std::int32_t k_count = expected_count(width, height, cell_px);
  std::mt19937_64 engine(seed);
  std::vector<double> cx, cy;
  for (std::int32_t k = 0; k < k_count; ++k) {
    const double ux = static_cast<double>(engine() >> 11) * 0x1.0p-53;
    const double uy = static_cast<double>(engine() >> 11) * 0x1.0p-53;
    cx.push_back(ux * width);
    cy.push_back(uy * height);
  }
  std::vector<std::int32_t> out;
  out.reserve(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int row = 0; row < height; ++row)
    for (int col = 0; col < width; ++col) {
      const double px = col + 0.5, py = row + 0.5;
      double best = std::numeric_limits<double>::infinity();
      std::int32_t best_k = -1;
      for (std::int32_t k = 0; k < k_count; ++k) {
        const double dx = px - cx[static_cast<std::size_t>(k)];
        const double dy = py - cy[static_cast<std::size_t>(k)];
        const double d2 = dx * dx + dy * dy;
        if (d2 < best) best = d2, best_k = k;  // ascending k and strict <: a tie keeps the lower
      }
      out.push_back(best_k);
    }
  return out;
}

// Pixel count of every cell id 0..count-1.
std::vector<long> cell_areas(const MineralCells& cells) {
  std::vector<long> area(static_cast<std::size_t>(cells.count), 0);
  for (const std::int32_t c : cells.cell) ++area[static_cast<std::size_t>(c)];
  return area;
}

}  // namespace

TEST_CASE(
    "The bucket search of mineral cells gives exactly the brute-force nearest centre of "
    "every pixel",
    "[dem][mineral_grains]") {
  struct Case {
    int width, height;
    double cell_px;
    std::uint64_t seed;
  };
  // 37 x 23 is a multiple of none of the cell sizes; cell_px 1 has one centre per pixel (K = 851),
  // 40 is larger than the raster (one bucket, K = 1); 2.5 and 7.3 are not integers; the thin and
  // the single-pixel rasters put every pixel in the border buckets.
  const std::vector<Case> cases{{37, 23, 1.0, 1},     {37, 23, 2.5, 1},  {37, 23, 3.0, 1},
                                {37, 23, 7.3, 1},     {37, 23, 40.0, 1}, {37, 23, 2.5, 99},
                                {37, 23, 7.3, 12345}, {64, 48, 4.0, 7},  {100, 3, 1.7, 3},
                                {3, 100, 11.0, 5},    {1, 1, 1.0, 2},    {1, 57, 2.2, 8},
                                {200, 150, 9.9, 42}};
  for (const Case& c : cases) {
    CAPTURE(c.width, c.height, c.cell_px, c.seed);
    const MineralCells cells = mineral_cells(c.width, c.height, c.cell_px, c.seed);
    REQUIRE(cells.width == c.width);
    REQUIRE(cells.height == c.height);
    REQUIRE(cells.count == expected_count(c.width, c.height, c.cell_px));
    REQUIRE(cells.cell.size() ==
            static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height));
    const std::vector<std::int32_t> expected =
        brute_force_cells(c.width, c.height, c.cell_px, c.seed);
    int mismatches = 0, first_col = -1, first_row = -1;
    for (int row = 0; row < c.height; ++row)
      for (int col = 0; col < c.width; ++col) {
        const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(c.width) +
                              static_cast<std::size_t>(col);
        CHECK(cells.at(col, row) == cells.cell[i]);  // at() is row-major
        if (cells.cell[i] != expected[i]) {
          if (mismatches == 0) first_col = col, first_row = row;
          ++mismatches;
        }
      }
    CAPTURE(first_col, first_row);
    CHECK(mismatches == 0);
  }
}

TEST_CASE("The number of mineral cells is max(1, round(width height / cell_px^2))",
          "[dem][mineral_grains]") {
  CHECK(mineral_cells(37, 23, 1.0, 1).count == 851);
  CHECK(mineral_cells(37, 23, 2.5, 1).count == 136);  // 851 / 6.25 = 136.16
  CHECK(mineral_cells(37, 23, 3.0, 1).count == 95);   // 851 / 9 = 94.56
  CHECK(mineral_cells(37, 23, 7.3, 1).count == 16);   // 851 / 53.29 = 15.97
  CHECK(mineral_cells(37, 23, 40.0, 1).count == 1);   // 0.53 rounds to 1
  CHECK(mineral_cells(10, 10, 30.0, 1).count == 1);   // 0.11 rounds to 0, then max(1, .)
  CHECK(mineral_cells(10, 10, 1e6, 1).count == 1);
  CHECK(mineral_cells(20, 10, 2.0, 1).count == 50);  // exactly 50
  CHECK(mineral_cells(5, 5, 2.0, 1).count == 6);     // 6.25 rounds down
  CHECK(mineral_cells(7, 10, 2.0, 1).count == 18);   // 17.5 rounds half away from zero
  // Every pixel carries an id in 0..K-1.
  for (const double cell_px : {1.0, 2.5, 3.0, 7.3, 40.0}) {
    CAPTURE(cell_px);
    const MineralCells cells = mineral_cells(37, 23, cell_px, 4);
    CHECK(cells.count == expected_count(37, 23, cell_px));
    const auto [lo, hi] = std::minmax_element(cells.cell.begin(), cells.cell.end());
    CHECK(*lo >= 0);
    CHECK(*hi < cells.count);
  }
  // One centre: every pixel in cell 0.
  const MineralCells one = mineral_cells(37, 23, 40.0, 9);
  CHECK(std::all_of(one.cell.begin(), one.cell.end(), [](std::int32_t c) { return c == 0; }));
}

TEST_CASE("Mineral cells are identical for the same seed and differ for another seed",
          "[dem][mineral_grains]") {
  const MineralCells a = mineral_cells(60, 40, 5.0, 17);
  const MineralCells b = mineral_cells(60, 40, 5.0, 17);
  const MineralCells c = mineral_cells(60, 40, 5.0, 18);
  CHECK(a.count == b.count);
  CHECK(a.cell == b.cell);
  CHECK(c.count == a.count);  // K does not depend on the seed
  CHECK(a.cell != c.cell);
  // Not just a relabelling either: the partitions differ (some 4-neighbour pair is together in
  // one tessellation and apart in the other).
  bool partition_differs = false;
  for (int row = 0; row < 40 && !partition_differs; ++row)
    for (int col = 0; col + 1 < 60; ++col)
      if ((a.at(col, row) == a.at(col + 1, row)) != (c.at(col, row) == c.at(col + 1, row))) {
        partition_differs = true;
        break;
      }
  CHECK(partition_differs);
}

TEST_CASE("The mean mineral cell area is cell_px squared and the areas spread as Poisson cells do",
          "[dem][mineral_grains]") {
  // Over all K cells the mean pixel area is width height / K, within a factor 1 +- 1/(2K) of
  // cell_px^2 by the rounding of K alone (K >= 1000 here: 0.05 %). Over the non-empty cells it can
  // only be larger: a cell owns no pixel centre only when its Voronoi area is far below one pixel,
  // which for a Poisson-Voronoi cell of mean area >= 36 pixels has probability ~1e-4 per cell
  // (gamma-like area distribution, shape ~3.6), so a few cells at most. 2 % leaves room for those
  // and is still tight enough to catch a wrong K or a wrong coordinate scale (e.g. x drawn on
  // [0, height), which would pile the cells into part of the raster and leave many empty).
  struct Case {
    int width, height;
    double cell_px;
    std::uint64_t seed;
  };
  for (const Case c : {Case{300, 200, 6.0, 1}, Case{300, 200, 6.0, 2}, Case{240, 400, 8.5, 3},
                       Case{500, 120, 7.0, 4}}) {
    CAPTURE(c.width, c.height, c.cell_px, c.seed);
    const MineralCells cells = mineral_cells(c.width, c.height, c.cell_px, c.seed);
    const std::vector<long> area = cell_areas(cells);
    const double target = c.cell_px * c.cell_px;
    const double total = static_cast<double>(c.width) * static_cast<double>(c.height);
    CHECK(total / cells.count == Approx(target).epsilon(1.0 / (2.0 * cells.count) + 1e-12));
    const auto nonempty = std::count_if(area.begin(), area.end(), [](long a) { return a > 0; });
    CHECK(total / static_cast<double>(nonempty) == Approx(target).epsilon(0.02));
    // The coefficient of variation of the cell areas: 0.529 for an unbounded Poisson-Voronoi
    // tessellation (Ferenc and Neda 2007: variance 0.280 of the area over its mean); the cells cut
    // by the raster edge add spread. A regular grid gives 0, a jittered one much less. With
    // >= 1000 cells the sampling error of the CoV is about 0.02, so [0.45, 0.70] is safe.
    double mean = 0.0, var = 0.0;
    for (const long a : area) mean += static_cast<double>(a);
    mean /= static_cast<double>(area.size());
    for (const long a : area)
      var += (static_cast<double>(a) - mean) * (static_cast<double>(a) - mean);
    var /= static_cast<double>(area.size() - 1);
    const double cov = std::sqrt(var) / mean;
    CAPTURE(cov);
    CHECK(cov > 0.45);
    CHECK(cov < 0.70);
  }
}

TEST_CASE("Mineral cells reject a raster below one pixel and a cell below one pixel or not finite",
          "[dem][mineral_grains]") {
  CHECK_THROWS_AS(mineral_cells(0, 10, 2.0, 1), SpecimenInputError);
  CHECK_THROWS_AS(mineral_cells(10, 0, 2.0, 1), SpecimenInputError);
  CHECK_THROWS_AS(mineral_cells(-3, 10, 2.0, 1), SpecimenInputError);
  CHECK_THROWS_AS(mineral_cells(10, -1, 2.0, 1), SpecimenInputError);
  CHECK_THROWS_WITH(mineral_cells(0, 10, 2.0, 1),
                    Catch::Contains("mineral_cells") && Catch::Contains("width x height"));
  CHECK_THROWS_AS(mineral_cells(10, 10, 0.999, 1), SpecimenInputError);
  CHECK_THROWS_AS(mineral_cells(10, 10, 0.0, 1), SpecimenInputError);
  CHECK_THROWS_AS(mineral_cells(10, 10, -2.0, 1), SpecimenInputError);
  CHECK_THROWS_AS(mineral_cells(10, 10, std::numeric_limits<double>::quiet_NaN(), 1),
                  SpecimenInputError);
  CHECK_THROWS_AS(mineral_cells(10, 10, std::numeric_limits<double>::infinity(), 1),
                  SpecimenInputError);
  CHECK_THROWS_WITH(mineral_cells(10, 10, 0.5, 1),
                    Catch::Contains("mineral_cells") && Catch::Contains("cell_px"));
  // The boundary values are accepted.
  CHECK_NOTHROW(mineral_cells(1, 1, 1.0, 1));
}
