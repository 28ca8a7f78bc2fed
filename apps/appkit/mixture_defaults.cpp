#include "mixture_defaults.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "csv_column.h"
#include "presets.h"
#include "run_info.h"
#include "text.h"

namespace mixlab::apps {

namespace fs = std::filesystem;

std::map<std::string, DesignVolumetrics> read_volumetrics(const fs::path& file) {
  const CsvColumnOptions by_gradation{std::string("mixture"), false};
  const CsvColumn voids = read_csv_column(file, "air_voids_percent", by_gradation);
  const CsvColumn area = read_csv_column(file, "aggregate_area_fraction", by_gradation);
  const auto header = read_csv_header(file);
  const bool has_touch =
      std::find(header.begin(), header.end(), "touch_probability") != header.end();
  const CsvColumn touch =
      has_touch ? read_csv_column(file, "touch_probability", by_gradation) : CsvColumn{};
  std::map<std::string, DesignVolumetrics> out;
  for (std::size_t k = 0; k < voids.values.size(); ++k) {
    const double v = voids.values[k];
    const double af = area.values[k];
    const double p = has_touch ? touch.values[k] : 0.0;
    if (!(v >= 0.0 && v <= 50.0) || !(af > 0.0 && af <= 0.9) || !(p >= 0.0 && p <= 1.0))
      throw std::invalid_argument(
          fmt::format("{}: mixture '{}' has air_voids_percent {}, aggregate_area_fraction {} and "
                      "touch_probability {}, but they must be in [0, 50], (0, 0.9] and [0, 1]",
                      file.string(), voids.groups[k], v, af, p));
    out[voids.groups[k]] = {v / 100.0, af, p};
  }
  return out;
}

std::string design_specimen(const std::string& gradation, const DesignVolumetrics& v,
                            double pixel_mm, int seed) {
  std::string s =
      fmt::format("synthetic:gradation={},pixel_mm={},seed={}",
                  (data_dir() / "gradations" / (gradation + ".csv")).string(), pixel_mm, seed);
  s += fmt::format(",area_fraction={},void_fraction={}", v.area_fraction, v.void_fraction);
  // touch=0 is the generator's default; leaving it out keeps the specimen text of a
  // contact-free mixture what it was.
  if (v.touch > 0.0) s += fmt::format(",touch={}", v.touch);
  return s;
}

void check_convention(const std::string& convention) {
  const auto& conventions = strength_conventions();
  if (std::find(conventions.begin(), conventions.end(), convention) == conventions.end())
    throw std::invalid_argument(fmt::format("--convention is '{}', but must be one of {}",
                                            convention, fmt::join(conventions, ", ")));
}

std::string mixture_preset_name(const std::string& aggregate, const std::string& mixture,
                                const std::string& convention) {
  const std::string base = aggregate + "-" + mixture;
  return convention == "cores" ? base : base + "-" + convention;
}

namespace {

// The preset file of `name` calibrated at pixel_mm, or empty.
fs::path preset_at(const std::vector<PresetInfo>& presets, const std::string& name,
                   double pixel_mm) {
  for (const auto& p : presets)
    if (p.by_name && p.name == name && p.status == "calibrated" && p.pixel_mm > 0.0 &&
        std::abs(p.pixel_mm / pixel_mm - 1.0) < 1e-6)
      return p.file;
  return {};
}

}  // namespace

std::vector<TableMixture> table_mixtures(const std::vector<std::string>& aggregates,
                                         const std::string& convention, double pixel_mm) {
  check_convention(convention);
  const fs::path table = data_dir() / "seed-tables" / "table_3_3_mixture_idt.csv";
  const CsvColumn by_aggregate = read_csv_column(table, "idt_tensile_strength_kPa",
                                                 CsvColumnOptions{std::string("aggregate"), false});
  const CsvColumn by_mixture = read_csv_column(table, "idt_tensile_strength_kPa",
                                               CsvColumnOptions{std::string("mixture"), false});
  for (const auto& a : aggregates)
    if (std::find(by_aggregate.groups.begin(), by_aggregate.groups.end(), a) ==
        by_aggregate.groups.end())
      throw std::invalid_argument(
          fmt::format("--aggregates: '{}' is not an aggregate of {} (it has {})", a, table.string(),
                      fmt::join(by_aggregate.groups, ", ")));
  const std::vector<PresetInfo> presets = list_presets();
  std::vector<TableMixture> out;
  for (std::size_t k = 0; k < by_aggregate.values.size(); ++k) {
    const std::string& aggregate = by_aggregate.groups[k];
    if (!aggregates.empty() &&
        std::find(aggregates.begin(), aggregates.end(), aggregate) == aggregates.end())
      continue;
    TableMixture m;
    m.aggregate = aggregate;
    m.mixture = by_mixture.groups[k];
    m.gradation = to_lower(m.mixture);
    if (!fs::is_regular_file(data_dir() / "gradations" / (m.gradation + ".csv"))) continue;
    m.lab_strength_kPa = by_aggregate.values[k];
    m.preset = mixture_preset_name(aggregate, m.mixture, convention);
    m.materials = preset_at(presets, m.preset, pixel_mm);
    if (m.materials.empty())
      m.missing = fmt::format(
          "no preset {} calibrated at {} mm (mixlab presets; "
          "docs/mixture-model.md)",
          m.preset, pixel_mm);
    out.push_back(m);
  }
  return out;
}

}  // namespace mixlab::apps
