// mixlab specimen: a DEM specimen (phase raster, grains, disk seeds) from an image or a gradation.
//
//   mixlab specimen --image slice.png --pixel-mm 0.5 --geometry disk100 [--threshold otsu]
//   mixlab specimen --gradation data/gradations/superpave-c.csv --pixel-mm 0.5 --seed 7
//
// Everything is written atomically into --out DIR: phase.png, grains.png (16-bit labels),
// picture.png (like the seed's figure 3.4), disks.csv, specimen.json, run.json, and with a
// gradation gradation.svg/.png. See docs/specimen.md for what the report means.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "appkit/atomic_file.h"
#include "appkit/csv_column.h"
#include "appkit/csv_text.h"
#include "appkit/output_folder.h"
#include "appkit/plot.h"
#include "appkit/run_info.h"
#include "cmd_lab_shared.h"
#include "commands.h"
#include "documents.h"
#include "gradation_input.h"
#include "mixlab/dem/specimen/encode.h"
#include "mixlab/dem/specimen/gradation.h"
#include "mixlab/dem/specimen/image.h"
#include "mixlab/dem/specimen/raster.h"
#include "mixlab/dem/specimen/synthetic.h"

namespace mixlab::apps {
namespace {

namespace sp = mixlab::dem::specimen;
using nlohmann::json;

// Standard sieves (mm) for the size distribution of an image without a gradation.
const std::vector<double> kStandardSieves_mm{37.5, 25.0, 19.0, 12.5, 9.5,  4.75,
                                             2.36, 1.18, 0.6,  0.3,  0.15, 0.075};

sp::Threshold parse_threshold(const std::string& text) {
  sp::Threshold threshold;
  if (text == "otsu") return threshold;
  if (text == "otsu3") {
    threshold.method = sp::Threshold::Method::otsu3;
    return threshold;
  }
  threshold.method = sp::Threshold::Method::levels;
  std::string_view rest = text;
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    const std::string_view cell = rest.substr(0, comma);
    int level = 0;
    const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), level);
    if (error != std::errc() || end != cell.data() + cell.size() || cell.empty()) {
      throw std::invalid_argument(fmt::format(
          "--threshold is '{}', but must be otsu, otsu3, a grey level G or two levels G1,G2",
          text));
    }
    threshold.levels.push_back(level);
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
  }
  return threshold;
}

std::string_view bytes_view(const std::vector<unsigned char>& bytes) {
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

json phase_counts_json(const sp::PhaseCounts& c) {
  return {{"inside", c.inside()}, {"aggregate", c.aggregate}, {"matrix", c.matrix},
          {"void", c.air_void},   {"outside", c.outside},     {"disks", c.aggregate + c.matrix}};
}

json grain_summary_json(const std::vector<sp::GrainSize>& grains) {
  json summary{{"count", grains.size()}};
  if (grains.empty()) return summary;
  std::vector<double> d;
  for (const auto& g : grains) d.push_back(g.equivalent_diameter_m * 1e3);
  std::sort(d.begin(), d.end());
  const std::size_t n = d.size();
  const double median = n % 2 == 1 ? d[n / 2] : 0.5 * (d[n / 2 - 1] + d[n / 2]);
  summary["equivalent_diameter_mm"] = {{"min", d.front()}, {"median", median}, {"max", d.back()}};
  return summary;
}

std::string disks_csv(const sp::Raster& raster) {
  CsvWriter out({"x_m", "y_m", "radius_m", "phase", "grain"});
  for (const auto& disk : sp::disk_seeds(raster))
    out.cells(csv_number(disk.x_m, 9), csv_number(disk.y_m, 9), csv_number(disk.radius_m, 9),
              std::string(sp::to_string(disk.phase)), disk.grain);
  return out.text();
}

Figure gradation_figure(const std::vector<sp::SieveRow>& rows, const std::string& title) {
  Figure figure;
  figure.title = title;
  figure.x_label = "sieve size (mm)";
  figure.y_label = "coarse aggregate passing (% of area)";
  figure.log_x = true;
  figure.y_min = 0.0;
  figure.y_max = 100.0;
  Series target{
      "target (gradation, coarse part)", SeriesStyle::line, {}, {}, {}, 0.0, "#1f77b4", 2.0};
  Series achieved{"achieved (grain equivalent diameters)",
                  SeriesStyle::points,
                  {},
                  {},
                  {},
                  0.0,
                  "#d62728",
                  2.0};
  for (const auto& row : rows) {
    target.x.push_back(row.sieve_m * 1e3);
    target.y.push_back(row.target_percent);
    achieved.x.push_back(row.sieve_m * 1e3);
    achieved.y.push_back(row.achieved_percent);
  }
  figure.series = {target, achieved};
  return figure;
}

// Checks the options before anything is read; returns the geometry (--geometry, else full for an
// image and disk100 for a gradation).
sp::Geometry check_specimen_args(const SpecimenArgs& args) {
  if (!(args.pixel_mm > 0.0) || !std::isfinite(args.pixel_mm)) {
    throw std::invalid_argument(
        fmt::format("--pixel-mm is {}, but must be a pixel size in mm > 0", args.pixel_mm));
  }
  if (args.image.empty() && args.gradation.empty()) {
    throw std::invalid_argument(
        "specimen needs --image FILE (a specimen from an image) or --gradation FILE (a "
        "synthetic specimen)");
  }
  const bool from_image = !args.image.empty();
  if (!from_image && !args.grain_labels.empty())
    throw std::invalid_argument("--grain-labels needs --image (the labels of that image's grains)");
  const sp::Geometry geometry = [&] {
    try {
      return sp::parse_geometry(args.geometry.empty() ? (from_image ? "full" : "disk100")
                                                      : args.geometry);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("--geometry: {}", e.what()));
    }
  }();
  // The size of a specimen with a geometry of its own is known now, before anything is read or
  // allocated (an image with geometry full is as large as the image: its decoder's limit holds).
  if (geometry != sp::Geometry::full)
    check_specimen_fits(
        fmt::format("--pixel-mm {} --geometry {}", args.pixel_mm, sp::to_string(geometry)),
        geometry, args.pixel_mm * 1e-3, false);
  return geometry;
}

