// Hostile images for `specimen --image`: truncated, empty, corrupt and huge files are
// refused with one error line and exit code 2 before anything is written; 16-bit and colour
// images are legitimate and must give a specimen.
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cli_runner.h"
#include "refusal.h"

using mixlab::test::data_file;
using mixlab::test::require_clean_refusal;
using mixlab::test::run_mixlab;
using mixlab::test::ScratchDir;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The shipped CT-like slice (data/images/README.md): 8-bit grey, 100 mm disk at 0.5 mm/pixel.
const std::filesystem::path kSlice = data_file("images/ct-like-cmhb-c-seed7-0.5mm.png");

std::string bytes_of(const std::vector<unsigned char>& v) {
  return {v.begin(), v.end()};
}

// CRC-32 as the PNG specification (ISO/IEC 15948, section 5.5) defines it.
std::uint32_t png_crc(const std::string& bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char ch : bytes) {
    c ^= static_cast<unsigned char>(ch);
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

std::string be32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

std::string chunk(const std::string& type, const std::string& data) {
  return be32(static_cast<std::uint32_t>(data.size())) + type + data + be32(png_crc(type + data));
}

// A structurally valid PNG header for a width x height 8-bit grey image whose IDAT holds only a
// few bytes: what a hostile or mislabelled file looks like to a decoder that trusts the header.
std::string png_claiming(std::uint32_t width, std::uint32_t height) {
  const std::string ihdr = be32(width) + be32(height) + std::string("\x08\x00\x00\x00\x00", 5);
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) +
         chunk("IDAT", std::string("\x78\x9c\x03\x00\x00\x00\x00\x01", 8)) + chunk("IEND", "");
}

}  // namespace

TEST_CASE("specimen refuses a truncated PNG with one error line that says truncated",
          "[cli][reliability]") {
  ScratchDir dir;
  const std::string full = slurp(kSlice);
  REQUIRE(full.size() > 4000);
  dir.write("slice.png", full.substr(0, 2000));  // cut inside the first IDAT chunk
  const auto r = run_mixlab("specimen --image slice.png --pixel-mm 0.5 --out out", dir.path());
  require_clean_refusal(r, dir.path() / "out", "truncated");
}

TEST_CASE("specimen refuses a PNG with a corrupted byte (CRC mismatch) with one error line",
          "[cli][reliability]") {
  ScratchDir dir;
  std::string bytes = slurp(kSlice);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5A);
  dir.write("slice.png", bytes);
  const auto r = run_mixlab("specimen --image slice.png --pixel-mm 0.5 --out out", dir.path());
  require_clean_refusal(r, dir.path() / "out", "CRC");
}

// Chunks and CRCs intact, the compressed pixel data not: the pre-check passes and the decoder
// fails. libpng's default handler (which OpenCV installs) used to print "libpng error: ..." on
// stderr before mixlab's own line; the codec module now decodes PNG with its own handlers.
TEST_CASE("specimen refuses a PNG whose compressed data is corrupt with one error line",
          "[cli][reliability]") {
  ScratchDir dir;
  const std::string ihdr = be32(64) + be32(64) + std::string("\x08\x00\x00\x00\x00", 5);
  // A zlib header (78 9c) followed by a deflate block of the reserved type 11: invalid (RFC 1951).
  const std::string idat = std::string("\x78\x9c\xff\xff\xff\xff\xff\xff", 8);
  dir.write("bad.png", std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) +
                           chunk("IDAT", idat) + chunk("IEND", ""));
  const auto r = run_mixlab("specimen --image bad.png --pixel-mm 0.5 --out out", dir.path());
  require_clean_refusal(r, dir.path() / "out", "cannot be decoded");
  CHECK_THAT(r.err, !Catch::Matchers::Contains("libpng error"));
}

TEST_CASE("specimen refuses a PNG with less pixel data than its header declares with one line",
          "[cli][reliability]") {
  ScratchDir dir;
  dir.write("short.png", png_claiming(64, 64));  // a valid but empty zlib stream in IDAT
  const auto r = run_mixlab("specimen --image short.png --pixel-mm 0.5 --out out", dir.path());
  require_clean_refusal(r, dir.path() / "out", "cannot be decoded");
  CHECK_THAT(r.err, !Catch::Matchers::Contains("libpng error"));
}

