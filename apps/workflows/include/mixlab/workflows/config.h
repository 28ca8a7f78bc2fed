#pragma once
// The configuration of `mixlab verify`: a TOML file whose numeric keys carry their unit
// in the name (docs/design.md "Units and conventions": `pixel_mm`, `mean_N`); conversion to SI
// happens here, once.
//
//   [specimen]   kind = "synthetic" | "image"
//                gradation = FILE (synthetic) | image = FILE (image), pixel_mm, geometry =
//                "disk100", seed, area_fraction (synthetic), aggregate_dark (image; Otsu threshold)
//   [materials]  file = FILE (materials.h format), thickness_mm
//   [strength]   either lab_csv = FILE and column (h = normal fitted by ML, chi-square tested;
//                min_N / max_N default to the sample's range) or mean_N, sd_N, min_N, max_N
//                (seed Table 5.5); seed (of the per-contact strength draws)
//   [loading]    velocity_mm_s, stop_fraction, max_displacement_mm, max_steps, record_every,
//                snapshot_every, unbreakable_factor, threads
//   [analysis]   max_force ("tension_or_shear" | "magnitude"), force_bins, force_fit_quantile,
//                parting_tolerance, breakage_levels
//
// Relative file names are resolved against the folder of the config file (for the embedded
// default config, the shipped data/ folder). Every problem is a ConfigError (std::invalid_argument)
// whose one-line message names the source, the line and column where known, the key and what
// was expected: an unknown key (listing the accepted ones, so `pixel = 1` reads "did you mean
// pixel_mm"), a wrong type, a value out of range, a file that does not exist.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "mixlab/dem/types.h"

namespace mixlab::workflows {

class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct SpecimenConfig {
  enum class Kind : std::uint8_t { synthetic, image };
  Kind kind = Kind::synthetic;
  std::filesystem::path gradation;  // synthetic
  std::filesystem::path image;      // image
  bool aggregate_dark = false;      // image
  double pixel_m = 1e-3;
  std::string geometry = "disk100";
  std::uint64_t seed = 7;
  double area_fraction = 0.45;     // synthetic target
  double void_fraction = 0.0;      // synthetic air voids (dem/specimen/synthetic.h)
  double touch_probability = 0.0;  // synthetic stone-on-stone contacts
};

struct StrengthConfig {
  std::optional<std::filesystem::path> lab_csv;
  std::string column = "strength_N";
  // Table 5.5 parameters (N); with lab_csv, min/max optional (sample range by default).
  double mean_n = 0.0, sd_n = 0.0;
  std::optional<double> min_n, max_n;
  /// The single-particle crushing load (N) that the materials' AA bonds stand for (seed table 5.4,
  /// the particle and shares conventions, docs/mixture-model.md). Given, every strength of h (N)
  /// is multiplied by (the materials' AA normal bond at the specimen's resolution) / this: the
  /// rule that made the bonds from the crushing load. Absent: h is applied as given.
  std::optional<double> particle_load_n;
  std::uint64_t seed = 11;
};

struct LoadingConfig {
  double velocity_m_s = 0.05;        // top strip speed (a numerical rate, lab/protocol.h)
  double stop_fraction = 0.7;        // unbreakable and breakable runs stop below this x peak
  double max_displacement_m = 2e-3;  // breakable run also stops at this strip closure
  std::size_t max_steps = 400000;
  std::size_t record_every = 20;     // steps between load points
  std::size_t snapshot_every = 200;  // steps between breakage records of the breakable run
  double unbreakable_factor = 10.0;  // seed: strengths x10 for the internal-force run
  int threads = 0;
};

struct AnalysisConfig {
  dem::MaxForceDefinition max_force = dem::MaxForceDefinition::tension_or_shear;
  std::size_t force_bins = 0;  // 0: prob::default_force_bins(forces binned)
  // The NLS histogram spans [0, this quantile of the normalised forces] (prob ForceFitOptions::
  // fit_quantile): the DEM forces reach 10-15x their mean, and bins up to the maximum would put
  // the body of the distribution into two or three bins.
  double force_fit_quantile = 0.99;
  double parting_tolerance = 0.05;  // |P - DEM fraction| above this = the curves part
  std::vector<double> breakage_levels{0.01, 0.05, 0.10, 0.25};
};

struct VerifyConfig {
  std::string source;  // where it came from (file name or "embedded default")
  SpecimenConfig specimen;
  std::filesystem::path materials;
  double thickness_m = 0.05;
  StrengthConfig strength;
  LoadingConfig loading;
  AnalysisConfig analysis;
};

/// Parses `toml_text`; `source` names it in messages, `base_dir` resolves relative file names.
/// Files must exist. Throws ConfigError.
VerifyConfig parse_verify_config(std::string_view toml_text, const std::string& source,
                                 const std::filesystem::path& base_dir);
/// Reads and parses a config file (base_dir = its folder). Throws ConfigError.
VerifyConfig load_verify_config(const std::filesystem::path& path);

/// The embedded default of `mixlab demo`: synthetic Superpave-C at 2 mm pixels, the
/// hard-limestone mixture preset, Table 5.5 hard limestone Superpave-C strengths
/// (mean 149 N, sd 60 N, range [0, 349] N). Relative names resolve against data/.
std::string_view default_config_text();

}  // namespace mixlab::workflows
