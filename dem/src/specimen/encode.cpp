#include "mixlab/dem/specimen/encode.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "codec.h"
#include "message.h"
#include "mixlab/dem/specimen/errors.h"

namespace mixlab::dem::specimen {

using detail::message;

namespace {

std::vector<unsigned char> encode_png(const cv::Mat& image) {
  return detail::encode_image(".png", image);
}

std::uint8_t phase_grey(Phase phase) {
  switch (phase) {
    case Phase::aggregate:
      return 255;
    case Phase::matrix:
      return 128;
    case Phase::air_void:
      return 64;
    case Phase::outside:
      return 0;
  }
  return 0;
}

// A colour per grain id: hue steps by the golden ratio so neighbouring ids differ, saturation and
// value from a second hash stay away from grey. Returned as B, G, R.
cv::Vec3b grain_colour(std::int32_t id) {
  const double h = std::fmod(static_cast<double>(id) * 0.6180339887498949, 1.0) * 6.0;
  const auto mix = static_cast<std::uint32_t>(id) * 2654435761u;
  const double s = 0.55 + 0.40 * static_cast<double>((mix >> 8) & 0xff) / 255.0;
  const double v = 0.70 + 0.30 * static_cast<double>((mix >> 16) & 0xff) / 255.0;
  const int sector = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double pv = v * (1 - s), qv = v * (1 - s * f), tv = v * (1 - s * (1 - f));
  double r = v, g = tv, b = pv;
  switch (sector) {
    case 0:
      r = v;
      g = tv;
      b = pv;
      break;
    case 1:
      r = qv;
      g = v;
      b = pv;
      break;
    case 2:
      r = pv;
      g = v;
      b = tv;
      break;
    case 3:
      r = pv;
      g = qv;
      b = v;
      break;
    case 4:
      r = tv;
      g = pv;
      b = v;
      break;
    default:
      r = v;
      g = pv;
      b = qv;
      break;
  }
  const auto byte = [](double x) { return static_cast<std::uint8_t>(std::lround(255.0 * x)); };
  return {byte(b), byte(g), byte(r)};
}

double uniform01(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

// Standard normal by Box-Muller on our own uniforms (std::normal_distribution is
// implementation-defined).
double standard_normal(std::mt19937_64& engine) {
  const double u1 = 1.0 - uniform01(engine);  // (0, 1]
  const double u2 = uniform01(engine);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace

std::vector<unsigned char> encode_phase_png(const Raster& raster) {
  cv::Mat image(raster.height(), raster.width(), CV_8U);
  for (int row = 0; row < raster.height(); ++row) {
    for (int col = 0; col < raster.width(); ++col) {
      image.at<std::uint8_t>(row, col) = phase_grey(raster.phase(col, row));
    }
  }
  return encode_png(image);
}

std::vector<unsigned char> encode_grain_label_png(const Raster& raster) {
  if (raster.grain_count() > 65535) {
    throw SpecimenError(message("encode_grain_label_png: ", raster.grain_count(),
                                " grains do not fit a 16-bit label image (at most 65535)"));
  }
  cv::Mat image(raster.height(), raster.width(), CV_16U);
  for (int row = 0; row < raster.height(); ++row) {
    for (int col = 0; col < raster.width(); ++col) {
      image.at<std::uint16_t>(row, col) = static_cast<std::uint16_t>(raster.grain(col, row));
    }
  }
  return encode_png(image);
}

std::vector<unsigned char> encode_grain_picture_png(const Raster& raster, int scale) {
  if (scale < 1 || scale > 16) {
    throw SpecimenInputError(
        message("encode_grain_picture_png: scale is ", scale, ", but must be in 1..16"));
  }
  cv::Mat image(raster.height() * scale, raster.width() * scale, CV_8UC3);
  for (int row = 0; row < raster.height(); ++row) {
    for (int col = 0; col < raster.width(); ++col) {
      cv::Vec3b colour{255, 255, 255};
      const Phase phase = raster.phase(col, row);
      if (phase == Phase::matrix) colour = {150, 150, 150};
      if (phase == Phase::aggregate) colour = grain_colour(raster.grain(col, row));
      image(cv::Rect(col * scale, row * scale, scale, scale)).setTo(colour);
    }
  }
  // Stone-on-stone contacts: the pixel edges shared by two grains, in black, a third of a pixel
  // wide (at least one image pixel) on each side of the edge.
  const int half = std::max(1, scale / 3);
  const cv::Vec3b black{0, 0, 0};
  for (int row = 0; row < raster.height(); ++row) {
    for (int col = 0; col < raster.width(); ++col) {
      const std::int32_t g = raster.grain(col, row);
      if (g == 0) continue;
      if (col + 1 < raster.width() && raster.grain(col + 1, row) != 0 &&
          raster.grain(col + 1, row) != g)
        image(cv::Rect((col + 1) * scale - half, row * scale, 2 * half, scale)).setTo(black);
      if (row + 1 < raster.height() && raster.grain(col, row + 1) != 0 &&
          raster.grain(col, row + 1) != g)
        image(cv::Rect(col * scale, (row + 1) * scale - half, scale, 2 * half)).setTo(black);
    }
  }
  return encode_png(image);
}

std::vector<unsigned char> encode_grey_png(const GreyImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.values.size() !=
          static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) ||
      (image.bit_depth != 8 && image.bit_depth != 16)) {
    throw SpecimenInputError(message("encode_grey_png: image is ", image.width, " x ", image.height,
                                     " at ", image.bit_depth, " bit with ", image.values.size(),
                                     " values; it is empty or inconsistent"));
  }
  cv::Mat mat(image.height, image.width, image.bit_depth == 8 ? CV_8U : CV_16U);
  for (int row = 0; row < image.height; ++row) {
    for (int col = 0; col < image.width; ++col) {
      const std::uint16_t v =
          image.values[static_cast<std::size_t>(row) * static_cast<std::size_t>(image.width) +
                       static_cast<std::size_t>(col)];
      if (image.bit_depth == 8) {
        mat.at<std::uint8_t>(row, col) = static_cast<std::uint8_t>(std::min<int>(v, 255));
      } else {
        mat.at<std::uint16_t>(row, col) = v;
      }
    }
  }
  return encode_png(mat);
}

GreyImage ct_like_image(const Raster& raster, int margin_px, std::mt19937_64& engine) {
  if (margin_px < 0 || margin_px > 10000) {
    throw SpecimenInputError(
        message("ct_like_image: margin_px is ", margin_px, ", but must be in 0..10000"));
  }
  // Per-grain brightness offsets, uniform in [-20, 20] grey levels.
  std::vector<double> offset(static_cast<std::size_t>(raster.grain_count()) + 1, 0.0);
  for (auto& o : offset) o = -20.0 + 40.0 * uniform01(engine);
  const int w = raster.width() + 2 * margin_px;
  const int h = raster.height() + 2 * margin_px;
  cv::Mat grey(h, w, CV_64F, cv::Scalar(25.0));
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const int c = col - margin_px;
      const int r = row - margin_px;
      double mean = 25.0;
      if (c >= 0 && c < raster.width() && r >= 0 && r < raster.height()) {
        const Phase phase = raster.phase(c, r);
        if (phase == Phase::matrix) mean = 95.0;
        if (phase == Phase::aggregate) {
          mean = 190.0 + offset[static_cast<std::size_t>(raster.grain(c, r))];
        }
      }
      grey.at<double>(row, col) = mean + 10.0 * standard_normal(engine);
    }
  }
  cv::Mat blurred;
  cv::GaussianBlur(grey, blurred, cv::Size(3, 3), 0.8, 0.8, cv::BORDER_REPLICATE);
  GreyImage image;
  image.width = w;
  image.height = h;
  image.bit_depth = 8;
  image.values.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const double v = std::clamp(std::round(blurred.at<double>(row, col)), 0.0, 255.0);
      image.values[static_cast<std::size_t>(row) * static_cast<std::size_t>(w) +
                   static_cast<std::size_t>(col)] = static_cast<std::uint16_t>(v);
    }
  }
  return image;
}

}  // namespace mixlab::dem::specimen
