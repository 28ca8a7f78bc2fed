// libFuzzer target: mixlab::dem::specimen::decode_grey_image (image.h; OpenCV imdecode behind it)
// on arbitrary bytes, then raster_from_image on what decodes (Otsu, full geometry, 0.5 mm pixels).
// Oracle: only SpecimenInputError may escape the decoder; raster_from_image may also throw
// SpecimenError (a valid image with more grains than 16-bit labels hold, e.g. a checkerboard: a
// failed computation, exit 1, by errors.h). A crash, another exception type, a sanitizer report
// or an allocation above libFuzzer's -rss_limit_mb / -malloc_limit_mb is a finding. Note that
// OpenCV and libpng/libjpeg are Debian builds without coverage instrumentation: the fuzzer steers
// by the coverage of our code only, so it explores the codecs less deeply than a fully
// instrumented build would.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "mixlab/dem/specimen/errors.h"
#include "mixlab/dem/specimen/image.h"

namespace sp = mixlab::dem::specimen;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<unsigned char> bytes(data, data + size);
  sp::GreyImage image;
  try {
    image = sp::decode_grey_image(bytes, "fuzz-input");
  } catch (const sp::SpecimenInputError&) {
    return 0;
  }
  // The contract of GreyImage: width x height values within the bit depth.
  if (image.width <= 0 || image.height <= 0 ||
      image.values.size() !=
          static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) ||
      (image.bit_depth != 8 && image.bit_depth != 16))
    std::abort();
  if (image.values.size() > (1u << 20)) return 0;  // keep iterations fast; the decode was the test
  sp::ImageOptions options;
  options.pixel_size_m = 0.5e-3;
  try {
    (void)sp::raster_from_image(image, options);
  } catch (const sp::SpecimenInputError&) {
  } catch (const sp::SpecimenError&) {
  }
  return 0;
}
