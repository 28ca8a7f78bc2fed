#pragma once
// The phase raster: what a specimen is before it becomes disks. A width x height grid of square
// pixels of side `pixel_size_m` (m), row 0 at the top (image order), each pixel one Phase. The
// aggregate pixels are grouped into grains, the 4-connected components of the aggregate phase
// (up, down, left, right; two aggregate pixels touching only at a corner are two grains). This is
// the rule of the seed (section 3.3: the FORTRAN code "checks in all four directions") and matches
// the disk lattice: on a square lattice of disks of diameter = pixel size, only 4-neighbours touch.
//
// Grain ids are 1..grain_count, numbered in raster order of each grain's first pixel (scan rows
// top to bottom, each row left to right); non-aggregate pixels have grain id 0.
//
// Touching grains: a raster may also be given grain labels (the synthetic generator's placement
// order, or a labelled image). Then a grain is a 4-connected set of aggregate pixels with one
// label, so two stones that share a pixel edge stay two grains (a stone-on-stone contact, which
// specimen_model leaves unbonded). Without labels every aggregate pixel has the same label, which
// is the rule above.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mixlab::dem::specimen {

/// What a pixel is. `outside` pixels lie outside the test geometry (for example the corners of the
/// bounding square of a disk specimen); like `air_void` pixels they make no disk, but they are not
/// part of the specimen's area.
enum class Phase : std::uint8_t { outside, air_void, matrix, aggregate };

/// "outside", "void", "matrix", "aggregate".
std::string_view to_string(Phase phase);

class Raster {
 public:
  /// Takes `phases` (row-major, width * height entries) and labels the grains. Throws
  /// SpecimenInputError if width or height is not positive, pixel_size_m is not finite and > 0,
  /// or phases.size() != width * height.
  Raster(int width, int height, double pixel_size_m, std::vector<Phase> phases);
  /// The same with grain labels (width * height entries): > 0 on every aggregate pixel, 0 on every
  /// other pixel, else SpecimenInputError. Each 4-connected run of one label is one grain.
  Raster(int width, int height, double pixel_size_m, std::vector<Phase> phases,
         const std::vector<std::int32_t>& labels);

  int width() const { return width_; }
  int height() const { return height_; }
  double pixel_size_m() const { return pixel_size_m_; }
  double pixel_area_m2() const { return pixel_size_m_ * pixel_size_m_; }

  Phase phase(int col, int row) const { return phases_[index(col, row)]; }
  /// 0 unless the pixel is aggregate.
  std::int32_t grain(int col, int row) const { return grains_[index(col, row)]; }
  int grain_count() const { return grain_count_; }

  const std::vector<Phase>& phases() const { return phases_; }
  const std::vector<std::int32_t>& grains() const { return grains_; }

 private:
  std::size_t index(int col, int row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(col);
  }

  int width_;
  int height_;
  double pixel_size_m_;
  std::vector<Phase> phases_;
  std::vector<std::int32_t> grains_;
  int grain_count_ = 0;
};

/// The 4-connected runs of equal nonzero label in a width x height row-major label grid, numbered
/// 1..count by first pixel in raster order (0 where the label is 0). Raster's grains are this of
/// its labels; the synthetic generator counts its pores with it.
std::vector<std::int32_t> label_components(int width, int height,
                                           const std::vector<std::int32_t>& labels, int* count);

/// Pixel counts per phase. `inside` = all pixels that are not `outside` (the specimen's area).
struct PhaseCounts {
  std::size_t outside = 0;
  std::size_t air_void = 0;
  std::size_t matrix = 0;
  std::size_t aggregate = 0;
  std::size_t inside() const { return air_void + matrix + aggregate; }
  /// aggregate / inside (0 for an empty specimen).
  double aggregate_fraction() const;
  /// air_void / inside.
  double void_fraction() const;
};

PhaseCounts count_phases(const Raster& raster);

/// One grain's size. area = pixels * pixel area (m^2); equivalent diameter = sqrt(4 A / pi) (m),
/// the diameter of the circle with the grain's area (the usual 2D size of a section).
struct GrainSize {
  std::int32_t grain = 0;
  std::size_t pixels = 0;
  double area_m2 = 0.0;
  double equivalent_diameter_m = 0.0;
};

/// Sizes of grains 1..grain_count, in id order.
std::vector<GrainSize> grain_sizes(const Raster& raster);

/// Stone-on-stone contacts: pixel edges shared by two different grains. touching_pairs counts
/// the pairs of grains with at least one shared edge; contact_length_m = contact_edges x pixel
/// size (the contact's trace in the section); contacts[g - 1] = how many grains grain g touches.
struct GrainContacts {
  std::size_t touching_pairs = 0;
  std::size_t contact_edges = 0;
  double contact_length_m = 0.0;
  std::vector<int> contacts;
  /// Mean number of grains touched per grain among the grains with contacts.size() entries whose
  /// flag in `counted` is set (e.g. the coarse grains); 0 when none is counted.
  double mean_contacts(const std::vector<bool>& counted) const;
};
GrainContacts grain_contacts(const Raster& raster);

/// A disk of the DEM specimen. Coordinates in m, x to the right, y UP (the image's row 0 is the
/// top), origin at the centre of the raster (the centre of the test geometry). radius_m = pixel
/// size / 2, so neighbouring disks of the square lattice touch without overlap.
struct DiskSeed {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;
  Phase phase = Phase::matrix;  // aggregate or matrix
  std::int32_t grain = 0;       // 0 for matrix disks
};

/// One disk per aggregate or matrix pixel, in raster order; void and outside pixels make none.
std::vector<DiskSeed> disk_seeds(const Raster& raster);

}  // namespace mixlab::dem::specimen
