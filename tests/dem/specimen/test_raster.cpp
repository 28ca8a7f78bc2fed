// Phase rasters, grains, disk seeds and geometries (raster.h, geometry.h).
#include <cmath>
#include <numbers>
#include <vector>

#include <catch2/catch.hpp>

#include "mixlab/dem/specimen/errors.h"
#include "mixlab/dem/specimen/geometry.h"
#include "mixlab/dem/specimen/raster.h"

using namespace mixlab::dem::specimen;

namespace {

constexpr Phase A = Phase::aggregate;
constexpr Phase M = Phase::matrix;
constexpr Phase V = Phase::air_void;
constexpr Phase O = Phase::outside;

}  // namespace

TEST_CASE("Two aggregate pixels touching only at a corner are two grains", "[dem]") {
  const Raster r(3, 3, 1e-3, {A, M, M, M, A, M, M, M, M});
  CHECK(r.grain_count() == 2);
  CHECK(r.grain(0, 0) != r.grain(1, 1));
}

TEST_CASE("Aggregate pixels joined through edges form one grain whatever its shape", "[dem]") {
  // An L and a U shape: one grain each, separated by matrix.
  const Raster r(5, 4, 1e-3, {A, M, A, M, A, A, M, A, M, A, A, A, M, M, A, M, M, M, A, A});
  CHECK(r.grain_count() == 3);
  CHECK(r.grain(0, 0) == r.grain(1, 2));
  CHECK(r.grain(4, 0) == r.grain(3, 3));
  CHECK(r.grain(2, 0) == r.grain(2, 1));
  CHECK(r.grain(2, 0) != r.grain(0, 0));
}

TEST_CASE("Grain ids follow the raster order of each grain's first pixel", "[dem]") {
  const Raster r(4, 3, 1e-3, {M, M, M, A, A, M, M, A, M, M, A, M});
  CHECK(r.grain(3, 0) == 1);
  CHECK(r.grain(3, 1) == 1);
  CHECK(r.grain(0, 1) == 2);
  CHECK(r.grain(2, 2) == 3);
  CHECK(r.grain(1, 0) == 0);  // matrix has no grain
}

TEST_CASE("Phase counts and the aggregate fraction leave outside pixels out", "[dem]") {
  const Raster r(3, 2, 1e-3, {O, A, V, M, A, O});
  const PhaseCounts c = count_phases(r);
  CHECK(c.outside == 2);
  CHECK(c.inside() == 4);
  CHECK(c.aggregate_fraction() == 0.5);  // 2 of the 4 inside pixels
  CHECK(c.void_fraction() == 0.25);
}

TEST_CASE("A grain's equivalent diameter is that of the circle of its area", "[dem]") {
  const double p = 0.5e-3;
  const Raster r(3, 2, p, {A, A, M, A, A, M});
  const auto sizes = grain_sizes(r);
  REQUIRE(sizes.size() == 1);
  CHECK(sizes[0].pixels == 4);
  CHECK(sizes[0].area_m2 == Approx(4 * p * p).epsilon(1e-15));
  // d = sqrt(4 A / pi) with A = 4 p^2.
  CHECK(sizes[0].equivalent_diameter_m ==
        Approx(std::sqrt(16.0 * p * p / std::numbers::pi)).epsilon(1e-15));
}

TEST_CASE("Disk seeds sit on a centred square lattice with y up and skip void pixels", "[dem]") {
  const double p = 2e-3;
  const Raster r(2, 2, p, {A, V, M, O});
  const auto seeds = disk_seeds(r);
  REQUIRE(seeds.size() == 2);
  // Top-left pixel: centre at (-p/2, +p/2) from the raster centre.
  CHECK(seeds[0].x_m == Approx(-0.5 * p));
  CHECK(seeds[0].y_m == Approx(0.5 * p));
  CHECK(seeds[0].phase == Phase::aggregate);
  CHECK(seeds[0].grain == 1);
  CHECK(seeds[1].x_m == Approx(-0.5 * p));
  CHECK(seeds[1].y_m == Approx(-0.5 * p));
  CHECK(seeds[1].phase == Phase::matrix);
  CHECK(seeds[1].grain == 0);
  // Diameter = pixel size: lattice neighbours touch without overlap.
  CHECK(seeds[0].radius_m == 0.5 * p);
  CHECK(std::abs(seeds[0].y_m - seeds[1].y_m) == Approx(2.0 * seeds[0].radius_m));
}

TEST_CASE("A raster rejects a pixel size that is not positive and a wrong pixel count", "[dem]") {
  CHECK_THROWS_AS(Raster(1, 1, 0.0, {M}), SpecimenInputError);
  CHECK_THROWS_AS(Raster(1, 1, -1e-3, {M}), SpecimenInputError);
  CHECK_THROWS_AS(Raster(1, 1, std::nan(""), {M}), SpecimenInputError);
  CHECK_THROWS_AS(Raster(2, 2, 1e-3, {M, M, M}), SpecimenInputError);
  CHECK_THROWS_AS(Raster(0, 2, 1e-3, {}), SpecimenInputError);
}

