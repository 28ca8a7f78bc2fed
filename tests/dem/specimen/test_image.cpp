// Specimens from images: decoding, Otsu thresholds, crops, bad input (image.h, encode.h).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "gradation_file.h"
#include "mixlab/dem/specimen/encode.h"
#include "mixlab/dem/specimen/errors.h"
#include "mixlab/dem/specimen/image.h"
#include "mixlab/dem/specimen/synthetic.h"

using namespace mixlab::dem::specimen;

namespace {

// A w x h image whose pixels are `low` or `high` in a random pattern (seeded).
GreyImage two_level_image(int w, int h, int bit_depth, std::uint16_t low, std::uint16_t high,
                          std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  GreyImage image{w, h, bit_depth, {}};
  for (int i = 0; i < w * h; ++i) image.values.push_back((engine() >> 63) ? high : low);
  return image;
}

std::filesystem::path temp_file(const std::string& name, const std::vector<unsigned char>& bytes) {
  const auto path = std::filesystem::temp_directory_path() / ("mixlab-specimen-test-" + name);
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  return path;
}

ImageOptions options_at(double pixel_m, Geometry geometry = Geometry::full) {
  ImageOptions o;
  o.pixel_size_m = pixel_m;
  o.geometry = geometry;
  return o;
}

}  // namespace

TEST_CASE("Otsu on a two-level image separates the two levels exactly", "[dem]") {
  const int bit_depth = GENERATE(8, 16);
  const auto [low, high] = GENERATE(table<int, int>({{0, 255}, {40, 41}, {90, 200}, {7, 130}}));
  const int scale = bit_depth == 16 ? 257 : 1;  // same levels spread over the 16-bit range
  const auto lo = static_cast<std::uint16_t>(low * scale);
  const auto hi = static_cast<std::uint16_t>(high * scale);
  CAPTURE(bit_depth, lo, hi);
  const GreyImage image = two_level_image(40, 30, bit_depth, lo, hi, 5);
  const auto levels = otsu_levels(image.values, bit_depth, 2);
  REQUIRE(levels.size() == 1);
  // Any level in (lo, hi] separates them; the plateau's middle is returned.
  CHECK(levels[0] > lo);
  CHECK(levels[0] <= hi);
  CHECK(levels[0] == (lo + 1 + hi + 1) / 2);
  const ImageSpecimen s = raster_from_image(image, options_at(1e-3));
  for (std::size_t i = 0; i < image.values.size(); ++i) {
    const Phase expected = image.values[i] == hi ? Phase::aggregate : Phase::matrix;
    REQUIRE(s.raster.phases()[i] == expected);
  }
}