// The specimen's raster and where it came from.
struct BuiltSpecimen {
  json source;
  json synthesis;  // null for an image
  std::optional<sp::Raster> raster;
  std::optional<sp::GreyImage> ct_like;
};

BuiltSpecimen specimen_from_image(const SpecimenArgs& args, sp::Geometry geometry) {
  if (args.ct_like) throw std::invalid_argument("--ct-like only applies to synthetic specimens");
  if (args.touch != 0.0)
    throw std::invalid_argument(
        "--touch only applies to synthetic specimens (an image's stones touch where they do)");
  if (args.void_fraction != 0.0)
    throw std::invalid_argument(
        "--void-fraction only applies to synthetic specimens (an image has its own voids)");
  const sp::GreyImage image = sp::read_grey_image(args.image);
  std::optional<sp::GreyImage> labels;
  if (!args.grain_labels.empty()) labels = sp::read_grey_image(args.grain_labels);
  sp::ImageOptions options;
  options.pixel_size_m = args.pixel_mm * 1e-3;
  options.geometry = geometry;
  options.threshold = parse_threshold(args.threshold);
  options.aggregate_dark = args.aggregate_dark;
  sp::ImageSpecimen specimen = [&] {
    try {
      return sp::raster_from_image(image, options, labels ? &*labels : nullptr);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("image {} (--threshold {}, --geometry {}): {}",
                                              args.image, args.threshold, sp::to_string(geometry),
                                              e.what()));
    }
  }();
  BuiltSpecimen b;
  b.source = {{"kind", "image"},
              {"image", args.image},
              {"image_px", {image.width, image.height}},
              {"bit_depth", image.bit_depth},
              {"threshold", {{"method", args.threshold}, {"levels", specimen.levels}}},
              {"aggregate", args.aggregate_dark ? "dark" : "bright"},
              {"crop_px", {specimen.crop_col, specimen.crop_row}},
              {"grain_labels", args.grain_labels}};
  b.raster = std::move(specimen.raster);
  return b;
}

