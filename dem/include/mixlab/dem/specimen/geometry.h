#pragma once
// Test geometries of the virtual lab (docs/design.md "Virtual lab tests"): the 100 mm IDT disk, the
// 50 mm Brazilian disk, the 50 x 50 mm UCS rectangle, or the full image.
//
// A geometry of size S at pixel size p occupies a square box of n = round(S / p) pixels. A pixel
// belongs to a disk when its centre lies inside the circle of diameter n * p centred on the box;
// the box's other pixels are Phase::outside. The counted area N p^2 then differs from pi D^2 / 4 by
// less than the area of the annulus of half-width p / sqrt(2) around the circle (every pixel the
// circle crosses lies in it), i.e. by less than sqrt(2) * pi * D * p.
#include <string>
#include <string_view>
#include <vector>

namespace mixlab::dem::specimen {

enum class Geometry { disk100, disk50, rect50, full };

/// "disk100", "disk50", "rect50", "full".
std::string_view to_string(Geometry geometry);
/// Inverse of to_string; throws SpecimenInputError listing the valid names.
Geometry parse_geometry(std::string_view text);

/// Nominal size (m): the diameter of a disk, the side of the square; 0 for `full`.
double geometry_size_m(Geometry geometry);

/// Side of the geometry's box in pixels, round(size / pixel_size_m). Throws SpecimenInputError
/// for `full` (it has no size of its own), a pixel size that is not finite and > 0, or a box of
/// fewer than 2 pixels.
int geometry_box_pixels(Geometry geometry, double pixel_size_m);

/// Which pixels of a width x height box lie inside the geometry (row-major). For disks the circle
/// has diameter min(width, height) pixels and is centred on the box; rect50 and full are all
/// inside.
std::vector<bool> geometry_mask(Geometry geometry, int width, int height);

}  // namespace mixlab::dem::specimen
