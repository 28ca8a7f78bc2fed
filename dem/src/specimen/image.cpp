#include "mixlab/dem/specimen/image.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <optional>

#include <opencv2/imgcodecs.hpp>  // IMREAD_* flags only; decoding goes through codec.h
#include <opencv2/imgproc.hpp>

#include "codec.h"
#include "message.h"
#include "mixlab/dem/specimen/errors.h"

namespace mixlab::dem::specimen {

using detail::message;

namespace {

// ---- Checks before decoding (hostile images) -------------------------------------------
// cv::imdecode allocates the full pixel buffer from the header's dimensions before it reads any
// pixel, and libpng prints "libpng error: ..." on stderr for a truncated or corrupt file. So the
// encoded bytes are inspected first: the header's dimensions give the memory the pipeline will
// need (refused with the estimate when it cannot fit), and a PNG's chunk structure and CRCs are
// verified so that truncation and corruption become one SpecimenInputError, not a codec message.

struct HeaderInfo {
  const char* format;
  std::uint64_t width;
  std::uint64_t height;
  int channels;          // as OpenCV will decode it (palette PNG -> 3)
  int bytes_per_sample;  // 1 or 2
  // The fewest encoded bytes that can hold width x height pixels, and the encoded bytes the file
  // has; 0 and 0 when the format does not bound it (JPEG).
  double min_encoded_bytes = 0.0;
  double encoded_bytes = 0.0;
};

std::uint32_t read_be32(const std::vector<unsigned char>& b, std::size_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) |
         (std::uint32_t{b[at + 2]} << 8) | std::uint32_t{b[at + 3]};
}
std::uint32_t read_be16(const std::vector<unsigned char>& b, std::size_t at) {
  return (std::uint32_t{b[at]} << 8) | std::uint32_t{b[at + 1]};
}
std::uint32_t read_le32(const std::vector<unsigned char>& b, std::size_t at) {
  return std::uint32_t{b[at]} | (std::uint32_t{b[at + 1]} << 8) | (std::uint32_t{b[at + 2]} << 16) |
         (std::uint32_t{b[at + 3]} << 24);
}

// CRC-32 of ISO 3309 / ITU-T V.42, as the PNG specification (section 5.5) defines it.
std::uint32_t crc32(const unsigned char* data, std::size_t size) {
  static constexpr std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// PNG (ISO/IEC 15948): signature, then chunks of length (4, big-endian), type (4), data, CRC (4);
// IHDR first, IEND last. Every chunk must lie inside the file and carry its CRC.
HeaderInfo check_png(const std::vector<unsigned char>& b, const std::string& name) {
  const auto fail = [&](const std::string& what) {
    throw SpecimenInputError(message("image ", name, ": ", what));
  };
  if (b.size() < 8 + 12 + 13)
    fail(message("PNG of ", b.size(), " bytes is truncated (no complete IHDR)"));
  std::optional<HeaderInfo> info;
  std::size_t at = 8;
  bool idat = false;
  double idat_bytes = 0.0;
  double raw_bytes = 0.0;  // filtered scanlines: height x (1 + ceil(width x bits per pixel / 8))
  while (true) {
    if (at + 12 > b.size()) {
      fail(message("PNG is truncated: it ends at byte ", b.size(),
                   " without its IEND chunk (an incomplete download or copy?)"));
    }
    const std::uint64_t length = read_be32(b, at);
    const std::string type(reinterpret_cast<const char*>(&b[at + 4]), 4);
    if (length > b.size() - at - 12) {
      fail(message("PNG is truncated: chunk '", type, "' at byte ", at, " declares ", length,
                   " data bytes, but the file has ", b.size() - at - 12, " after its header"));
    }
    const std::size_t data = at + 8;
    const std::uint32_t stored = read_be32(b, data + static_cast<std::size_t>(length));
    if (crc32(&b[at + 4], static_cast<std::size_t>(length) + 4) != stored) {
      fail(message("PNG is corrupt: chunk '", type, "' at byte ", at, " fails its CRC check"));
    }
    if (!info) {
      if (type != "IHDR" || length != 13) fail("PNG does not start with an IHDR chunk");
      const unsigned bit_depth = b[data + 8];
      const unsigned colour = b[data + 9];
      int channels = 0;
      switch (colour) {
        case 0:
          channels = 1;
          break;  // grey
        case 2:
          channels = 3;
          break;  // RGB
        case 3:
          channels = 3;
          break;  // palette, expanded to BGR by OpenCV
        case 4:
          channels = 2;
          break;  // grey + alpha
        case 6:
          channels = 4;
          break;  // RGBA
        default:
          fail(message("PNG colour type ", colour, " is not defined by the PNG standard"));
      }
      info = HeaderInfo{"PNG", read_be32(b, data), read_be32(b, data + 4), channels,
                        bit_depth == 16 ? 2 : 1};
      const int samples = colour == 3 ? 1 : (colour == 4 ? 2 : channels);  // palette: one index
      raw_bytes = static_cast<double>(info->height) *
                  (1.0 + std::ceil(static_cast<double>(info->width) * bit_depth * samples / 8.0));
    }
    if (type == "IDAT") {
      idat = true;
      idat_bytes += static_cast<double>(length);
    }
    at = data + static_cast<std::size_t>(length) + 4;
    if (type == "IEND") break;
  }
  if (!idat) fail("PNG has no image data (IDAT chunk)");
  // Deflate expands at most 1032:1 (RFC 1951: a 258-byte match costs at least 2 bits), so the
  // pixel data of the header's size needs at least raw / 1032 compressed bytes.
  info->min_encoded_bytes = raw_bytes / 1032.0;
  info->encoded_bytes = idat_bytes;
  return *info;
}

// The formats mixlab hands to OpenCV, recognised by their signature: PNG, JPEG, TIFF, BMP and
// binary or ASCII PGM/PPM. Anything else is refused before cv::imdecode sees it, because
// OpenCV's other decoders are not safe on hostile bytes: fuzzing found that 128 bytes and "DICM"
// make the DICOM decoder (GDCM) fail an assert() and abort the process, and the GDAL decoder
// writes the bytes to a temporary file and prints several lines on stderr.
const char* supported_format(const std::vector<unsigned char>& b) {
  const auto starts = [&](std::initializer_list<unsigned char> sig) {
    return b.size() >= sig.size() && std::equal(sig.begin(), sig.end(), b.begin());
  };
  if (starts({0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'})) return "PNG";
  if (starts({0xFF, 0xD8, 0xFF})) return "JPEG";
  if (starts({'I', 'I', 0x2A, 0x00}) || starts({'M', 'M', 0x00, 0x2A})) return "TIFF";
  if (starts({'B', 'M'})) return "BMP";
  if (b.size() >= 3 && b[0] == 'P' && (b[1] == '2' || b[1] == '3' || b[1] == '5' || b[1] == '6') &&
      (b[2] == ' ' || b[2] == '\t' || b[2] == '\n' || b[2] == '\r'))
    return "PNM";
  return nullptr;
}

// The dimensions of the formats whose header is simple to read; nullopt for others, which are
// left to OpenCV's own size limit.
std::optional<HeaderInfo> peek_header(const std::vector<unsigned char>& b,
                                      const std::string& name) {
  static constexpr std::array<unsigned char, 8> png_signature{0x89, 'P',  'N',  'G',
                                                              '\r', '\n', 0x1A, '\n'};
  if (b.size() >= 8 && std::equal(png_signature.begin(), png_signature.end(), b.begin())) {
    return check_png(b, name);
  }
  if (b.size() >= 30 && b[0] == 'B' && b[1] == 'M') {  // BMP: BITMAPINFOHEADER or later
    const auto w = static_cast<std::int32_t>(read_le32(b, 18));
    const auto h = static_cast<std::int32_t>(read_le32(b, 22));
    const unsigned bits = std::uint32_t{b[28]} | (std::uint32_t{b[29]} << 8);  // little-endian
    HeaderInfo info{"BMP", static_cast<std::uint64_t>(w < 0 ? -std::int64_t{w} : w),
                    static_cast<std::uint64_t>(h < 0 ? -std::int64_t{h} : h),
                    bits == 32 ? 4 : (bits <= 8 ? 1 : 3), 1};
    // Uncompressed (BI_RGB = 0, BI_BITFIELDS = 3): rows of ceil(width x bits / 32) 4-byte words
    // from the pixel-data offset at byte 10.
    const std::uint32_t compression = b.size() >= 34 ? read_le32(b, 30) : 0;
    if (compression == 0 || compression == 3) {
      const double row = 4.0 * std::ceil(static_cast<double>(info.width) * bits / 32.0);
      info.min_encoded_bytes = row * static_cast<double>(info.height);
      const double offset = read_le32(b, 10);
      info.encoded_bytes = std::max(0.0, static_cast<double>(b.size()) - offset);
    }
    return info;
  }
  if (b.size() >= 4 && b[0] == 0xFF && b[1] == 0xD8) {  // JPEG: the first SOFn segment
    std::size_t at = 2;
    while (at + 4 <= b.size() && b[at] == 0xFF) {
      const unsigned marker = b[at + 1];
      const std::size_t length = read_be16(b, at + 2);
      const bool sof =
          marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
      if (sof && at + 10 <= b.size()) {
        return HeaderInfo{"JPEG", read_be16(b, at + 7), read_be16(b, at + 5),
                          b[at + 9] >= 3 ? 3 : 1, b[at + 4] > 8 ? 2 : 1};
      }
      if (marker == 0xD9 || marker == 0xDA) break;  // end of image / start of scan
      at += 2 + length;
    }
  }
  return std::nullopt;
}

// Bytes the image-to-raster pipeline holds per pixel at its peak: OpenCV's decoded buffer
// (channels x sample size), its grey conversion (colour only), GreyImage::values (uint16), and in
// raster_from_image the cropped copy and inside values (uint16 each), the phase (1 byte) and the
// grain label (int32) of the Raster. An under-estimate of the whole run, which adds disks.
std::uint64_t pipeline_bytes_per_pixel(const HeaderInfo& h) {
  const auto sample = static_cast<std::uint64_t>(h.bytes_per_sample);
  const std::uint64_t decoded = static_cast<std::uint64_t>(h.channels) * sample;
  const std::uint64_t grey = h.channels > 1 ? sample : 0;
  return decoded + grey + 2 + 2 + 2 + 1 + 4;
}

// A file far smaller than its header's dimensions allow is truncated or forged; OpenCV would
// allocate the full image for it before finding out (fuzzing: a 53-byte BMP claiming
// 65538 x 12804 pixels made it allocate 2.5 GB).
void refuse_if_inconsistent(const HeaderInfo& h, const std::string& name) {
  if (h.encoded_bytes < h.min_encoded_bytes) {
    throw SpecimenInputError(
        message("image ", name, ": ", h.format, " header says ", h.width, " x ", h.height,
                " pixels, which need at least ", h.min_encoded_bytes,
                " bytes of pixel data, but the file "
                "has ",
                h.encoded_bytes, "; the file is truncated or its header is wrong"));
  }
}

// OpenCV's default CV_IO_MAX_IMAGE_PIXELS (imgcodecs/src/loadsave.cpp): it refuses more anyway.
constexpr std::uint64_t kOpenCvMaxPixels = std::uint64_t{1} << 30;

std::uint64_t physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGESIZE);
  if (pages <= 0 || page <= 0) return 0;  // unknown: only the pixel limit applies
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

void refuse_if_too_large(const HeaderInfo& h, const std::string& name) {
  if (h.width == 0 || h.height == 0) {
    throw SpecimenInputError(message("image ", name, ": ", h.format, " header says ", h.width,
                                     " x ", h.height, " pixels; the image has no pixels"));
  }
  const std::uint64_t pixels = h.width * h.height;  // both < 2^32: no overflow
  const double gib = static_cast<double>(pixels) *
                     static_cast<double>(pipeline_bytes_per_pixel(h)) / (1024.0 * 1024.0 * 1024.0);
  const std::uint64_t memory = physical_memory_bytes();
  const bool too_many = pixels > kOpenCvMaxPixels;
  const bool too_big =
      memory > 0 && static_cast<double>(pixels) * static_cast<double>(pipeline_bytes_per_pixel(h)) >
                        static_cast<double>(memory);
  if (too_many || too_big) {
    throw SpecimenInputError(message(
        "image ", name, ": ", h.format, " header says ", h.width, " x ", h.height, " pixels (",
        static_cast<double>(pixels) / 1e6, " Mpixel); decoding and thresholding it needs about ",
        gib, " GiB, ",
        too_many ? message("above the decoder's limit of ", kOpenCvMaxPixels / 1048576, " Mpixel")
                 : message("more than this machine's ",
                           static_cast<double>(memory) / (1024.0 * 1024.0 * 1024.0), " GiB"),
        "; refused before decoding (crop or downsample the image)"));
  }
}

}  // namespace

GreyImage decode_grey_image(const std::vector<unsigned char>& bytes, const std::string& name) {
  if (bytes.empty()) {
    throw SpecimenInputError(message("image ", name, ": the file is empty (0 bytes)"));
  }
  if (!supported_format(bytes)) {
    throw SpecimenInputError(message("image ", name,
                                     ": not a PNG, TIFF, JPEG, BMP or PGM/PPM file (unknown "
                                     "signature); save the slice in one of these formats"));
  }
  if (const auto header = peek_header(bytes, name)) {
    refuse_if_too_large(*header, name);  // first: a huge image is refused with its estimate
    refuse_if_inconsistent(*header, name);
  }
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw SpecimenInputError(message("image ", name, ": the file has ", bytes.size(),
                                     " bytes, more than the decoder takes (2 GiB)"));
  }
  const cv::Mat decoded =
      detail::decode_image(bytes, cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR, name);
  if (decoded.empty()) {
    throw SpecimenInputError(
        message("image ", name, ": cannot be decoded as an image (PNG, TIFF, JPEG, BMP, ...)"));
  }
  const int depth = decoded.depth();
  if (depth != CV_8U && depth != CV_16U) {
    throw SpecimenInputError(message("image ", name,
                                     ": pixel depth is not 8- or 16-bit unsigned "
                                     "(OpenCV depth code ",
                                     depth, "); convert it to 8 or 16 bit"));
  }
  cv::Mat grey;
  switch (decoded.channels()) {
    case 1:
      grey = decoded;
      break;
    case 3:
      cv::cvtColor(decoded, grey, cv::COLOR_BGR2GRAY);
      break;
    case 4:
      cv::cvtColor(decoded, grey, cv::COLOR_BGRA2GRAY);
      break;
    default:
      throw SpecimenInputError(message("image ", name, ": has ", decoded.channels(),
                                       " channels, but 1 (grey), 3 (colour) or 4 are supported"));
  }
  GreyImage image;
  image.width = grey.cols;
  image.height = grey.rows;
  image.bit_depth = depth == CV_8U ? 8 : 16;
  if (image.width <= 0 || image.height <= 0) {
    throw SpecimenInputError(message("image ", name, ": has no pixels"));
  }
  image.values.resize(static_cast<std::size_t>(image.width) *
                      static_cast<std::size_t>(image.height));
  for (int row = 0; row < grey.rows; ++row) {
    auto out = image.values.begin() + static_cast<std::ptrdiff_t>(row) * image.width;
    if (depth == CV_8U) {
      const auto* line = grey.ptr<std::uint8_t>(row);
      std::copy(line, line + grey.cols, out);
    } else {
      const auto* line = grey.ptr<std::uint16_t>(row);
      std::copy(line, line + grey.cols, out);
    }
  }
  return image;
}

GreyImage read_grey_image(const std::filesystem::path& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw SpecimenInputError(message("image ", path.string(), ": no such file"));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SpecimenInputError(message("image ", path.string(), ": cannot be opened"));
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
  return decode_grey_image(bytes, path.string());
}

namespace {

// Middle of the run of equal maxima starting at `first`, rounded up: the level least sensitive to
// where exactly the histogram's gap lies.
template <class Score>
int plateau_middle(int first, int last_allowed, Score score) {
  const double best = score(first);
  int last = first;
  while (last + 1 <= last_allowed && score(last + 1) == best) ++last;
  return (first + last + 1) / 2;
}

}  // namespace

std::vector<int> otsu_levels(const std::vector<std::uint16_t>& values, int bit_depth, int classes) {
  if (classes != 2 && classes != 3) {
    throw SpecimenInputError(message("otsu_levels: classes is ", classes, ", but must be 2 or 3"));
  }
  if (bit_depth != 8 && bit_depth != 16) {
    throw SpecimenInputError(
        message("otsu_levels: bit_depth is ", bit_depth, ", but must be 8 or 16"));
  }
  // Bins: exact grey levels, except 16-bit three-class (O(bins^2) search) on 256 bins of 256.
  const int shift = (bit_depth == 16 && classes == 3) ? 8 : 0;
  const int bins = (bit_depth == 8 ? 256 : 65536) >> shift;
  std::vector<double> count(static_cast<std::size_t>(bins) + 1, 0.0);   // prefix: w(<b)
  std::vector<double> moment(static_cast<std::size_t>(bins) + 1, 0.0);  // prefix: sum b h(<b)
  {
    std::vector<double> h(static_cast<std::size_t>(bins), 0.0);
    for (const std::uint16_t v : values) {
      const int b = v >> shift;
      if (b >= bins) {
        throw SpecimenInputError(
            message("otsu_levels: value ", v, " exceeds the ", bit_depth, "-bit range"));
      }
      h[static_cast<std::size_t>(b)] += 1.0;
    }
    int distinct = 0;
    for (std::size_t b = 0; b < h.size(); ++b) {
      distinct += h[b] > 0.0 ? 1 : 0;
      count[b + 1] = count[b] + h[b];
      moment[b + 1] = moment[b] + static_cast<double>(b) * h[b];
    }
    if (distinct < classes) {
      throw SpecimenInputError(message("otsu_levels: the pixels have ", distinct,
                                       " distinct grey level(s), but ", classes,
                                       " classes need at least ", classes));
    }
  }
  // Between-class variance up to constants: sum over classes of m_k^2 / w_k, for the classes
  // [0, t1), [t1, t2), [t2, bins). Empty classes are not allowed.
  const auto term = [&](int lo, int hi) {
    const double w = count[static_cast<std::size_t>(hi)] - count[static_cast<std::size_t>(lo)];
    const double m = moment[static_cast<std::size_t>(hi)] - moment[static_cast<std::size_t>(lo)];
    return w > 0.0 ? m * m / w : -1e300;
  };
  if (classes == 2) {
    const auto score = [&](int t) { return term(0, t) + term(t, bins); };
    int best_t = 1;
    double best = score(1);
    for (int t = 2; t < bins; ++t) {
      const double s = score(t);
      if (s > best) {
        best = s;
        best_t = t;
      }
    }
    return {plateau_middle(best_t, bins - 1, score) << shift};
  }
  int best1 = 1;
  int best2 = 2;
  double best = -1e300;
  for (int t1 = 1; t1 < bins - 1; ++t1) {
    const double low = term(0, t1);
    if (low < 0.0) continue;
    for (int t2 = t1 + 1; t2 < bins; ++t2) {
      const double s = low + term(t1, t2) + term(t2, bins);
      if (s > best) {
        best = s;
        best1 = t1;
        best2 = t2;
      }
    }
  }
  const int t2 = plateau_middle(
      best2, bins - 1, [&](int t) { return term(0, best1) + term(best1, t) + term(t, bins); });
  const int t1 = plateau_middle(best1, t2 - 1,
                                [&](int t) { return term(0, t) + term(t, t2) + term(t2, bins); });
  return {t1 << shift, t2 << shift};
}

namespace {

Phase classify(int value, const std::vector<int>& levels, bool aggregate_dark) {
  int c = 0;
  for (const int level : levels) c += value >= level ? 1 : 0;
  if (levels.size() == 1) {
    const bool upper = c == 1;
    return upper != aggregate_dark ? Phase::aggregate : Phase::matrix;
  }
  if (c == 1) return Phase::matrix;
  const bool upper = c == 2;
  return upper != aggregate_dark ? Phase::aggregate : Phase::air_void;
}

std::vector<int> checked_levels(const std::vector<int>& levels, int bit_depth) {
  const int max_value = (1 << bit_depth) - 1;
  if (levels.empty() || levels.size() > 2) {
    throw SpecimenInputError(message("raster_from_image: threshold has ", levels.size(),
                                     " levels, but 1 (aggregate/matrix) or 2 (void/matrix/"
                                     "aggregate) are expected"));
  }
  for (std::size_t i = 0; i < levels.size(); ++i) {
    if (levels[i] < 1 || levels[i] > max_value) {
      throw SpecimenInputError(message("raster_from_image: threshold level ", levels[i],
                                       " is outside 1..", max_value, " of a ", bit_depth,
                                       "-bit image"));
    }
    if (i > 0 && levels[i] <= levels[i - 1]) {
      throw SpecimenInputError(message("raster_from_image: threshold levels ", levels[0], ",",
                                       levels[1], " must be ascending"));
    }
  }
  return levels;
}

}  // namespace

ImageSpecimen raster_from_image(const GreyImage& image, const ImageOptions& options,
                                const GreyImage* grain_labels) {
  if (grain_labels && (grain_labels->width != image.width || grain_labels->height != image.height))
    throw SpecimenInputError(message(
        "raster_from_image: the grain-label image is ", grain_labels->width, " x ",
        grain_labels->height, " pixels, but the image is ", image.width, " x ", image.height));
  const double p = options.pixel_size_m;
  if (!std::isfinite(p) || p <= 0.0) {
    throw SpecimenInputError(
        message("raster_from_image: pixel size is ", p * 1e3, " mm, but must be finite and > 0"));
  }
  if (image.width <= 0 || image.height <= 0 ||
      image.values.size() !=
          static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height)) {
    throw SpecimenInputError(message("raster_from_image: image is ", image.width, " x ",
                                     image.height, " with ", image.values.size(),
                                     " values; it is empty or inconsistent"));
  }
  if (image.bit_depth != 8 && image.bit_depth != 16) {
    throw SpecimenInputError(
        message("raster_from_image: bit depth is ", image.bit_depth, ", but must be 8 or 16"));
  }
  int box_w = image.width;
  int box_h = image.height;
  if (options.geometry != Geometry::full) {
    const int n = geometry_box_pixels(options.geometry, p);
    if (n > image.width || n > image.height) {
      throw SpecimenInputError(message(
          "raster_from_image: the image is ", image.width, " x ", image.height,
          " pixels = ", image.width * p * 1e3, " x ", image.height * p * 1e3, " mm at ", p * 1e3,
          " mm per pixel, smaller than the ", to_string(options.geometry), " geometry (", n,
          " pixels across); check --pixel-mm or choose a smaller geometry"));
    }
    box_w = n;
    box_h = n;
  }
  const int crop_col = (image.width - box_w) / 2;
  const int crop_row = (image.height - box_h) / 2;
  const std::vector<bool> inside = geometry_mask(options.geometry, box_w, box_h);
  std::vector<std::uint16_t> box_values(inside.size());
  std::vector<std::uint16_t> inside_values;
  for (int row = 0; row < box_h; ++row) {
    for (int col = 0; col < box_w; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(box_w) +
                            static_cast<std::size_t>(col);
      box_values[i] = image.values[static_cast<std::size_t>(row + crop_row) *
                                       static_cast<std::size_t>(image.width) +
                                   static_cast<std::size_t>(col + crop_col)];
      if (inside[i]) inside_values.push_back(box_values[i]);
    }
  }
  std::vector<int> levels;
  switch (options.threshold.method) {
    case Threshold::Method::otsu:
      levels = otsu_levels(inside_values, image.bit_depth, 2);
      break;
    case Threshold::Method::otsu3:
      levels = otsu_levels(inside_values, image.bit_depth, 3);
      break;
    case Threshold::Method::levels:
      levels = checked_levels(options.threshold.levels, image.bit_depth);
      break;
  }
  std::vector<Phase> phases(inside.size(), Phase::outside);
  std::size_t aggregate = 0;
  std::size_t matrix = 0;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    if (!inside[i]) continue;
    phases[i] = classify(box_values[i], levels, options.aggregate_dark);
    aggregate += phases[i] == Phase::aggregate ? 1 : 0;
    matrix += phases[i] == Phase::matrix ? 1 : 0;
  }
  if (aggregate == 0 || matrix == 0) {
    std::string levels_text;
    for (const int level : levels) {
      if (!levels_text.empty()) levels_text += ',';
      levels_text += std::to_string(level);
    }
    throw SpecimenInputError(message(
        "raster_from_image: after thresholding at ", levels_text, " the ", inside_values.size(),
        " pixels inside the geometry have ", aggregate, " aggregate and ", matrix,
        " matrix pixels; a specimen needs both (the image is all one phase, or the levels "
        "are wrong)"));
  }
  if (!grain_labels)
    return ImageSpecimen{Raster(box_w, box_h, p, std::move(phases)), std::move(levels), crop_col,
                         crop_row, image.bit_depth};
  // Labels of the cropped box; unlabelled aggregate pixels share one label past the 16-bit range.
  constexpr std::int32_t kUnlabelled = 1 << 16;
  std::vector<std::int32_t> labels(phases.size(), 0);
  for (int row = 0; row < box_h; ++row) {
    for (int col = 0; col < box_w; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(box_w) +
                            static_cast<std::size_t>(col);
      if (phases[i] != Phase::aggregate) continue;
      const std::uint16_t v = grain_labels->values[static_cast<std::size_t>(row + crop_row) *
                                                       static_cast<std::size_t>(image.width) +
                                                   static_cast<std::size_t>(col + crop_col)];
      labels[i] = v > 0 ? static_cast<std::int32_t>(v) : kUnlabelled;
    }
  }
  return ImageSpecimen{Raster(box_w, box_h, p, std::move(phases), labels), std::move(levels),
                       crop_col, crop_row, image.bit_depth};
}

}  // namespace mixlab::dem::specimen