json synthesis_json(const sp::SynthesisReport& report, const sp::SynthesisOptions& options,
                    const SpecimenArgs& args) {
  json intervals = json::array();
  for (const auto& interval : report.intervals) {
    intervals.push_back({{"upper_mm", interval.upper_m * 1e3},
                         {"lower_mm", interval.lower_m * 1e3},
                         {"target_area_mm2", interval.target_area_m2 * 1e6},
                         {"placed_area_mm2", interval.placed_area_m2 * 1e6},
                         {"grains", interval.grains},
                         {"failed_polygons", interval.failed_polygons}});
  }
  return {{"target_area_fraction", report.target_area_fraction},
          {"achieved_area_fraction", report.achieved_area_fraction},
          {"area_fraction_tolerance", options.area_fraction_tolerance},
          {"target_reached", report.target_reached},
          {"shortfall", std::max(0.0, report.target_area_fraction - report.achieved_area_fraction)},
          {"cutoff_mm", args.cutoff_mm},
          {"vertices", {options.min_vertices, options.max_vertices}},
          {"max_elongation", options.max_elongation},
          {"intervals", intervals},
          {"target_void_fraction", report.target_void_fraction},
          {"achieved_void_fraction", report.achieved_void_fraction},
          {"void_fraction_tolerance", options.void_fraction_tolerance},
          {"void_target_reached", report.void_target_reached},
          {"void_placement", args.void_placement},
          {"void_cluster_mm", args.void_cluster_mm},
          {"void_clusters", report.void_clusters},
          {"touch_probability", options.touch_probability},
          {"void_pores", report.void_pores}};
}

void warn_targets_missed(const sp::SynthesisReport& report) {
  if (!report.target_reached) {
    fmt::print(stderr,
               "mixlab specimen: warning: target aggregate area fraction {:.3f} not reached: "
               "achieved {:.4f} (shortfall {:.4f}); the polygons no longer fit\n",
               report.target_area_fraction, report.achieved_area_fraction,
               report.target_area_fraction - report.achieved_area_fraction);
  }
  if (!report.void_target_reached) {
    fmt::print(stderr,
               "mixlab specimen: warning: target void fraction {:.3f} not reached: achieved "
               "{:.4f}; no further matrix pixel can become void without cutting the specimen "
               "apart\n",
               report.target_void_fraction, report.achieved_void_fraction);
  }
}

BuiltSpecimen specimen_from_gradation(const SpecimenArgs& args, sp::Geometry geometry,
                                      const std::optional<sp::Gradation>& gradation) {
  sp::SynthesisOptions options;
  options.geometry = geometry;
  options.pixel_size_m = args.pixel_mm * 1e-3;
  options.target_area_fraction = args.area_fraction;
  options.cutoff_m = args.cutoff_mm * 1e-3;
  options.void_fraction = args.void_fraction;
  options.touch_probability = args.touch;
  options.void_cluster_diameter_m = args.void_cluster_mm * 1e-3;
  options.void_placement = args.void_placement == "clustered" ? sp::VoidPlacement::clustered
                                                              : sp::VoidPlacement::interstitial;
  std::mt19937_64 engine(args.seed);
  if (!gradation) throw std::invalid_argument("a synthetic specimen needs --gradation FILE");
  sp::SyntheticSpecimen specimen = [&] {
    try {
      return sp::synthesize_specimen(*gradation, options, engine);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(
          fmt::format("synthetic specimen (--area-fraction {}, --cutoff-mm {}, --geometry {}, "
                      "--void-fraction {}, --void-cluster-mm {}): {}",
                      args.area_fraction, args.cutoff_mm, sp::to_string(geometry),
                      args.void_fraction, args.void_cluster_mm, e.what()));
    }
  }();
  BuiltSpecimen b;
  b.source = {{"kind", "synthetic"},
              {"gradation", args.gradation},
              {"seed", args.seed},
              {"engine", "std::mt19937_64"}};
  b.synthesis = synthesis_json(specimen.report, options, args);
  warn_targets_missed(specimen.report);
  if (args.ct_like) b.ct_like = sp::ct_like_image(specimen.raster, 12, engine);
  b.raster = std::move(specimen.raster);
  return b;
}

// What the summary and the printout say of the raster.
struct SpecimenMeasures {
  sp::PhaseCounts counts;
  std::vector<sp::GrainSize> grains;
  sp::GrainContacts contacts;
  std::size_t coarse_count = 0;
  double contacts_per_coarse = 0.0;
};

