// Config parsing of `mixlab verify` (config.h): every bad input is one ConfigError naming the
// source, line and key.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "mixlab/workflows/config.h"

using mixlab::workflows::ConfigError;
using mixlab::workflows::parse_verify_config;

namespace {
const std::string kData = std::string(MIXLAB_SOURCE_DIR) + "/data";
const std::string kGood = R"([specimen]
gradation = "gradations/superpave-c.csv"
pixel_mm = 2.0
[materials]
file = "materials/presets/mixture-hard_limestone.toml"
[strength]
mean_N = 149.0
sd_N = 60.0
min_N = 0.0
max_N = 349.0
)";

std::string message_of(const std::string& text) {
  try {
    parse_verify_config(text, "test.toml", kData);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("a config with units in its key names is converted to SI once", "[workflows]") {
  const auto c = parse_verify_config(kGood, "test.toml", kData);
  CHECK(c.specimen.pixel_m == Approx(2e-3).epsilon(1e-15));
  CHECK(c.thickness_m == Approx(0.05).epsilon(1e-15));  // default 50 mm
  CHECK(c.strength.mean_n == 149.0);
  CHECK(*c.strength.max_n == 349.0);
}

TEST_CASE("the embedded default config parses against the shipped data folder", "[workflows]") {
  // Seed table 5.5 (hard limestone Superpave-C) and table 5.4 (its mean crushing load, 171 N).
  const auto c = parse_verify_config(mixlab::workflows::default_config_text(), "embedded", kData);
  CHECK(c.strength.mean_n == 149.0);
  CHECK(c.strength.sd_n == 60.0);
  CHECK(*c.strength.particle_load_n == 171.0);
  // The design specimen of data/gradations/volumetrics.csv (Superpave-C) and its preset.
  CHECK(c.specimen.void_fraction == 0.04);
  CHECK(c.specimen.touch_probability == 0.5);
  CHECK(c.materials.filename() == "mixture-hard_limestone-Superpave-C-shares.toml");
}

TEST_CASE("data/examples/verify/default.toml is the embedded default with paths from its folder",
          "[workflows]") {
  namespace fs = std::filesystem;
  const auto embedded =
      parse_verify_config(mixlab::workflows::default_config_text(), "embedded", kData);
  const auto file = mixlab::workflows::load_verify_config(kData + "/examples/verify/default.toml");
  CHECK(fs::canonical(file.specimen.gradation) == fs::canonical(embedded.specimen.gradation));
  CHECK(fs::canonical(file.materials) == fs::canonical(embedded.materials));
  CHECK(file.specimen.seed == embedded.specimen.seed);
  CHECK(file.specimen.void_fraction == embedded.specimen.void_fraction);
  CHECK(file.specimen.touch_probability == embedded.specimen.touch_probability);
  CHECK(file.strength.mean_n == embedded.strength.mean_n);
  CHECK(file.strength.particle_load_n == embedded.strength.particle_load_n);
  CHECK(file.loading.velocity_m_s == embedded.loading.velocity_m_s);
  CHECK(file.loading.max_steps == embedded.loading.max_steps);
}

TEST_CASE("particle_load_N must be a load above zero", "[workflows]") {
  const std::string m = message_of(kGood + "particle_load_N = 0.0\n");
  CAPTURE(m);
  CHECK(m.find("particle_load_N") != std::string::npos);
}

TEST_CASE("an unknown key is an error naming its line and the accepted keys", "[workflows]") {
  const std::string m = message_of(kGood + "[loading]\nspeed_mm_s = 3\n");
  CAPTURE(m);
  CHECK(m.find("test.toml:12:") != std::string::npos);
  CHECK(m.find("speed_mm_s") != std::string::npos);
  CHECK(m.find("velocity_mm_s") != std::string::npos);
}

TEST_CASE("a number without its unit in the key name is rejected", "[workflows]") {
  std::string text = kGood;
  text.replace(text.find("pixel_mm"), 8, "pixel");
  const std::string m = message_of(text);
  CAPTURE(m);
  CHECK(m.find("[specimen] pixel:") != std::string::npos);
  CHECK(m.find("pixel_mm") != std::string::npos);
}

TEST_CASE("a file that does not exist is named in the error", "[workflows]") {
  std::string text = kGood;
  text.replace(text.find("superpave-c.csv"), 15, "nosuch.csv");
  const std::string m = message_of(text);
  CAPTURE(m);
  CHECK(m.find("nosuch.csv") != std::string::npos);
  CHECK(m.find("does not exist") != std::string::npos);
}

TEST_CASE("strength parameters without a lab CSV must all be given", "[workflows]") {
  std::string text = kGood;
  text.erase(text.find("sd_N"), 12);
  CHECK(message_of(text).find("sd_N") != std::string::npos);
}
