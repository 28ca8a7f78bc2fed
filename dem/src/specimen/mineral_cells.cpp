#include "mixlab/dem/specimen/mineral_cells.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "message.h"
#include "mixlab/dem/specimen/errors.h"

namespace mixlab::dem::specimen {

MineralCells mineral_cells(int width, int height, double cell_px, std::uint64_t seed) {
  if (width < 1 || height < 1)
    throw SpecimenInputError("mineral_cells: width x height is " + std::to_string(width) + " x " +
                             std::to_string(height) + ", but both must be >= 1");
  if (!(std::isfinite(cell_px) && cell_px >= 1.0))
    throw SpecimenInputError(detail::message("mineral_cells: cell_px is ", cell_px,
                                             " pixels, but must be finite and >= 1"));
  MineralCells out;
  out.width = width, out.height = height;
  const double area = static_cast<double>(width) * static_cast<double>(height);
  out.count = static_cast<std::int32_t>(std::max(1.0, std::round(area / (cell_px * cell_px))));
  std::mt19937_64 engine(seed);
  const auto uniform = [&engine] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };
  std::vector<double> cx(static_cast<std::size_t>(out.count)), cy(cx.size());
  for (std::size_t k = 0; k < cx.size(); ++k) {
    cx[k] = uniform() * width;
    cy[k] = uniform() * height;
  }
  // Buckets of cell_px x cell_px pixels, each listing its centres in increasing index.
  const int bw = static_cast<int>(std::ceil(width / cell_px));
  const int bh = static_cast<int>(std::ceil(height / cell_px));
  const auto bucket_of = [cell_px](double v, int n) {
    return std::min(n - 1, static_cast<int>(v / cell_px));
  };
  std::vector<std::vector<std::int32_t>> bucket(static_cast<std::size_t>(bw) *
                                                static_cast<std::size_t>(bh));
  for (std::int32_t k = 0; k < out.count; ++k)
    bucket[static_cast<std::size_t>(bucket_of(cy[k], bh)) * static_cast<std::size_t>(bw) +
           static_cast<std::size_t>(bucket_of(cx[k], bw))]
        .push_back(k);
  out.cell.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  const int max_ring = std::max(bw, bh);
  for (int row = 0; row < height; ++row)
    for (int col = 0; col < width; ++col) {
      const double px = col + 0.5, py = row + 0.5;
      const int bx0 = bucket_of(px, bw), by0 = bucket_of(py, bh);
      double best = std::numeric_limits<double>::infinity();
      std::int32_t best_k = 0;
      for (int ring = 0; ring <= max_ring; ++ring) {
        for (int by = by0 - ring; by <= by0 + ring; ++by) {
          if (by < 0 || by >= bh) continue;
          const bool edge_row = by == by0 - ring || by == by0 + ring;
          for (int bx = bx0 - ring; bx <= bx0 + ring;
               bx += (edge_row || ring == 0) ? 1 : 2 * ring) {
            if (bx < 0 || bx >= bw) continue;
            for (const std::int32_t k :
                 bucket[static_cast<std::size_t>(by) * static_cast<std::size_t>(bw) +
                        static_cast<std::size_t>(bx)]) {
              const double dx = px - cx[static_cast<std::size_t>(k)];
              const double dy = py - cy[static_cast<std::size_t>(k)];
              const double d2 = dx * dx + dy * dy;
              if (d2 < best || (d2 == best && k < best_k)) best = d2, best_k = k;
            }
          }
        }
        // Every centre of ring + 1 or beyond is at least ring * cell_px away along x or y.
        const double reach = ring * cell_px;
        if (best <= reach * reach) break;
      }
      out.cell[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
               static_cast<std::size_t>(col)] = best_k;
    }
  return out;
}

}  // namespace mixlab::dem::specimen