SpecimenMeasures measure_specimen(const sp::Raster& raster, double cutoff_m) {
  // contacts: stone-on-stone, counted among the coarse grains (equivalent diameter >= the cut-off
  // sieve)
  SpecimenMeasures m{sp::count_phases(raster), sp::grain_sizes(raster), sp::grain_contacts(raster),
                     0, 0.0};
  std::vector<bool> coarse(m.grains.size(), false);
  for (std::size_t k = 0; k < m.grains.size(); ++k) {
    coarse[k] = m.grains[k].equivalent_diameter_m >= cutoff_m * (1.0 - 1e-12);
    m.coarse_count += coarse[k] ? 1 : 0;
  }
  m.contacts_per_coarse = m.contacts.mean_contacts(coarse);
  return m;
}

json specimen_summary(const SpecimenArgs& args, sp::Geometry geometry, const BuiltSpecimen& b,
                      const SpecimenMeasures& m) {
  return {{"geometry",
           {{"name", sp::to_string(geometry)},
            {"size_mm", sp::geometry_size_m(geometry) * 1e3},
            {"width_px", b.raster->width()},
            {"height_px", b.raster->height()}}},
          {"pixel_mm", args.pixel_mm},
          {"source", b.source},
          {"counts_px", phase_counts_json(m.counts)},
          {"aggregate_area_fraction", m.counts.aggregate_fraction()},
          {"void_area_fraction", m.counts.void_fraction()},
          {"grains", grain_summary_json(m.grains)},
          {"grain_contacts",
           {{"touching_pairs", m.contacts.touching_pairs},
            {"contact_edges", m.contacts.contact_edges},
            {"contact_length_mm", m.contacts.contact_length_m * 1e3},
            {"coarse_grains", m.coarse_count},
            {"contacts_per_coarse_grain", m.contacts_per_coarse},
            {"definition",
             "pixel edges shared by two grains (stone-on-stone, unbonded in the DEM); coarse = "
             "equivalent diameter >= cutoff_mm"}}},
          {"disk_coordinates",
           "x right, y up, origin at the raster centre; radius = pixel size / 2 (m)"}};
}

// The size distribution of the grains: against --gradation (its rows returned), or passing the
// standard sieves by area.
std::vector<sp::SieveRow> add_size_distribution(json& summary, const SpecimenArgs& args,
                                                const std::vector<sp::GrainSize>& grains,
                                                const std::optional<sp::Gradation>& gradation) {
  std::vector<sp::SieveRow> rows;
  if (gradation) {
    rows = sp::compare_gradation(grains, *gradation, args.cutoff_mm * 1e-3);
    json table = json::array();
    for (const auto& row : rows) {
      table.push_back({{"sieve_mm", row.sieve_m * 1e3},
                       {"gradation_percent_passing", row.gradation_percent},
                       {"target_coarse_percent_passing", row.target_percent},
                       {"achieved_coarse_percent_passing", row.achieved_percent}});
    }
    summary["gradation"] = {{"file", args.gradation},
                            {"cutoff_mm", args.cutoff_mm},
                            {"basis",
                             "percent of coarse aggregate area (grains with equivalent "
                             "diameter sqrt(4A/pi) below the sieve); target rescaled to the part "
                             "retained on the cut-off"},
                            {"table", table}};
  } else {
    std::vector<double> sieve_m;
    for (const double mm : kStandardSieves_mm) sieve_m.push_back(mm * 1e-3);
    const auto passing = sp::percent_passing_by_area(grains, sieve_m);
    json table = json::array();
    for (std::size_t i = 0; i < sieve_m.size(); ++i) {
      table.push_back(
          {{"sieve_mm", kStandardSieves_mm[i]}, {"percent_passing_by_area", passing[i]}});
    }
    summary["size_distribution"] = table;
  }
  return rows;
}

