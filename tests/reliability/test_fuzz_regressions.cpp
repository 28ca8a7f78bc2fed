// Regression tests for what the fuzz targets (fuzz/, scripts/fuzz) found, minimised by hand.
// Each names the target, the finding and where it was handled.
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "mixlab/dem/specimen/errors.h"
#include "mixlab/dem/specimen/image.h"

#include "cli_runner.h"
#include "refusal.h"

using mixlab::test::require_clean_refusal;
using mixlab::test::run_mixlab;
using mixlab::test::ScratchDir;

// fuzz_json, first run: nlohmann::json::parse throws out_of_range.406 (not parse_error) for a
// number beyond the double range. The crashing input was
// `[1, -0.0, 1e3337203685...` (build/fuzz/artifacts/fuzz_json/crash-a086a6d5...); minimised to
// one number. crush --covariance catches json::exception, the base of both, so it stays exit 2.
TEST_CASE("crush --covariance with a number beyond the double range is refused as bad JSON",
          "[cli][reliability][fuzz]") {
  ScratchDir dir;
  dir.write("cov.json", R"({"force_pdf": {"covariance": {"matrix": [[1e400, 0, 0, 0]]}}})");
  const auto r = run_mixlab(
      "crush --force-pdf a=2.03,b=64,c=24,d=49 --strength normal:mean=149,sd=60 --fbar 100 "
      "--covariance cov.json --out out",
      dir.path());
  require_clean_refusal(r, dir.path() / "out", "not JSON");
}

TEST_CASE("crush --covariance with a document of the wrong shape is refused",
          "[cli][reliability]") {
  ScratchDir dir;
  dir.write("cov.json", R"({"force_pdf": {"covariance": {"matrix": [[1, 0], [0, 1]]}}})");
  const auto r = run_mixlab(
      "crush --force-pdf a=2.03,b=64,c=24,d=49 --strength normal:mean=149,sd=60 --fbar 100 "
      "--covariance cov.json --out out",
      dir.path());
  require_clean_refusal(r, dir.path() / "out", "4 x 4");
}

// fuzz_image, first 120 s run (73 s in): a 135-byte input with "DICM" at byte 128 made OpenCV's
// DICOM decoder (GDCM) fail `assert(is.good())` and abort the process: `mixlab specimen --image`
// exited 134 with five lines on stderr. Minimised to 128 zero bytes + "DICM". Fixed in
// dem/src/specimen/image.cpp: only PNG, JPEG, TIFF, BMP and PGM/PPM signatures reach cv::imdecode.
TEST_CASE("an image with a DICOM signature is refused without reaching the DICOM decoder",
          "[dem][reliability][fuzz]") {
  std::vector<unsigned char> bytes(128, 0);
  for (const char c : std::string("DICM")) bytes.push_back(static_cast<unsigned char>(c));
  CHECK_THROWS_AS(mixlab::dem::specimen::decode_grey_image(bytes, "dicom.png"),
                  mixlab::dem::specimen::SpecimenInputError);
}

TEST_CASE("specimen --image on the DICOM-signature input gives one error line and exit 2",
          "[cli][reliability][fuzz]") {
  ScratchDir dir;
  dir.write("slice.png", std::string(128, '\0') + "DICM");
  const auto r = run_mixlab("specimen --image slice.png --pixel-mm 0.5 --out out", dir.path());
  require_clean_refusal(r, dir.path() / "out", "unknown signature");
}

// fuzz_image, second 120 s run (35 s in): a 53-byte BMP whose header claims 65538 x 12804
// pixels at 24 bits made OpenCV allocate 2.5 GB (libFuzzer's -malloc_limit_mb=2048) before it
// found the pixel data missing; below the 2^30-pixel limit and this machine's memory, so the
// memory estimate let it through. Fixed in dem/src/specimen/image.cpp (refuse_if_inconsistent):
// an uncompressed BMP must hold rows x height bytes, a PNG's IDAT at least raw / 1032 (deflate's
// largest ratio). The input verbatim (build/fuzz/artifacts/fuzz_image/oom-ad9ecbbf...):
TEST_CASE("a 53-byte BMP that claims 839 Mpixel is refused before OpenCV allocates the image",
          "[dem][reliability][fuzz]") {
  const std::vector<unsigned char> bytes{
      0x42, 0x4d, 0x37, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x4e, 0x02, 0x00, 0x01, 0x00, 0x04, 0x32, 0x00, 0x00, 0x01, 0x00,
      0x18, 0x00, 0x00, 0x00, 0x00, 0x00, 0x0f, 0x40, 0x00, 0x00, 0x00, 0x00, 0x32, 0x00,
      0x18, 0x00, 0x01, 0x00, 0x18, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00};
  REQUIRE(bytes.size() == 53);
  try {
    (void)mixlab::dem::specimen::decode_grey_image(bytes, "forged.bmp");
    FAIL("decode_grey_image accepted the forged BMP");
  } catch (const mixlab::dem::specimen::SpecimenInputError& e) {
    CHECK_THAT(e.what(), Catch::Matchers::Contains("65538 x 12804") &&
                             Catch::Matchers::Contains("truncated or its header is wrong"));
  }
}

// The same check for PNG: a header claiming 20,000 x 20,000 (4e8 pixels, under every memory
// limit on a large machine) with an 8-byte IDAT cannot be real: 4e8 raw bytes need >= 387,000
// compressed bytes.
TEST_CASE("a PNG whose IDAT is far too small for its header is refused before decoding",
          "[dem][reliability]") {
  const auto be32 = [](std::uint32_t v) {
    return std::string{static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                       static_cast<char>(v >> 8), static_cast<char>(v)};
  };
  const auto crc = [](const std::string& bytes) {  // PNG specification, section 5.5
    std::uint32_t c = 0xFFFFFFFFu;
    for (const char ch : bytes) {
      c ^= static_cast<unsigned char>(ch);
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    return c ^ 0xFFFFFFFFu;
  };
  const auto chunk = [&](const std::string& type, const std::string& data) {
    return be32(static_cast<std::uint32_t>(data.size())) + type + data + be32(crc(type + data));
  };
  const std::string png =
      std::string("\x89PNG\r\n\x1a\n", 8) +
      chunk("IHDR", be32(20000) + be32(20000) + std::string("\x08\0\0\0\0", 5)) +
      chunk("IDAT", std::string("\x78\x9c\x03\x00\x00\x00\x00\x01", 8)) + chunk("IEND", "");
  const std::vector<unsigned char> bytes(png.begin(), png.end());
  CHECK_THROWS_WITH(mixlab::dem::specimen::decode_grey_image(bytes, "forged.png"),
                    Catch::Matchers::Contains("truncated or its header is wrong"));
}