TEST_CASE("specimen refuses a zero-byte image file", "[cli][reliability]") {
  ScratchDir dir;
  dir.write("empty.png", "");
  const auto r = run_mixlab("specimen --image empty.png --pixel-mm 0.5 --out out", dir.path());
  require_clean_refusal(r, dir.path() / "out", "empty (0 bytes)");
}

TEST_CASE("specimen refuses a file that is not an image", "[cli][reliability]") {
  ScratchDir dir;
  dir.write("notes.png", "sieve_mm,percent_passing\n19,100\n");
  const auto r = run_mixlab("specimen --image notes.png --pixel-mm 0.5 --out out", dir.path());
  require_clean_refusal(r, dir.path() / "out", "not a PNG, TIFF, JPEG, BMP or PGM/PPM file");
}

TEST_CASE("specimen refuses a 40,000 x 40,000 image before decoding, with the memory estimate",
          "[cli][reliability]") {
  ScratchDir dir;
  dir.write("huge.png", png_claiming(40000, 40000));
  const auto r = run_mixlab("specimen --image huge.png --pixel-mm 0.5 --out out", dir.path());
  // The estimate: 1.6e9 pixels x 12 bytes (decoded 1, GreyImage 2, crop and inside copies 2 + 2,
  // phase 1, grain label 4) = 1.92e10 bytes = 17.9 GiB (dem/src/specimen/image.cpp).
  require_clean_refusal(r, dir.path() / "out", "40000 x 40000 pixels");
  CHECK_THAT(r.err, Catch::Matchers::Contains("about 17.88") &&
                        Catch::Matchers::Contains("refused before decoding"));
}

TEST_CASE("specimen reads a 16-bit grey PNG and keeps its depth", "[cli][reliability]") {
  ScratchDir dir;
  const cv::Mat grey = cv::imread(kSlice.string(), cv::IMREAD_UNCHANGED);
  REQUIRE(grey.type() == CV_8UC1);
  cv::Mat wide;
  grey.convertTo(wide, CV_16U, 257.0);  // 0..255 -> 0..65535: the same picture at 16 bits
  std::vector<unsigned char> png;
  REQUIRE(cv::imencode(".png", wide, png));
  dir.write("slice16.png", bytes_of(png));
  const auto r =
      run_mixlab("specimen --image slice16.png --pixel-mm 0.5 --out out --json", dir.path());
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  const auto doc = nlohmann::json::parse(r.out);
  CHECK(doc["source"]["bit_depth"] == 16);
  CHECK(doc["grains"]["count"].get<int>() > 0);
}

TEST_CASE("specimen reads a colour PNG as grey and finds the same phases as the grey original",
          "[cli][reliability]") {
  ScratchDir dir;
  const cv::Mat grey = cv::imread(kSlice.string(), cv::IMREAD_UNCHANGED);
  REQUIRE(grey.type() == CV_8UC1);
  cv::Mat colour;
  const std::array<cv::Mat, 3> planes{grey, grey, grey};  // B = G = R: luminance is the grey
  cv::merge(planes.data(), planes.size(), colour);
  std::vector<unsigned char> png;
  REQUIRE(cv::imencode(".png", colour, png));
  dir.write("colour.png", bytes_of(png));
  const auto a =
      run_mixlab("specimen --image colour.png --pixel-mm 0.5 --out a --json", dir.path());
  const auto b = run_mixlab(
      "specimen --image '" + kSlice.string() + "' --pixel-mm 0.5 --out b --json", dir.path());
  INFO("stderr: " << a.err);
  REQUIRE(a.exit_code == 0);
  REQUIRE(b.exit_code == 0);
  // 0.299 + 0.587 + 0.114 = 1: equal channels convert back to the same grey, so the phase counts
  // of the colour and the grey file agree exactly.
  CHECK(nlohmann::json::parse(a.out)["counts_px"] == nlohmann::json::parse(b.out)["counts_px"]);
}