// Writes the pictures, disks.csv, the gradation figure and specimen.json (summary gets "files").
void write_specimen_files(const std::filesystem::path& out, const BuiltSpecimen& b,
                          const std::vector<sp::SieveRow>& rows, bool with_gradation,
                          json& summary) {
  const sp::Raster& raster = *b.raster;
  const int scale = std::clamp(800 / std::max(raster.width(), raster.height()), 1, 8);
  json files{{"phase", "phase.png"}, {"grain_labels", "grains.png"}, {"picture", "picture.png"},
             {"disks", "disks.csv"}, {"summary", "specimen.json"},   {"run", "run.json"}};
  write_file_atomic(out / "phase.png", bytes_view(sp::encode_phase_png(raster)));
  write_file_atomic(out / "grains.png", bytes_view(sp::encode_grain_label_png(raster)));
  write_file_atomic(out / "picture.png", bytes_view(sp::encode_grain_picture_png(raster, scale)));
  write_file_atomic(out / "disks.csv", disks_csv(raster));
  if (b.ct_like) {
    write_file_atomic(out / "ct_like.png", bytes_view(sp::encode_grey_png(*b.ct_like)));
    files["ct_like"] = "ct_like.png";
  }
  if (with_gradation) {
    render_figure(gradation_figure(rows, "gradation: target and achieved"), out / "gradation");
    files["gradation_figure"] = {"gradation.svg", "gradation.png"};
  }
  summary["files"] = files;
  summary["phase_png_grey"] = {{"aggregate", 255}, {"matrix", 128}, {"void", 64}, {"outside", 0}};
  write_file_atomic(out / "specimen.json", to_json_text(summary));
}

json specimen_config(const SpecimenArgs& args, sp::Geometry geometry,
                     const std::filesystem::path& out) {
  return {{"image", args.image},
          {"gradation", args.gradation},
          {"pixel_mm", args.pixel_mm},
          {"threshold", args.threshold},
          {"aggregate_dark", args.aggregate_dark},
          {"geometry", sp::to_string(geometry)},
          {"cutoff_mm", args.cutoff_mm},
          {"area_fraction", args.area_fraction},
          {"void_fraction", args.void_fraction},
          {"void_placement", args.void_placement},
          {"touch", args.touch},
          {"void_cluster_mm", args.void_cluster_mm},
          {"seed", args.seed},
          {"ct_like", args.ct_like},
          {"out", out.string()}};
}

void print_specimen(const SpecimenArgs& args, sp::Geometry geometry, const sp::Raster& raster,
                    const SpecimenMeasures& m, const std::vector<sp::SieveRow>& rows,
                    const std::filesystem::path& out) {
  const bool from_image = !args.image.empty();
  fmt::print("specimen {} ({}), {} x {} px at {} mm: aggregate area fraction {:.4f}, {} grains",
             sp::to_string(geometry), from_image ? "image" : "synthetic", raster.width(),
             raster.height(), args.pixel_mm, m.counts.aggregate_fraction(), m.grains.size());
  if (m.counts.air_void > 0) fmt::print(", void fraction {:.4f}", m.counts.void_fraction());
  fmt::print(
      "\n  stone-on-stone: {} touching pairs, {:.2f} contacts per coarse grain, contact "
      "length {:.1f} mm (black in picture.png)\n",
      m.contacts.touching_pairs, m.contacts_per_coarse, m.contacts.contact_length_m * 1e3);
  if (!rows.empty()) {
    fmt::print("  sieve_mm  target_%  achieved_%   (coarse part, by area)\n");
    for (const auto& row : rows) {
      fmt::print("  {:8.3f}  {:8.2f}  {:10.2f}\n", row.sieve_m * 1e3, row.target_percent,
                 row.achieved_percent);
    }
  }
  fmt::print("written to {}\n", out.string());
}

json run_specimen_impl(const SpecimenArgs& args) {
  const sp::Geometry geometry = check_specimen_args(args);
  // The output folder is checked before any work; a failed run's files are removed again.
  const OutputFolder folder(args.out.empty() ? default_out_dir("specimen")
                                             : std::filesystem::path(args.out));
  std::optional<sp::Gradation> gradation;
  if (!args.gradation.empty()) gradation = read_gradation(args.gradation);
  const BuiltSpecimen b = !args.image.empty() ? specimen_from_image(args, geometry)
                                              : specimen_from_gradation(args, geometry, gradation);

  const SpecimenMeasures m = measure_specimen(*b.raster, args.cutoff_mm * 1e-3);
  json summary = specimen_summary(args, geometry, b, m);
  const std::vector<sp::SieveRow> rows = add_size_distribution(summary, args, m.grains, gradation);
  if (!b.synthesis.is_null()) summary["synthesis"] = b.synthesis;

  const std::filesystem::path& out = folder.path();
  WritingFiles writing;  // SIGINT/SIGTERM wait until the last file is written
  write_specimen_files(out, b, rows, gradation.has_value(), summary);
  json run = run_info(specimen_config(args, geometry, out));
  run["summary"] = summary;
  write_file_atomic(out / "run.json", to_json_text(run));

  if (!args.print_result) {
    // the caller has the document
  } else if (args.json) {
    fmt::print("{}", to_json_text(summary));
  } else {
    print_specimen(args, geometry, *b.raster, m, rows, out);
  }
  return summary;
}

}  // namespace

