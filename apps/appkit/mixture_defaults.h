#pragma once
// The default mixtures of the mixture analyses, verify and demo: the rows of seed table 3.3
// (data/seed-tables/table_3_3_mixture_idt.csv: aggregate, mixture, lab IDT strength) built as
// synthetic specimens of their gradation (data/gradations/<gradation>.csv) with the design
// volumetrics of data/gradations/volumetrics.csv, each with the materials preset calibrated on
// that very specimen (docs/mixture-model.md). Nothing here is listed by hand: a new row of the
// table, gradation or preset is found as soon as it is there.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace mixlab::apps {

/// One gradation's row of a volumetrics CSV (data/gradations/README.md).
struct DesignVolumetrics {
  double void_fraction = 0.0;   // air voids / specimen area, in [0, 0.5]
  double area_fraction = 0.45;  // coarse aggregate / specimen area, in (0, 0.9]
  double touch = 0.0;  // touch_probability of the generator (stone-on-stone contacts), in [0, 1]
};

/// Rows by gradation name (the `mixture` column: a gradation file's stem). air_voids_percent and
/// aggregate_area_fraction are required; touch_probability is optional (absent: 0, no stone
/// contacts). std::invalid_argument naming the file, gradation and value for anything out of range.
std::map<std::string, DesignVolumetrics> read_volumetrics(const std::filesystem::path& file);

/// The synthetic SPECIMEN text (mixlab lab --specimen) of a gradation at its design volumetrics.
std::string design_specimen(const std::string& gradation, const DesignVolumetrics& v,
                            double pixel_mm, int seed);

/// The aggregate-strength conventions of the presets (docs/mixture-model.md); the first is the
/// analyses' default.
inline const std::vector<std::string>& strength_conventions() {
  static const std::vector<std::string> names{"shares", "particle", "cores"};
  return names;
}

/// std::invalid_argument naming --convention unless it is one of strength_conventions().
void check_convention(const std::string& convention);

/// "<aggregate>-<mixture>" plus "-<convention>" unless it is "cores" (apps/appkit/presets.h).
std::string mixture_preset_name(const std::string& aggregate, const std::string& mixture,
                                const std::string& convention);

/// One row of table 3.3 as a default mixture.
struct TableMixture {
  std::string aggregate;  // e.g. hard_limestone
  std::string mixture;    // e.g. Superpave-C (table 3.3's spelling)
  std::string gradation;  // e.g. superpave-c: data/gradations/<gradation>.csv, lower-case mixture
  double lab_strength_kPa = 0.0;  // table 3.3
  std::string preset;             // mixture_preset_name(aggregate, mixture, convention)
  /// The preset's file calibrated at the requested pixel size; empty when there is none.
  std::filesystem::path materials;
  /// Empty, or why the row has no materials (no such preset, or none at this pixel size).
  std::string missing;
};

/// The table 3.3 rows of `aggregates` (empty: every aggregate of the table), in the table's order,
/// whose gradation file exists, with their presets of `convention` calibrated at pixel_mm (within
/// 1e-6 relative). Rows without such a preset are returned with `missing` set.
/// std::invalid_argument: an aggregate the table does not have, or an unknown convention.
std::vector<TableMixture> table_mixtures(const std::vector<std::string>& aggregates,
                                         const std::string& convention, double pixel_mm);

}  // namespace mixlab::apps