TEST_CASE("Otsu's level agrees with OpenCV's THRESH_OTSU on a noisy bimodal image", "[dem]") {
  // Reference: cv::threshold(..., THRESH_OTSU) of OpenCV 4.6 returns t with "value > t" as the
  // upper class, ours is "value >= level": level = t + 1 where the maximum is unique.
  std::mt19937_64 engine(17);
  cv::Mat image(60, 80, CV_8U);
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const double u = static_cast<double>(engine() >> 11) * 0x1.0p-53;
      const double mean = (c < 30) ? 80.0 : 170.0;
      image.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(mean - 40.0 + 80.0 * u);
    }
  }
  cv::Mat out;
  const double t = cv::threshold(image, out, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  std::vector<std::uint16_t> values(image.begin<std::uint8_t>(), image.end<std::uint8_t>());
  const auto levels = otsu_levels(values, 8, 2);
  // The two bands hold grey 40..119 and 130..209, so every level 120..130 splits them equally
  // well: OpenCV takes the first maximum (t = 119, i.e. level 120); we take the plateau's middle,
  // (120 + 130) / 2 = 125.
  CHECK(t + 1 == 120);
  CHECK(levels[0] == 125);
  // Without a gap (overlapping bands) the maximum is unique and both agree.
  for (int r = 0; r < image.rows; ++r) {
    for (int c = 0; c < image.cols; ++c) {
      const double u = static_cast<double>(engine() >> 11) * 0x1.0p-53;
      const double mean = (c < 30) ? 100.0 : 150.0;
      image.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(mean - 40.0 + 80.0 * u);
    }
  }
  const double t2 = cv::threshold(image, out, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
  values.assign(image.begin<std::uint8_t>(), image.end<std::uint8_t>());
  CHECK(otsu_levels(values, 8, 2)[0] == static_cast<int>(t2) + 1);
}

TEST_CASE("Three-class Otsu separates void, matrix and aggregate of a three-level image", "[dem]") {
  std::mt19937_64 engine(3);
  GreyImage image{30, 30, 8, {}};
  const std::uint16_t grey[3] = {20, 100, 210};
  for (int i = 0; i < 900; ++i) image.values.push_back(grey[engine() % 3]);
  ImageOptions o = options_at(1e-3);
  o.threshold.method = Threshold::Method::otsu3;
  const ImageSpecimen s = raster_from_image(image, o);
  REQUIRE(s.levels.size() == 2);
  for (std::size_t i = 0; i < image.values.size(); ++i) {
    const Phase expected = image.values[i] == 20    ? Phase::air_void
                           : image.values[i] == 100 ? Phase::matrix
                                                    : Phase::aggregate;
    REQUIRE(s.raster.phases()[i] == expected);
  }
}

TEST_CASE("Given levels map grey to phases, reversed for dark aggregate", "[dem]") {
  const GreyImage image{4, 1, 8, {10, 60, 120, 250}};
  ImageOptions o = options_at(1e-3);
  o.threshold.method = Threshold::Method::levels;
  o.threshold.levels = {50, 200};
  auto phases = raster_from_image(image, o).raster.phases();
  CHECK(phases ==
        std::vector<Phase>{Phase::air_void, Phase::matrix, Phase::matrix, Phase::aggregate});
  o.aggregate_dark = true;
  phases = raster_from_image(image, o).raster.phases();
  CHECK(phases ==
        std::vector<Phase>{Phase::aggregate, Phase::matrix, Phase::matrix, Phase::air_void});
  o.threshold.levels = {100};
  phases = raster_from_image(image, o).raster.phases();
  CHECK(phases ==
        std::vector<Phase>{Phase::aggregate, Phase::aggregate, Phase::matrix, Phase::matrix});
}

TEST_CASE("A geometry is cropped from the centre of a larger image", "[dem]") {
  // 230 x 220 pixels at 0.5 mm: the 100 mm disk is a 200-pixel box starting at (15, 10).
  const GreyImage image = two_level_image(230, 220, 8, 50, 200, 9);
  const ImageSpecimen s = raster_from_image(image, options_at(0.5e-3, Geometry::disk100));
  CHECK(s.raster.width() == 200);
  CHECK(s.raster.height() == 200);
  CHECK(s.crop_col == 15);
  CHECK(s.crop_row == 10);
  CHECK(s.raster.phase(0, 0) == Phase::outside);      // a corner of the box
  CHECK(s.raster.phase(100, 100) != Phase::outside);  // the centre
  // The pixel at box (100, 100) is image pixel (115, 110).
  const bool bright = image.values[110 * 230 + 115] == 200;
  CHECK((s.raster.phase(100, 100) == Phase::aggregate) == bright);
}

TEST_CASE("A phase image read back with levels 96,192 gives the same phases", "[dem]") {
  std::mt19937_64 engine(4);
  SynthesisOptions so;
  so.geometry = Geometry::disk50;
  const auto synthetic = synthesize_specimen(testing::shipped_gradation("type-d"), so, engine);
  const GreyImage image = decode_grey_image(encode_phase_png(synthetic.raster), "phase.png");
  ImageOptions o = options_at(0.5e-3, Geometry::disk50);
  o.threshold.method = Threshold::Method::levels;
  o.threshold.levels = {96, 192};
  const ImageSpecimen s = raster_from_image(image, o);
  CHECK(s.raster.phases() == synthetic.raster.phases());
  CHECK(s.raster.grains() == synthetic.raster.grains());
}

TEST_CASE("A CT-like slice of a synthetic specimen is segmented back by Otsu", "[dem]") {
  std::mt19937_64 engine(21);
  const auto synthetic = synthesize_specimen(testing::shipped_gradation("superpave-c"), {}, engine);
  const GreyImage ct = ct_like_image(synthetic.raster, 12, engine);
  const ImageSpecimen s = raster_from_image(ct, options_at(0.5e-3, Geometry::disk100));
  REQUIRE(s.raster.phases().size() == synthetic.raster.phases().size());
  // Aggregate (170-210) and matrix (95) means are 75+ grey levels apart, about 7 noise sd, and
  // the 3x3 blur only mixes a pixel with its 8 neighbours: so only pixels with a neighbour of
  // another phase (edge pixels) may flip; none elsewhere.
  const Raster& truth = synthetic.raster;
  std::size_t wrong = 0;
  std::size_t wrong_inside_a_phase = 0;
  for (int row = 0; row < truth.height(); ++row) {
    for (int col = 0; col < truth.width(); ++col) {
      if (s.raster.phase(col, row) == truth.phase(col, row)) continue;
      ++wrong;
      bool edge = false;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int c = std::clamp(col + dc, 0, truth.width() - 1);
          const int r = std::clamp(row + dr, 0, truth.height() - 1);
          edge = edge || truth.phase(c, r) != truth.phase(col, row);
        }
      }
      wrong_inside_a_phase += edge ? 0 : 1;
    }
  }
  CAPTURE(wrong);
  CHECK(wrong_inside_a_phase == 0);
  CHECK(wrong < 314);  // and edge flips stay under 1 % of the 31,428 pixels of the disk
  const double achieved = count_phases(s.raster).aggregate_fraction();
  CHECK(achieved == Approx(synthetic.report.achieved_area_fraction).margin(0.01));
}

