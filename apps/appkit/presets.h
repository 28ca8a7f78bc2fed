#pragma once
// The shipped materials presets (data_dir()/materials/presets/*.toml) by name: the one registry
// behind every --materials option and `mixlab presets`. It discovers the files; nothing here lists
// them by hand, so a new preset in the naming scheme below is found as soon as it is there.
//
// File names and the names they answer to:
//   mixture-<aggregate>-<Mixture>[-<P>mm].toml   "<aggregate>-<Mixture>"  (kind mixture)
//   aggregate-<aggregate>[-<P>mm].toml           "aggregate-<aggregate>"  (kind aggregate)
//   matrix.toml                                  "matrix"                 (kind matrix)
// A "-particle" or "-shares" before the pixel suffix names the aggregate-strength convention
// (docs/mixture-model.md; the name keeps the tag: "hard_limestone-Superpave-C-shares"); files
// without one are in the cores' convention.
// One name may have files at several pixel sizes; the pixel size is read from each file's
// [calibration] table (pixel_mm), never from its name. Files whose name says they are not for use
// (".NOT-CALIBRATED", ".UNCALIBRATED") or a variant of another ("-at-<rate>") are listed, marked,
// and answer only to their exact file name without ".toml".
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mixlab::apps {

struct PresetInfo {
  std::string name;            // e.g. hard_limestone-Superpave-C, aggregate-hard_limestone, matrix
  std::string file_name;       // e.g. mixture-hard_limestone-Superpave-C-1mm (without .toml)
  std::filesystem::path file;  // absolute path of the TOML file
  double pixel_mm = 0.0;       // [calibration] pixel_mm; 0 if the file has none
  std::string kind;            // mixture, aggregate, matrix or other
  std::string aggregate;       // hard_limestone (mixtures and aggregates), else empty
  std::string mixture;         // Superpave-C (mixtures), else empty
  std::string convention;      // "cores", "particle" or "shares" (mixtures, aggregates)
  std::string calibration_target;  // one line from the [calibration] comments, e.g. "IDT 827 kPa"
  std::string status;   // "calibrated", "not calibrated", "variant" or "no calibration target"
  bool by_name = true;  // answers to `name` (false: only to file_name)
};

/// Every *.toml under data_dir()/materials/presets, sorted by name, then pixel size, then file.
std::vector<PresetInfo> list_presets();

/// An existing file is returned as it is. Otherwise a preset's name resolved to the file of that
/// name whose [calibration] pixel_mm is nearest to pixel_mm on a log scale (pixel_mm <= 0: the
/// coarsest), or a preset's exact file name. std::invalid_argument, on one line, naming the near
/// names, for anything else.
std::filesystem::path resolve_materials(const std::string& name_or_path, double pixel_mm);

/// `mixlab presets --json`: [{"name", "file", "kind", "pixel_mm", ...}].
nlohmann::json presets_json(const std::vector<PresetInfo>& presets);

}  // namespace mixlab::apps
