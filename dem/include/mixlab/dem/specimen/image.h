#pragma once
// Specimens from images: a CT slice or a photograph of a sawn face becomes a phase raster.
//
// Pipeline (seed section 3.3, docs/design.md "Specimens"):
//   1. read the image as grey levels (8- or 16-bit; colour is converted to luminance),
//   2. crop the test geometry's box, centred on the image,
//   3. threshold the pixels inside the geometry into phases,
//   4. label the grains (4-connected aggregate components; see raster.h), or, when a grain-label
//      image is given (the same size as the image: each grain's pixels one value > 0, for example
//      a segmentation that splits touching stones, or the grains.png that `mixlab specimen`
//      writes), the 4-connected runs of one label, so stones that touch in the image stay two
//      grains where the labels separate them. Aggregate pixels labelled 0 form grains among
//      themselves; labels on matrix and void pixels are ignored.
// Grey-level convention: in X-ray CT denser material is brighter, so by default bright = aggregate,
// mid = matrix, dark = air void (`aggregate_dark` flips it for photographs of dark stone).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mixlab/dem/specimen/geometry.h"
#include "mixlab/dem/specimen/raster.h"

namespace mixlab::dem::specimen {

/// A single-channel image, row-major, row 0 at the top. Values are in 0..2^bit_depth - 1.
struct GreyImage {
  int width = 0;
  int height = 0;
  int bit_depth = 8;  // 8 or 16
  std::vector<std::uint16_t> values;
};

/// Reads PNG, TIFF, JPEG, ... through OpenCV. 8- and 16-bit images keep their depth; colour (BGR
/// or BGRA) is converted to grey (OpenCV's luminance weights 0.299 R + 0.587 G + 0.114 B). Throws
/// SpecimenInputError naming the file when it does not exist, is empty (0 bytes), cannot be
/// decoded, has no pixels, or has another depth (32-bit or float images).
GreyImage read_grey_image(const std::filesystem::path& path);

/// The same from an in-memory encoded file (`name` only appears in messages).
GreyImage decode_grey_image(const std::vector<unsigned char>& bytes, const std::string& name);

/// How grey levels become phases. With one level g: value >= g is aggregate, below is matrix.
/// With two levels g1 < g2: value < g1 is air void, g1 <= value < g2 matrix, >= g2 aggregate.
/// (Reversed when aggregate_dark.) `otsu` finds one level (two phases), `otsu3` two levels (three
/// phases) by Otsu's method on the pixels inside the geometry.
struct Threshold {
  enum class Method { otsu, otsu3, levels };
  Method method = Method::otsu;
  std::vector<int> levels;  // Method::levels: one or two levels, ascending, in the image's units
};

/// Otsu (1979): the levels that maximise the between-class variance of the histogram of `values`
/// (one level for classes = 2, two for classes = 3). A returned level t means "value >= t is the
/// upper class". Where the maximum is a plateau (e.g. an image with two grey levels a < b: every t
/// in (a, b] separates them) the middle of the plateau is returned, rounded up. 16-bit values are
/// binned into 256 bins for classes = 3. Throws SpecimenInputError if classes is not 2 or 3 or
/// the values have fewer distinct levels than classes.
std::vector<int> otsu_levels(const std::vector<std::uint16_t>& values, int bit_depth, int classes);

struct ImageOptions {
  double pixel_size_m = 0.0;  // required, > 0
  Geometry geometry = Geometry::full;
  Threshold threshold;
  bool aggregate_dark = false;
};

struct ImageSpecimen {
  Raster raster;
  std::vector<int> levels;  // the levels used (given or found by Otsu), ascending
  int crop_col = 0;         // the raster's top-left pixel in the image
  int crop_row = 0;
  int bit_depth = 8;
};

/// Steps 2-4 above. Throws SpecimenInputError when the pixel size is not finite and > 0, the image
/// is smaller than the geometry, given levels are not 1 or 2 ascending values inside the image's
/// range, or the thresholded specimen has no aggregate or no matrix pixel ("all one phase").
/// With `grain_labels` (may be null), step 4 uses its labels; SpecimenInputError when its size is
/// not the image's.
ImageSpecimen raster_from_image(const GreyImage& image, const ImageOptions& options,
                                const GreyImage* grain_labels = nullptr);

}  // namespace mixlab::dem::specimen
