#include "mixlab/dem/specimen/geometry.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "message.h"
#include "mixlab/dem/specimen/errors.h"

namespace mixlab::dem::specimen {

std::string_view to_string(Geometry geometry) {
  switch (geometry) {
    case Geometry::disk100:
      return "disk100";
    case Geometry::disk50:
      return "disk50";
    case Geometry::rect50:
      return "rect50";
    case Geometry::full:
      return "full";
  }
  return "unknown";
}

Geometry parse_geometry(std::string_view text) {
  for (const Geometry g : {Geometry::disk100, Geometry::disk50, Geometry::rect50, Geometry::full}) {
    if (text == to_string(g)) return g;
  }
  throw SpecimenInputError("parse_geometry: geometry is '" + std::string(text) +
                           "', but must be one of disk100, disk50, rect50, full");
}

double geometry_size_m(Geometry geometry) {
  switch (geometry) {
    case Geometry::disk100:
      return 100e-3;
    case Geometry::disk50:
      return 50e-3;
    case Geometry::rect50:
      return 50e-3;
    case Geometry::full:
      return 0.0;
  }
  return 0.0;
}

int geometry_box_pixels(Geometry geometry, double pixel_size_m) {
  if (geometry == Geometry::full) {
    throw SpecimenInputError("geometry_box_pixels: geometry is full, which has no size of its own");
  }
  if (!std::isfinite(pixel_size_m) || pixel_size_m <= 0.0) {
    throw SpecimenInputError(detail::message("geometry_box_pixels: pixel_size_m is ", pixel_size_m,
                                             " m, but must be finite and > 0"));
  }
  const double n = std::round(geometry_size_m(geometry) / pixel_size_m);
  if (n < 2.0 || n > 1e5) {
    throw SpecimenInputError(detail::message("geometry_box_pixels: pixel size ", pixel_size_m * 1e3,
                                             " mm gives ", n, " pixels across ",
                                             to_string(geometry), ", but 2..100000 are needed"));
  }
  return static_cast<int>(n);
}

std::vector<bool> geometry_mask(Geometry geometry, int width, int height) {
  const std::size_t count =
      static_cast<std::size_t>(std::max(width, 0)) * static_cast<std::size_t>(std::max(height, 0));
  if (geometry != Geometry::disk100 && geometry != Geometry::disk50) {
    return std::vector<bool>(count, true);
  }
  std::vector<bool> mask(count, false);
  // Pixel centres at (col + 0.5, row + 0.5); the circle is centred on the box.
  const double radius = 0.5 * std::min(width, height);
  const double cx = 0.5 * width;
  const double cy = 0.5 * height;
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const double dx = col + 0.5 - cx;
      const double dy = row + 0.5 - cy;
      mask[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(col)] = dx * dx + dy * dy <= radius * radius;
    }
  }
  return mask;
}

}  // namespace mixlab::dem::specimen