TEST_CASE("A disk crop keeps pi D^2 / 4 within the area of the pixels its edge crosses", "[dem]") {
  const Geometry g = GENERATE(Geometry::disk100, Geometry::disk50);
  const double p = GENERATE(0.25e-3, 0.5e-3, 1e-3, 2e-3, 0.3e-3);
  CAPTURE(to_string(g), p);
  const int n = geometry_box_pixels(g, p);
  const auto mask = geometry_mask(g, n, n);
  std::size_t inside = 0;
  for (const bool b : mask) inside += b ? 1 : 0;
  const double d = n * p;  // the disk drawn: n pixels across (= D when p divides D)
  const double area = static_cast<double>(inside) * p * p;
  const double exact = std::numbers::pi * d * d / 4.0;
  // Pixels counted in error are crossed by the circle, so they lie in the annulus of half-width
  // p / sqrt(2) (half a pixel diagonal) around it, whose area is 2 pi (D/2) sqrt(2) p.
  const double bound = std::sqrt(2.0) * std::numbers::pi * d * p;
  CAPTURE(inside, area, exact, bound);
  CHECK(std::abs(area - exact) < bound);
  // That bound is loose (2.8 % at D/p = 200). The lattice-point error of a circle of radius
  // r = D / (2p) pixels grows like sqrt(r) in practice (Gauss circle problem; Hardy's conjectured
  // order r^(1/2+e), Huxley's proven r^(131/208)); for these radii it is 6-25 pixel areas.
  // 4 sqrt(r) pixel areas allows for that and still fails for a radius off by half a pixel
  // (an error of pi r pixel areas, 78 at r = 25).
  const double r = 0.5 * n;
  CHECK(std::abs(area - exact) < 4.0 * std::sqrt(r) * p * p);
  // And the box is D itself when the pixel size divides D.
  if (std::abs(std::round(geometry_size_m(g) / p) - geometry_size_m(g) / p) < 1e-9) {
    CHECK(d == Approx(geometry_size_m(g)).epsilon(1e-12));
  }
}

TEST_CASE("Geometry names parse back to their enum and unknown names are rejected", "[dem]") {
  for (const Geometry g : {Geometry::disk100, Geometry::disk50, Geometry::rect50, Geometry::full}) {
    CHECK(parse_geometry(to_string(g)) == g);
  }
  CHECK_THROWS_AS(parse_geometry("disk150"), SpecimenInputError);
  CHECK_THROWS_AS(geometry_box_pixels(Geometry::full, 1e-3), SpecimenInputError);
  CHECK_THROWS_AS(geometry_box_pixels(Geometry::disk100, 0.0), SpecimenInputError);
}

TEST_CASE("Grain labels keep two stones that share an edge as two grains", "[dem]") {
  // Row 0: A A B; row 1: . A B. Without labels the five aggregate pixels are one grain.
  const Phase a = Phase::aggregate, m = Phase::matrix;
  const std::vector<Phase> phases{a, a, a, m, a, a};
  const Raster merged(3, 2, 1e-3, phases);
  CHECK(merged.grain_count() == 1);
  const Raster labelled(3, 2, 1e-3, phases, {7, 7, 9, 0, 7, 9});
  CHECK(labelled.grain_count() == 2);
  CHECK(labelled.grain(0, 0) == 1);  // renumbered by first pixel, not the label's value
  CHECK(labelled.grain(2, 0) == 2);
  CHECK(labelled.grain(1, 1) == 1);
  const GrainContacts c = grain_contacts(labelled);
  CHECK(c.touching_pairs == 1);
  CHECK(c.contact_edges == 2);  // (1,0)-(2,0) and (1,1)-(2,1)
  CHECK(c.contact_length_m == Approx(2e-3));
  CHECK(c.contacts == std::vector<int>{1, 1});
  CHECK(grain_contacts(merged).touching_pairs == 0);
}

TEST_CASE("A label split into two edge-disconnected parts makes two grains", "[dem]") {
  const Phase a = Phase::aggregate, m = Phase::matrix;
  const Raster r(3, 1, 1e-3, {a, m, a}, {4, 0, 4});
  CHECK(r.grain_count() == 2);
  CHECK(grain_contacts(r).touching_pairs == 0);
}

TEST_CASE("Grain labels must be positive on aggregate and zero elsewhere", "[dem]") {
  const Phase a = Phase::aggregate, m = Phase::matrix;
  CHECK_THROWS_AS(Raster(2, 1, 1e-3, {a, m}, {0, 0}), SpecimenInputError);
  CHECK_THROWS_AS(Raster(2, 1, 1e-3, {a, m}, {1, 1}), SpecimenInputError);
  CHECK_THROWS_AS(Raster(2, 1, 1e-3, {a, m}, {1}), SpecimenInputError);
}
