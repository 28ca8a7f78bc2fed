#pragma once
// Mineral-grain cells: a seeded Poisson-Voronoi tessellation of a raster, used to give a rock's
// aggregate pixels mineral grains (the grain-based model of Potyondy 2010, on the pixel lattice;
// docs/calibration.md "Mineral grains"). Not the raster's grains: those are the aggregate
// particles (4-connected components); mineral cells subdivide them.
//
// Construction: K = max(1, round(width height / cell_px^2)) centres, independent and uniform on
// [0, width) x [0, height) in pixel units (x = column, y = row; pixel (col, row) is centred at
// (col + 0.5, row + 0.5)); each centre takes two uniforms, x then y, each the top 53 bits of one
// std::mt19937_64 output (no std::*_distribution, so the same bits on every platform). A pixel
// belongs to the cell of its nearest centre (squared Euclidean distance; a tie goes to the lower
// centre index). Cell ids are the centre indices 0..K-1; a cell may own no pixel. The search runs
// over square buckets of cell_px pixels in rings around the pixel's bucket and stops once the
// nearest centre found is closer than any centre of the next ring can be, so it is exact up to
// the rounding of v / cell_px in the bucket index (a near-tie within about 1e-15 pixels could go
// the other way; the tests compare every pixel with brute force).
//
// Why Poisson and not a jittered grid: on the granite rock cores (docs/calibration.md) a jittered
// grid's regular cells gave a tensile CoV of 37-48 % over six seeds, Poisson cells 17 % (both in a
// throwaway screening program; this code gives 28 % over twelve seeds).
#include <cstdint>
#include <vector>

namespace mixlab::dem::specimen {

struct MineralCells {
  int width = 0, height = 0;       // of the raster, pixels
  std::int32_t count = 0;          // K, the number of centres
  std::vector<std::int32_t> cell;  // row-major, width * height entries: the pixel's cell id
  std::int32_t at(int col, int row) const {
    return cell[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                static_cast<std::size_t>(col)];
  }
};

/// The tessellation above for a width x height raster with cells of mean area cell_px^2 pixels.
/// Throws SpecimenInputError when width or height is < 1, or cell_px is not finite and >= 1.
MineralCells mineral_cells(int width, int height, double cell_px, std::uint64_t seed);

}  // namespace mixlab::dem::specimen