json run_specimen(const SpecimenArgs& args) {
  return run_specimen_impl(args);
}

dem::specimen::Gradation read_gradation(const std::string& path) {
  const CsvColumn sieves = read_csv_column(path, "sieve_mm");
  const CsvColumn percent = read_csv_column(path, "percent_passing");
  std::vector<double> sieve_m;
  for (const double mm : sieves.values) sieve_m.push_back(mm * 1e-3);
  try {
    return dem::specimen::Gradation(sieve_m, percent.values);
  } catch (const std::invalid_argument& e) {
    // The library counts data rows; name the file so the user knows where to look.
    throw std::invalid_argument(fmt::format("gradation {}: {}", path, e.what()));
  }
}

void add_specimen_command(CLI::App& app) {
  auto args = std::make_shared<SpecimenArgs>();
  CLI::App* cmd = app.add_subcommand(
      "specimen", "a DEM specimen (phases, grains, disks) from an image or a gradation");
  add_specimen_options(*cmd, *args);
  cmd->callback([args] { run_specimen(*args); });
}

void add_specimen_options(CLI::App& command, SpecimenArgs& options) {
  CLI::App* cmd = &command;
  SpecimenArgs* args = &options;
  cmd->add_option("--image", args->image, "grey-level image (PNG, TIFF, JPEG); bright = aggregate")
      ->check(CLI::ExistingFile);
  cmd->add_option("--grain-labels", args->grain_labels,
                  "grain-label image of the same size as --image (each grain one value > 0, e.g. "
                  "grains.png of an earlier run): stones that touch stay separate grains")
      ->check(CLI::ExistingFile);
  cmd->add_option("--gradation", args->gradation,
                  "gradation CSV (sieve_mm,percent_passing): synthetic specimen, or the target "
                  "to compare an image's grains with")
      ->check(CLI::ExistingFile);
  cmd->add_option("--pixel-mm", args->pixel_mm, "pixel (and disk) size in mm, > 0")->required();
  cmd->add_option("--threshold", args->threshold,
                  "otsu (2 phases), otsu3 (void/matrix/aggregate), G (aggregate >= G) or G1,G2 "
                  "(void < G1 <= matrix < G2 <= aggregate)")
      ->capture_default_str();
  cmd->add_flag("--aggregate-dark", args->aggregate_dark,
                "aggregate is the dark phase (photographs); default bright (CT)");
  cmd->add_option("--geometry", args->geometry,
                  "disk100, disk50, rect50 or full (default: full for an image, disk100 "
                  "synthetic)");
  cmd->add_option("--cutoff-mm", args->cutoff_mm, "finer aggregate is part of the matrix")
      ->capture_default_str();
  cmd->add_option("--area-fraction", args->area_fraction,
                  "target aggregate area fraction of a synthetic specimen")
      ->capture_default_str();
  cmd->add_option("--void-fraction", args->void_fraction,
                  "air voids as a share of the specimen area, grown as clusters in the matrix of "
                  "a synthetic specimen, in [0, 0.5]")
      ->capture_default_str();
  cmd->add_option("--touch", args->touch,
                  "share of the grains of a synthetic specimen slid into stone-on-stone contact "
                  "with their nearest neighbour, in [0, 1] (synthetic.h)")
      ->capture_default_str();
  cmd->add_option("--void-placement", args->void_placement,
                  "interstitial (matrix farthest from the stones first) or clustered (clusters "
                  "seeded uniformly in the matrix); synthetic.h")
      ->check(CLI::IsMember({"interstitial", "clustered"}))
      ->capture_default_str();
  cmd->add_option("--void-cluster-mm", args->void_cluster_mm,
                  "equivalent diameter of one grown void cluster (clustered placement)")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of the synthetic specimen")->capture_default_str();
  cmd->add_flag("--ct-like", args->ct_like,
                "also write ct_like.png, a noisy CT-like grey slice of the synthetic specimen");
  cmd->add_option("--out", args->out, "output folder (default out/specimen-<timestamp>)");
  cmd->add_flag("--json", args->json, "print the summary (specimen.json) on stdout");
}

}  // namespace mixlab::apps