TEST_CASE("Colour and 16-bit images are read as grey with their depth", "[dem]") {
  cv::Mat colour(2, 2, CV_8UC3, cv::Scalar(30, 60, 90));  // B, G, R
  std::vector<unsigned char> bytes;
  cv::imencode(".png", colour, bytes);
  const GreyImage grey = decode_grey_image(bytes, "colour.png");
  CHECK(grey.bit_depth == 8);
  // Luminance 0.299 R + 0.587 G + 0.114 B = 26.91 + 35.22 + 3.42 = 65.55 -> 66 (OpenCV rounds).
  CHECK(grey.values == std::vector<std::uint16_t>(4, 66));
  const GreyImage deep{3, 1, 16, {0, 1000, 65535}};
  const GreyImage back = decode_grey_image(encode_grey_png(deep), "deep.png");
  CHECK(back.bit_depth == 16);
  CHECK(back.values == deep.values);
}

TEST_CASE("Unreadable, empty and missing image files are rejected with their name", "[dem]") {
  SECTION("missing") {
    CHECK_THROWS_WITH(read_grey_image("/nonexistent/slice.png"),
                      Catch::Contains("/nonexistent/slice.png") && Catch::Contains("no such"));
  }
  SECTION("empty") {
    const auto path = temp_file("empty.png", {});
    CHECK_THROWS_AS(read_grey_image(path), SpecimenInputError);
    CHECK_THROWS_WITH(read_grey_image(path), Catch::Contains("empty"));
    std::filesystem::remove(path);
  }
  SECTION("not an image") {
    const auto path = temp_file("garbage.png", {'n', 'o', 't', ' ', 'a', 'n', ' ', 'i', 'm'});
    CHECK_THROWS_AS(read_grey_image(path), SpecimenInputError);
    std::filesystem::remove(path);
  }
}

TEST_CASE("An image that is all one phase is rejected", "[dem]") {
  const GreyImage flat{20, 20, 8, std::vector<std::uint16_t>(400, 128)};
  // Otsu: one grey level cannot be split.
  CHECK_THROWS_AS(raster_from_image(flat, options_at(1e-3)), SpecimenInputError);
  // Given level: everything lands on one side.
  ImageOptions o = options_at(1e-3);
  o.threshold.method = Threshold::Method::levels;
  o.threshold.levels = {100};
  CHECK_THROWS_WITH(raster_from_image(flat, o), Catch::Contains("all one phase"));
}

TEST_CASE("A pixel size that is missing or not positive is rejected", "[dem]") {
  const GreyImage image = two_level_image(20, 20, 8, 50, 200, 1);
  const double p = GENERATE(0.0, -0.5e-3, std::nan(""));
  CAPTURE(p);
  CHECK_THROWS_AS(raster_from_image(image, options_at(p)), SpecimenInputError);
}

TEST_CASE("An image smaller than the geometry and bad levels are rejected", "[dem]") {
  const GreyImage image = two_level_image(150, 150, 8, 50, 200, 1);
  CHECK_THROWS_WITH(raster_from_image(image, options_at(0.5e-3, Geometry::disk100)),
                    Catch::Contains("smaller than the disk100"));
  ImageOptions o = options_at(0.5e-3);
  o.threshold.method = Threshold::Method::levels;
  o.threshold.levels = {200, 100};
  CHECK_THROWS_AS(raster_from_image(image, o), SpecimenInputError);
  o.threshold.levels = {300};
  CHECK_THROWS_AS(raster_from_image(image, o), SpecimenInputError);
  o.threshold.levels = {};
  CHECK_THROWS_AS(raster_from_image(image, o), SpecimenInputError);
}

TEST_CASE("A grain-label image keeps two stones that touch in the image as two grains", "[dem]") {
  // 6 x 3 image: matrix (50) everywhere, a bright (200) 4 x 1 bar in the middle row that is two
  // stones side by side, and their labels 3 3 | 8 8 in the label image.
  GreyImage image{6, 3, 8, std::vector<std::uint16_t>(18, 50)};
  GreyImage labels{6, 3, 16, std::vector<std::uint16_t>(18, 0)};
  for (int col = 1; col <= 4; ++col) {
    image.values[static_cast<std::size_t>(6 + col)] = 200;
    labels.values[static_cast<std::size_t>(6 + col)] = col <= 2 ? 3 : 8;
  }
  const ImageOptions o = options_at(1e-3);
  CHECK(raster_from_image(image, o).raster.grain_count() == 1);
  const Raster r = raster_from_image(image, o, &labels).raster;
  CHECK(r.grain_count() == 2);
  CHECK(grain_contacts(r).touching_pairs == 1);
  // Unlabelled aggregate pixels group among themselves.
  labels.values[10] = 0;
  CHECK(raster_from_image(image, o, &labels).raster.grain_count() == 3);
  // A label image of another size is refused.
  const GreyImage small{5, 3, 16, std::vector<std::uint16_t>(15, 0)};
  CHECK_THROWS_AS(raster_from_image(image, o, &small), SpecimenInputError);
}
