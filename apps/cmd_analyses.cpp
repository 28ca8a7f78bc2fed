// mixlab forces | variability | blend | cracks: the mixture analyses of seed chapters III, IV and
// VI on the virtual IDT (docs/analyses.md). The computations are in apps/analyses (a library that
// never prints); this file turns options into configs, runs the lab tests (the many independent
// runs of variability and blend through the sweep runner, docs/sweep.md) and writes tables,
// figures and JSON atomically into --out.
//
//   mixlab forces --pixel-mm 1                       four synthetic mixtures, hard limestone
//   mixlab blend --pixel-mm 1 --out out/blend        4 x 11 percentages x 9 repeats
//   mpirun -np 2 mixlab blend ... --resume           the same sweep over MPI ranks
#include <algorithm>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "appkit/atomic_file.h"
#include "appkit/csv_column.h"
#include "appkit/csv_text.h"
#include "appkit/key_values.h"
#include "appkit/limits.h"
#include "appkit/loading_options.h"
#include "appkit/mixture_defaults.h"
#include "appkit/number_list.h"
#include "appkit/number_text.h"
#include "appkit/output_folder.h"
#include "appkit/plot.h"
#include "appkit/presets.h"
#include "appkit/run_info.h"
#include "appkit/text.h"
#include "cmd_lab_shared.h"
#include "commands.h"
#include "mixlab/analyses/blend_chart.h"
#include "mixlab/analyses/cracks.h"
#include "mixlab/analyses/forces.h"
#include "mixlab/analyses/strength_field.h"
#include "mixlab/dem/lab/protocol.h"
#include "mixlab/stats/distribution.h"
#include "mixlab/sweep/mpi.h"

namespace mixlab::apps {

namespace {

namespace fs = std::filesystem;
namespace lab = mixlab::dem::lab;
namespace an = mixlab::analyses;
namespace sw = mixlab::sweep;
using nlohmann::json;

// The four shipped gradations (data/gradations/): the default mixtures under --materials.
const std::vector<std::string> default_gradations{"superpave-c", "cmhb-c", "pfc", "type-d"};

// Set by SIGINT/SIGTERM during a sweep so the runner stops handing out runs (docs/sweep.md). A
// process-wide flag is what a signal handler can reach; it lives here, at the program's edge.
std::atomic<bool> stop_requested{false};

// The analyses' loading: LabOptions' but for the rate and the step budget.
LoadingArgs analyses_loading() {
  LoadingArgs l;
  // The presets' calibration rate (calibrate matrix). At 1 mm with the design voids, halving it
  // changes the IDT peak by -1.4 % (Superpave-C) and -2.0 % (CMHB-C); 50 mm/s was 65 % above it
  // (docs/analyses.md "Loading rate", which also gives the mixtures that have not converged).
  l.velocity_mm_s = 3.125;
  // With the 1 mm preset the CMHB-C of seed 1 with design voids is still at 88 % of
  // its peak after 400 000 steps; the mixture presets were calibrated with a budget of 1 500 000.
  l.max_steps = 1500000;
  return l;
}

struct CommonArgs {
  std::vector<std::string> mixtures;  // LABEL=SPECIMEN
  // The table 3.3 aggregates of the default mixtures ("all": every one) and the convention of
  // their presets (apps/appkit/mixture_defaults.h).
  std::string aggregates;  // empty: hard_limestone (or the sandstone of blend --seed-table 4.2)
  std::string convention = "shares";
  double pixel_mm = 2.0;
  int specimen_seed = 1;
  std::string volumetrics;  // empty: data/gradations/volumetrics.csv; "none": void-free, 0.45
  std::string materials;
  double thickness_mm = 50.0;
  LoadingArgs loading = analyses_loading();  // --velocity-mm-s, --max-steps
  std::string out;
  bool json = false;
  bool quiet = false;
};

struct Mixture {
  std::string label;
  std::string specimen;
  std::string materials;          // the resolved TOML file
  std::string aggregate;          // table 3.3 aggregate of a default mixture, else empty
  double lab_strength_kPa = 0.0;  // its table 3.3 strength, else 0
  std::string gradation;          // a default mixture's gradation (superpave-c), else empty
  std::string table_mixture;      // its table 3.3 spelling (Superpave-C), with `aggregate`
};

// forces ranks the aggregates of one gradation (seed table 3.7) when each mixture runs with its
// own; with --aggregate, or for a --mixture, each mixture is its own group.
std::string ranking_group(const Mixture& m, bool given_aggregates) {
  return m.gradation.empty() || given_aggregates ? m.label : m.gradation;
}

void add_common_options(CLI::App& c, CommonArgs& a) {
  c.add_option(
       "--mixture", a.mixtures,
       "LABEL=SPECIMEN, repeatable (SPECIMEN as in mixlab lab --specimen); default: the table "
       "3.3 mixtures of --aggregates at their design volumetrics, each with its calibrated preset")
      ->take_all();
  c.add_option("--aggregates", a.aggregates,
               "table 3.3 aggregates of the default mixtures, comma-separated, or 'all' (default "
               "hard_limestone)");
  c.add_option("--convention", a.convention,
               "aggregate-strength convention of the default mixtures' presets: shares, particle "
               "or cores (docs/mixture-model.md)")
      ->capture_default_str();
  c.add_option("--pixel-mm", a.pixel_mm, "pixel size of the default synthetic specimens")
      ->capture_default_str();
  c.add_option("--specimen-seed", a.specimen_seed, "seed of the default synthetic specimens")
      ->capture_default_str();
  c.add_option("--volumetrics", a.volumetrics,
               "CSV (mixture,air_voids_percent,aggregate_area_fraction) of the default synthetic "
               "specimens, or 'none' for void-free specimens at area fraction 0.45 (default "
               "data/gradations/volumetrics.csv)");
  c.add_option("--materials", a.materials,
               "materials of every mixture: a TOML file or a preset name resolved at --pixel-mm "
               "(default: each default mixture's own preset; with --mixture, "
               "hard_limestone-Superpave-C of --convention)");
  c.add_option("--thickness-mm", a.thickness_mm, "out-of-plane thickness t")->capture_default_str();
  add_loading_options(c, a.loading, loading_velocity | loading_max_steps);
  c.add_option("--out", a.out, "output folder (default out/<command>-<timestamp>)");
  c.add_flag("--json", a.json, "print the summary as JSON on stdout");
  c.add_flag("--quiet", a.quiet, "no progress on stderr");
}

void check_common(const CommonArgs& a) {
  check_convention(a.convention);
  if (!(a.pixel_mm > 0.0) || !std::isfinite(a.pixel_mm))
    throw std::invalid_argument(fmt::format("--pixel-mm is {}, but must be > 0", a.pixel_mm));
  if (!(a.thickness_mm > 0.0) || !std::isfinite(a.thickness_mm))
    throw std::invalid_argument(
        fmt::format("--thickness-mm is {}, but must be > 0", a.thickness_mm));
  check_loading_args(a.loading);
  // The default mixtures are synthetic 100 mm IDT specimens at --pixel-mm.
  check_specimen_fits(fmt::format("--pixel-mm {}", a.pixel_mm), dem::specimen::Geometry::disk100,
                      a.pixel_mm * 1e-3, true);
}

// --materials, or (with --mixture) the hard-limestone Superpave-C preset of --convention, resolved
// at --pixel-mm.
std::string materials_path(const CommonArgs& a) {
  return resolve_materials(a.materials.empty()
                               ? mixture_preset_name("hard_limestone", "Superpave-C", a.convention)
                               : a.materials,
                           a.pixel_mm)
      .string();
}

// The design volumetrics of --volumetrics; it must have a row for every shipped gradation.
std::map<std::string, DesignVolumetrics> default_volumetrics(const CommonArgs& a) {
  if (a.volumetrics == "none") return {};
  const fs::path file = a.volumetrics.empty() ? data_dir() / "gradations" / "volumetrics.csv"
                                              : fs::path(a.volumetrics);
  std::map<std::string, DesignVolumetrics> out;
  try {
    out = read_volumetrics(file);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--volumetrics ") + e.what());
  }
  for (const auto& g : default_gradations)
    if (!out.count(g))
      throw std::invalid_argument(
          fmt::format("--volumetrics {}: no row for mixture '{}'", file.string(), g));
  return out;
}

// The specimen of one default gradation: its design volumetrics, or void-free at 0.45 with
// --volumetrics none; a gradation without a row is an error (a default mixture silently built
// void-free would defeat the table).
std::string default_specimen(const CommonArgs& a,
                             const std::map<std::string, DesignVolumetrics>& volumetrics,
                             const std::string& gradation) {
  if (a.volumetrics == "none")
    return design_specimen(gradation, DesignVolumetrics{}, a.pixel_mm, a.specimen_seed);
  const auto it = volumetrics.find(gradation);
  if (it == volumetrics.end())
    throw std::invalid_argument(fmt::format("--volumetrics: no row for mixture '{}'", gradation));
  return design_specimen(gradation, it->second, a.pixel_mm, a.specimen_seed);
}

// Without --materials: the table 3.3 mixtures of --aggregates, each with the preset calibrated on
// its design specimen at --pixel-mm; rows without one are left out with a note (at least one must
// remain). With --materials: the four shipped gradations, all on that file.
std::vector<Mixture> default_mixtures(const CommonArgs& a, std::vector<std::string>& left_out) {
  const auto volumetrics = default_volumetrics(a);
  std::vector<Mixture> out;
  if (!a.materials.empty()) {
    const std::string materials = materials_path(a);
    for (const auto& g : default_gradations)
      out.push_back({g, default_specimen(a, volumetrics, g), materials, "", 0.0, g, ""});
    return out;
  }
  const std::vector<std::string> aggregates =
      a.aggregates == "all"
          ? std::vector<std::string>{}
          : split_commas(a.aggregates.empty() ? std::string("hard_limestone") : a.aggregates);
  const auto rows = table_mixtures(aggregates, a.convention, a.pixel_mm);
  const bool one_aggregate = aggregates.size() == 1;
  std::vector<std::string> missing;
  for (const auto& r : rows) {
    if (!r.missing.empty()) {
      missing.push_back(r.aggregate + " " + r.mixture);
      left_out.push_back(fmt::format("{} {}: {}", r.aggregate, r.mixture, r.missing));
      continue;
    }
    out.push_back({one_aggregate ? r.gradation : r.aggregate + "-" + r.gradation,
                   default_specimen(a, volumetrics, r.gradation), r.materials.string(), r.aggregate,
                   r.lab_strength_kPa, r.gradation, r.mixture});
  }
  if (out.empty())
    throw std::invalid_argument(fmt::format(
        "no default mixture has a {} preset calibrated at --pixel-mm {} ({}); give --materials, "
        "or see mixlab presets",
        a.convention, a.pixel_mm, fmt::join(missing, ", ")));
  return out;
}

// The mixtures of a command; `left_out` gets the default mixtures without a preset (note_left_out
// tells the user once the command's input has been checked).
std::vector<Mixture> resolve_mixtures(const CommonArgs& a, std::vector<std::string>& left_out) {
  if (a.mixtures.empty()) return default_mixtures(a, left_out);
  if (!a.volumetrics.empty())
    throw std::invalid_argument(
        "--volumetrics sets the default mixtures only; with --mixture give "
        "area_fraction=A,void_fraction=V in each synthetic SPECIMEN");
  const std::string materials = materials_path(a);
  std::vector<Mixture> out;
  std::set<std::string> seen;
  for (const auto& m : a.mixtures) {
    const KeyValue pair = parse_key_value("--mixture", m, "LABEL=SPECIMEN");
    if (pair.value.empty())
      throw std::invalid_argument(fmt::format("--mixture: '{}' is not LABEL=SPECIMEN", m));
    const std::string& label = pair.key;
    for (char ch : label)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_'))
        throw std::invalid_argument(fmt::format(
            "--mixture: label '{}' may hold only letters, digits, '-' and '_' (it names files)",
            label));
    if (!seen.insert(label).second)
      throw std::invalid_argument(fmt::format("--mixture: label '{}' is given twice", label));
    out.push_back({label, pair.value, materials, "", 0.0, "", ""});
  }
  return out;
}

void note_left_out(const CommonArgs& a, const std::vector<std::string>& left_out) {
  if (a.quiet) return;
  for (const auto& m : left_out) fmt::print(stderr, "note: left out {}\n", m);
}

fs::path out_dir(const CommonArgs& a, const std::string& command) {
  return a.out.empty() ? default_out_dir(command) : fs::path(a.out);
}

// A specimen ready for the IDT: built from SPECIMEN and MATERIALS, bond strengths x
// strength_scale, the loading strips added.
LabSetup idt_setup(const std::string& specimen, const std::string& materials, double thickness_mm,
                   double strength_scale) {
  LabSetup setup =
      prepare_lab(specimen, materials, lab::LabTest::idt, thickness_mm, strength_scale);
  lab::add_loading_walls(setup.model, lab::LabTest::idt, setup.materials);
  return setup;
}

// The loading of an analysis' IDT: the velocity and step budget of --velocity-mm-s and
// --max-steps (or of a sweep run's configuration), the rest LabOptions'.
lab::LabOptions lab_options(double velocity_mm_s, std::size_t max_steps, bool stages, int threads) {
  LoadingArgs l;
  l.velocity_mm_s = velocity_mm_s;
  l.max_steps = max_steps;
  l.threads = threads;
  lab::LabOptions o = to_lab_options(l);
  o.stage_snapshots = stages;
  return o;
}

void note(const CommonArgs& a, const std::string& text) {
  if (!a.quiet) fmt::print(stderr, "{}\n", text);
}

// The analyses' tables give their measured numbers with 9 significant digits.
std::string csv_cell(double v) {
  return csv_number(v, 9);
}

// --- small SVG pictures (force chains, blends, cracks), in model coordinates (m, y up) --------

class Svg {
 public:
  Svg(double half_width_m, int size_px) : half_(half_width_m), px_(size_px) {
    text_ = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{0}\" viewBox=\"0 0 {0} "
        "{0}\">\n"
        "<rect width=\"{0}\" height=\"{0}\" fill=\"white\"/>\n",
        size_px);
  }
  double x(double xm) const { return (xm + half_) / (2 * half_) * px_; }
  double y(double ym) const { return (half_ - ym) / (2 * half_) * px_; }
  double scale() const { return px_ / (2 * half_); }
  void square(double xm, double ym, double side_m, const std::string& colour) {
    text_ += fmt::format(
        "<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"{}\"/>\n",
        x(xm - side_m / 2), y(ym + side_m / 2), side_m * scale(), side_m * scale(), colour);
  }
  void line(double x0, double y0, double x1, double y1, double width_px,
            const std::string& colour) {
    text_ += fmt::format(
        "<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"{}\" "
        "stroke-width=\"{:.2f}\" stroke-linecap=\"round\"/>\n",
        x(x0), y(y0), x(x1), y(y1), colour, width_px);
  }
  void label(double x_px, double y_px, const std::string& text,
             const std::string& colour = "black") {
    text_ += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" font-family=\"sans-serif\" font-size=\"14\" "
        "fill=\"{}\">{}</text>\n",
        x_px, y_px, colour, text);
  }
  std::string finish() const { return text_ + "</svg>\n"; }

 private:
  double half_;
  double px_;
  std::string text_;
};

double half_extent(const dem::Model& model) {
  double h = 0.0;
  for (const auto& d : model.disks)
    h = std::max({h, std::abs(d.position.x) + d.radius, std::abs(d.position.y) + d.radius});
  return h * 1.02;
}

// Aggregate pixels grey (or by `colour_of_grain`), matrix left white.
template <class GrainColour>
void draw_aggregate(Svg& svg, const dem::Model& model, GrainColour colour_of_grain) {
  for (const auto& d : model.disks)
    if (d.grain >= 0)
      svg.square(d.position.x, d.position.y, 2 * d.radius, colour_of_grain(d.grain));
}

// --- forces ------------------------------------------------------------------------------------

struct AggregateSpec {
  std::string label;
  std::string materials;
  double strength_kpa = 0.0;
};

struct ForcesArgs {
  CommonArgs common;
  std::vector<std::string> aggregates;  // LABEL=MATERIALS:STRENGTH_kPa
  double strength_scale = 10.0;
  double chain_fraction = 0.02;
  double case_III_load = 2000.0;
};

// The aggregate of a mixture without --aggregate: its own materials, labelled with its table 3.3
// aggregate and that aggregate's compressive strength of seed table 3.2 (0 when the table has none,
// as for gravel: no normalised compression then). A --mixture specimen is taken as hard limestone
// (71892 kPa, table 3.2), the aggregate of its default materials.
AggregateSpec own_aggregate(const Mixture& m) {
  const std::string rock = m.aggregate.empty() ? "hard_limestone" : m.aggregate;
  const auto ucs = find_table_value(data_dir() / "seed-tables" / "table_3_2_aggregate_lab.csv",
                                    "aggregate", rock, "compressive_strength_kPa");
  return {rock, m.materials, ucs.value_or(0.0)};
}

// --aggregate LABEL=MATERIALS:STRENGTH_kPa, repeatable; empty: each mixture's own_aggregate.
std::vector<AggregateSpec> resolve_aggregates(const ForcesArgs& a) {
  std::vector<AggregateSpec> out;
  const std::string form = "LABEL=MATERIALS.toml:STRENGTH_kPa";
  for (const auto& s : a.aggregates) {
    const KeyValue pair = parse_key_value("--aggregate", s, form);
    const auto colon = pair.value.rfind(':');
    if (colon == std::string::npos)
      throw std::invalid_argument(fmt::format("--aggregate: '{}' is not {}", s, form));
    // The label names the rows and files of its results, like --mixture's.
    for (const AggregateSpec& before : out)
      if (before.label == pair.key)
        throw std::invalid_argument(
            fmt::format("--aggregate: label '{}' is given twice", pair.key));
    AggregateSpec g{pair.key, pair.value.substr(0, colon), 0.0};
    const std::string strength = pair.value.substr(colon + 1);
    const auto v = parse_finite_number(strength);
    if (!v || !(*v > 0.0))
      throw std::invalid_argument(
          fmt::format("--aggregate {}: strength '{}' must be a number > 0 (kPa)", s, strength));
    g.strength_kpa = *v;
    try {
      g.materials = resolve_materials(g.materials, a.common.pixel_mm).string();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("--aggregate {}: {}", s, e.what()));
    }
    out.push_back(g);
  }
  return out;
}

struct StageRun {
  std::string stage;
  double target_load = 0.0;
  std::optional<lab::StageSnapshot> snapshot;
};

// The seed's force runs: bonds x strength_scale, so (almost) nothing breaks, loaded to the
// breakable run's stage loads. Each stage is one run of the protocol whose "Case III" load is set
// to that stage's target, so its snapshot is the first recorded step at or above it (protocol.h);
// the run stops at max_steps (the breakable run's peak step with a margin: the stronger model is
// at least as stiff, so it reaches the load no later).
StageRun force_stage(const LabSetup& strong, const std::string& stage, double target,
                     std::size_t max_steps, const CommonArgs& a) {
  lab::LabOptions o = lab_options(a.loading.velocity_mm_s, max_steps, true, 0);
  o.case_III_load = target;
  // A strong model that breaks before the target is run again on stronger bonds; it must stop at
  // its first drop, not load on past it (a later re-rise to the target would be a broken model).
  o.confirm_fraction = 0.0;
  const lab::LabResult r = lab::run_lab_test(strong.model, lab::LabTest::idt,
                                             strong.specimen.size_m, strong.specimen.width_m, o);
  StageRun s{stage, target, std::nullopt};
  for (const auto& st : r.stages)
    if (st.stage == lab::LoadStage::case_III_2kN) s.snapshot = st;
  return s;
}

void write_force_chain(const fs::path& path, const dem::Model& model, const dem::Snapshot& snap,
                       double fraction, const std::string& title) {
  Svg svg(half_extent(model), 800);
  draw_aggregate(svg, model, [](std::int32_t) { return std::string("#d9d9d9"); });
  double fmax = 0.0;
  for (const auto& c : snap.contacts)
    if (!c.wall) fmax = std::max(fmax, std::abs(c.fn));
  if (fmax > 0.0)
    for (const auto& c : snap.contacts) {
      if (c.wall || std::abs(c.fn) < fraction * fmax) continue;
      const auto& p = snap.disks[c.i].position;
      const auto& q = snap.disks[c.j].position;
      svg.line(p.x, p.y, q.x, q.y, 0.5 + 5.5 * std::abs(c.fn) / fmax,
               c.fn > 0 ? "#1f3b99" : "#d62728");
    }
  svg.label(10, 20, title);
  svg.label(10, 40,
            fmt::format("compression (blue), tension (red); width by |Fn|, max {:.1f} N", fmax));
  write_file_atomic(path, svg.finish());
}

void check_forces_args(const ForcesArgs& a) {
  check_common(a.common);
  if (!(a.case_III_load > 0.0) || !std::isfinite(a.case_III_load))
    throw std::invalid_argument(
        fmt::format("--case-III-load-N is {}, but must be > 0", a.case_III_load));
  if (!(a.strength_scale >= 1.0))
    throw std::invalid_argument(
        fmt::format("--strength-scale is {}, but must be >= 1", a.strength_scale));
}

using ForceCell = std::pair<const Mixture*, AggregateSpec>;

// The runs: each mixture with every --aggregate, or with its own.
std::vector<ForceCell> force_cells(const std::vector<Mixture>& mixtures,
                                   const std::vector<AggregateSpec>& aggregates) {
  std::vector<ForceCell> cells;
  for (const auto& m : mixtures) {
    if (aggregates.empty()) cells.emplace_back(&m, own_aggregate(m));
    for (const auto& g : aggregates) cells.emplace_back(&m, g);
  }
  return cells;
}

// The strong runs of one mixture and aggregate, one per stage (Case I, II, III), with the bond
// strength factor each stage was reached with.
struct ForceStages {
  std::vector<StageRun> stages;
  std::vector<double> scale;
};

ForceStages run_force_stages(const Mixture& m, const AggregateSpec& g, const lab::LabResult& r,
                             const LabSetup& strong, const ForcesArgs& a) {
  // Step budget of a force run to `target`: the breakable run's peak step scaled by
  // target / peak (the strong model is elastic to a good approximation, so the load grows
  // about linearly with the platen travel) plus 20 % and 1000 steps of margin.
  const auto peak_step = static_cast<double>(r.curve.at(r.peak_index).step);
  auto limit_for = [&](double target) {
    return static_cast<std::size_t>(1.2 * peak_step * std::max(1.0, target / r.peak_load)) + 1000;
  };
  ForceStages out;
  std::vector<StageRun>& stages = out.stages;
  const std::vector<std::pair<std::string, double>> targets{
      {"case_I_peak", r.peak_load},
      {"case_II_half_peak", 0.5 * r.peak_load},
      {"case_III_2kN", a.case_III_load}};
  for (const auto& [name, target] : targets) {
    note(a.common, fmt::format("  x{} bonds to {} = {:.0f} N", a.strength_scale, name, target));
    stages.push_back(force_stage(strong, name, target, limit_for(target), a.common));
    // A porous specimen's load does not grow linearly from the start (the platens first seat
    // on the few disks of its rough rim), so the scaled budget can fall short: one retry with
    // 4 x the budget before giving up on the stage.
    if (!stages.back().snapshot)
      stages.back() = force_stage(strong, name, target, 4 * limit_for(target), a.common);
    // A weak mixture's strong model can still break before a fixed load (Case III, 2 kN: the
    // x10 PFC with its design voids does). Its stage is run again with bonds 10 x stronger,
    // up to twice: the forces of a model that stays elastic do not depend on its strengths
    // (x10 and x100 give the same Case I and II forces, docs/analyses.md), so the stage stays
    // comparable with the other mixtures'. The scale is reported per stage.
    double scale = a.strength_scale;
    for (int more = 0; more < 2 && !stages.back().snapshot; ++more) {
      scale *= 10.0;
      note(a.common, fmt::format("  x{} bonds broke before {}; again with x{} bonds", scale / 10.0,
                                 name, scale));
      stages.back() = force_stage(idt_setup(m.specimen, g.materials, a.common.thickness_mm, scale),
                                  name, target, 4 * limit_for(target), a.common);
    }
    if (!stages.back().snapshot)
      fmt::print(stderr,
                 "mixlab forces: warning: {} / {}: the x{} run did not reach {} ({:.0f} N) "
                 "within {} steps\n",
                 m.label, g.label, scale, name, target, 4 * limit_for(target));
    out.scale.push_back(scale);
  }
  return out;
}

// The stage JSON of one forces run.
json stage_json(const StageRun& st, const an::StageForces& f, double strength_scale) {
  return {{"load_N", st.snapshot->load},
          {"step", st.snapshot->step},
          {"max_internal_N", f.max_internal},
          {"mean_compression_N", f.at(an::ContactGroup::all, an::ForceComponent::compression).mean},
          {"mean_shear_N", f.at(an::ContactGroup::all, an::ForceComponent::shear).mean},
          {"mean_tension_N", f.at(an::ContactGroup::all, an::ForceComponent::tension).mean},
          {"q3_compression_N", f.at(an::ContactGroup::all, an::ForceComponent::compression).q3},
          {"strength_scale", strength_scale}};
}

// The cumulative distribution of a snapshot's compression forces (at most about 400 points).
Series compression_cdf(const dem::Snapshot& snap, const std::string& title) {
  auto v = an::component_values(snap, an::ContactGroup::all, an::ForceComponent::compression);
  std::sort(v.begin(), v.end());
  Series cs = make_series(title, SeriesStyle::steps);
  for (std::size_t q = 0; q < v.size(); q += std::max<std::size_t>(1, v.size() / 400)) {
    cs.x.push_back(v[q]);
    cs.y.push_back(static_cast<double>(q + 1) / static_cast<double>(v.size()));
  }
  return cs;
}

// Sorts a series' points by x (by applied load: Case III (2 kN) may lie above the peak of a weak
// mixture).
void sort_by_x(Series& s) {
  std::vector<std::pair<double, double>> pts;
  for (std::size_t q = 0; q < s.x.size(); ++q) pts.emplace_back(s.x[q], s.y[q]);
  std::sort(pts.begin(), pts.end());
  for (std::size_t q = 0; q < pts.size(); ++q) s.x[q] = pts[q].first, s.y[q] = pts[q].second;
}

// The aggregate ranking per mixture (table 3.7) and the seed's finding per aggregate.
struct ForcesVerdict {
  CsvWriter rank_csv{{"mixture", "aggregate", "mean_normalised_case_III", "rank"}};
  json ranking = json::object();
  json finding = json::object();
};

// mixlab forces after its checks: the tables, figures and JSON that the runs of each mixture and
// aggregate add to, and the files they are written to.
struct ForcesRun {
  const ForcesArgs& a;
  fs::path out;
  std::vector<ForceCell> cells;
  bool given_aggregates;  // --aggregate given
  bool several_aggregates;
  double t;  // thickness (m)

  CsvWriter stats_csv{{"mixture", "aggregate", "stage", "load_N", "group", "component", "count",
                       "max_N", "mean_N", "q3_N"}};
  CsvWriter dist_csv{{"mixture", "aggregate", "stage", "type", "fn_N", "fs_N"}};
  CsvWriter buildup_csv{{"mixture", "aggregate", "stage", "load_N", "max_internal_N"}};
  CsvWriter grains_csv{
      {"mixture", "aggregate", "grain", "contacts", "max_normalised", "mean_normalised"}};
  CsvWriter summary_csv{{"mixture", "aggregate", "strength_kPa", "peak_N", "max_internal_case_I_N",
                         "max_internal_case_II_N", "max_internal_case_III_N",
                         "mean_compression_case_III_N", "q3_compression_case_III_N",
                         "mean_normalised_case_III", "q3_normalised_case_III"}};
  json rows = json::array();
  Figure buildup = make_figure("Force build-up: maximum internal force against applied load",
                               "applied load (kN)", "maximum internal force (N)");
  Figure cdf = make_figure("Compression forces at Case III (2 kN), all contacts", "compression (N)",
                           "cumulative share");
  // per ranking group: (aggregate, normalised mean) of its runs, for the ranking (table 3.7)
  std::map<std::string, std::vector<std::pair<std::string, double>>> normalised_mean;
  std::vector<json> files;

  ForcesRun(const ForcesArgs& args, fs::path dir, std::vector<ForceCell> c, bool given,
            bool several)
      : a(args),
        out(std::move(dir)),
        cells(std::move(c)),
        given_aggregates(given),
        several_aggregates(several),
        t(args.common.thickness_mm * 1e-3) {}

  void run_cell(std::size_t k);
  void add_stage(const Mixture& m, const AggregateSpec& g, const StageRun& st,
                 const an::StageForces& f);
  an::NormalisedCompression add_case_III(const Mixture& m, const AggregateSpec& g,
                                         const LabSetup& strong, const StageRun& st,
                                         const std::string& title, json& jr);
  ForcesVerdict verdict() const;
  json write_files(const ForcesVerdict& v);
  void print(const json& summary, const ForcesVerdict& v) const;
};

// The breakable run of cell k (numbered from 0), its strong stage runs, and their rows.
void ForcesRun::run_cell(std::size_t k) {
  const Mixture& m = *cells[k].first;
  const AggregateSpec& g = cells[k].second;
  note(a.common, fmt::format("forces: {} / {} ({}/{}): breakable IDT", m.label, g.label, k + 1,
                             cells.size()));
  const LabSetup weak = idt_setup(m.specimen, g.materials, a.common.thickness_mm, 1.0);
  const lab::LabResult r = lab::run_lab_test(
      weak.model, lab::LabTest::idt, weak.specimen.size_m, weak.specimen.width_m,
      lab_options(a.common.loading.velocity_mm_s, a.common.loading.max_steps, false, 0));
  const LabSetup strong =
      idt_setup(m.specimen, g.materials, a.common.thickness_mm, a.strength_scale);
  const ForceStages runs = run_force_stages(m, g, r, strong, a);
  const std::vector<StageRun>& stages = runs.stages;
  json jr{{"mixture", m.label},
          {"aggregate", g.label},
          {"strength_kPa", r.strength * 1e-3},
          {"peak_N", r.peak_load},
          {"outcome", lab::to_string(r.outcome)},
          {"aggregate_compressive_strength_kPa", g.strength_kpa}};
  Series bs = make_series(m.label + (several_aggregates ? "/" + g.label : ""), SeriesStyle::line);
  bs.x.push_back(0.0), bs.y.push_back(0.0);
  std::array<double, 3> max_internal{};
  an::StageForces case_III{};
  an::NormalisedCompression norm_III;
  for (std::size_t s = stages.size(); s-- > 0;) {  // III, II, I
    const auto& st = stages[s];
    if (!st.snapshot) continue;
    const an::StageForces f = an::stage_forces(st.snapshot->snapshot);
    max_internal[s] = f.max_internal;
    add_stage(m, g, st, f);
    bs.x.push_back(st.snapshot->load * 1e-3), bs.y.push_back(f.max_internal);
    jr[st.stage] = stage_json(st, f, runs.scale[s]);
    if (st.stage == "case_III_2kN") {
      case_III = f;
      norm_III = add_case_III(m, g, strong, st, bs.title, jr);
    }
  }
  // An aggregate without a compressive strength (gravel) or a mixture without Case III has no
  // normalised compression, so no rank.
  if (norm_III.summary.count > 0)
    normalised_mean[ranking_group(m, given_aggregates)].emplace_back(g.label,
                                                                     norm_III.summary.mean);
  sort_by_x(bs);
  buildup.series.push_back(bs);
  summary_csv.cells(
      m.label, g.label, csv_cell(r.strength * 1e-3), csv_cell(r.peak_load),
      csv_cell(max_internal[0]), csv_cell(max_internal[1]), csv_cell(max_internal[2]),
      csv_cell(case_III.at(an::ContactGroup::all, an::ForceComponent::compression).mean),
      csv_cell(case_III.at(an::ContactGroup::all, an::ForceComponent::compression).q3),
      norm_III.summary.count > 0 ? csv_cell(norm_III.summary.mean) : std::string(),
      norm_III.summary.count > 0 ? csv_cell(norm_III.summary.q3) : std::string());
  rows.push_back(jr);
}

// One reached stage's rows of stage_statistics.csv, force_distributions.csv and
// force_buildup.csv.
void ForcesRun::add_stage(const Mixture& m, const AggregateSpec& g, const StageRun& st,
                          const an::StageForces& f) {
  for (auto grp : an::all_contact_groups)
    for (auto comp : an::all_force_components) {
      const auto& v = f.at(grp, comp);
      stats_csv.cells(m.label, g.label, st.stage, csv_cell(st.snapshot->load), an::to_string(grp),
                      an::to_string(comp), v.count, csv_cell(v.max), csv_cell(v.mean),
                      csv_cell(v.q3));
    }
  for (const auto& c : st.snapshot->snapshot.contacts)
    if (!c.wall)
      dist_csv.cells(m.label, g.label, st.stage, dem::short_name(c.type), csv_cell(c.fn),
                     csv_cell(c.fs));
  buildup_csv.cells(m.label, g.label, st.stage, csv_cell(st.snapshot->load),
                    csv_cell(f.max_internal));
}

// Case III of one run: its normalised compression (grains, JSON), its compression distribution
// and its force-chain figure.
an::NormalisedCompression ForcesRun::add_case_III(const Mixture& m, const AggregateSpec& g,
                                                  const LabSetup& strong, const StageRun& st,
                                                  const std::string& title, json& jr) {
  const auto& snap = st.snapshot->snapshot;
  an::NormalisedCompression norm_III;
  if (g.strength_kpa > 0.0)
    norm_III = an::normalised_compression(snap, g.strength_kpa * 1e3,
                                          strong.specimen.raster.pixel_size_m(), t);
  for (const auto& gr : norm_III.grains)
    grains_csv.cells(m.label, g.label, gr.grain, gr.contacts, csv_cell(gr.max_normalised),
                     csv_cell(gr.mean_normalised));
  if (norm_III.summary.count > 0)
    jr["normalised_case_III"] = {{"mean", norm_III.summary.mean},
                                 {"q3", norm_III.summary.q3},
                                 {"max", norm_III.summary.max},
                                 {"contacts", norm_III.summary.count}};
  cdf.series.push_back(compression_cdf(snap, title));
  const std::string chain = fmt::format("force_chain_{}_{}.svg", m.label, g.label);
  write_force_chain(
      out / chain, strong.model, snap, a.chain_fraction,
      fmt::format("{} / {} at Case III ({:.0f} N)", m.label, g.label, st.snapshot->load));
  files.push_back(chain);
  return norm_III;
}

ForcesVerdict ForcesRun::verdict() const {
  ForcesVerdict v;
  // Aggregate ranking per mixture (table 3.7): 1 = the lowest mean normalised compression.
  for (const auto& [group, entries] : normalised_mean) {
    std::vector<double> values;
    for (const auto& e : entries) values.push_back(e.second);
    const auto ranks = an::competition_rank(values, true);
    for (std::size_t i = 0; i < entries.size(); ++i) {
      v.rank_csv.cells(group, entries[i].first, csv_cell(values[i]), ranks[i]);
      v.ranking[group][entries[i].first] = ranks[i];
    }
  }
  std::vector<std::string> aggregate_labels;
  for (const auto& [m, g] : cells)
    if (std::find(aggregate_labels.begin(), aggregate_labels.end(), g.label) ==
        aggregate_labels.end())
      aggregate_labels.push_back(g.label);
  // The seed's finding, per aggregate: which mixture has the highest maximum internal force at
  // equal load (Case III, 2 kN) and which the lowest strength.
  for (const auto& label : aggregate_labels) {
    std::string high, weak;
    double high_v = -1.0, weak_v = 1e300;
    json missing = json::array();  // mixtures whose strong runs never reached Case III
    for (const auto& jr : rows) {
      if (jr["aggregate"] != label) continue;
      if (!jr.contains("case_III_2kN")) missing.push_back(jr["mixture"]);
      if (jr.contains("case_III_2kN") &&
          jr["case_III_2kN"]["max_internal_N"].get<double>() > high_v)
        high_v = jr["case_III_2kN"]["max_internal_N"].get<double>(), high = jr["mixture"];
      if (jr["strength_kPa"].get<double>() < weak_v)
        weak_v = jr["strength_kPa"].get<double>(), weak = jr["mixture"];
    }
    v.finding[label] = {{"highest_max_internal_force_case_III", high},
                        {"lowest_strength", weak},
                        {"without_case_III", missing}};
  }
  return v;
}

// Writes the tables, figures and run.json; returns the summary.
json ForcesRun::write_files(const ForcesVerdict& v) {
  write_file_atomic(out / "stage_statistics.csv", stats_csv.text());
  write_file_atomic(out / "force_distributions.csv", dist_csv.text());
  write_file_atomic(out / "force_buildup.csv", buildup_csv.text());
  write_file_atomic(out / "normalised_compression_grains.csv", grains_csv.text());
  write_file_atomic(out / "aggregate_ranking.csv", v.rank_csv.text());
  write_file_atomic(out / "mixtures.csv", summary_csv.text());
  buildup.x_min = 0.0, buildup.y_min = 0.0;
  render_figure(buildup, out / "force_buildup");
  cdf.y_min = 0.0, cdf.y_max = 1.0;
  if (!cdf.series.empty()) render_figure(cdf, out / "compression_cdf_case_III");
  json summary{
      {"mixtures", rows},
      {"ranking", v.ranking},
      {"finding", v.finding},
      {"definitions",
       {{"max_internal", "max over disk-disk contacts of max(|Fn|, |Fs|)"},
        {"q3", "type-7 quantile (R default)"},
        {"normalised", "compression of AA/AM contacts / (aggregate compressive strength * d * t)"},
        {"stages",
         "bonds x strength_scale, loaded to the breakable run's peak, half peak and 2 kN"}}},
      {"files",
       {"stage_statistics.csv", "force_distributions.csv", "force_buildup.csv",
        "normalised_compression_grains.csv", "aggregate_ranking.csv", "mixtures.csv",
        "force_buildup.svg", "compression_cdf_case_III.svg"}}};
  for (const auto& f : files) summary["files"].push_back(f);
  json config{{"command", "forces"},
              {"mixtures", json::array()},
              {"strength_scale", a.strength_scale},
              {"thickness_mm", a.common.thickness_mm},
              {"velocity_mm_per_s", a.common.loading.velocity_mm_s},
              {"max_steps", a.common.loading.max_steps},
              {"chain_fraction", a.chain_fraction},
              {"case_III_load_N", a.case_III_load},
              {"out", out.string()}};
  for (const auto& [m, g] : cells)
    config["mixtures"].push_back({{"label", m->label},
                                  {"specimen", m->specimen},
                                  {"aggregate", g.label},
                                  {"materials", g.materials},
                                  {"strength_kPa", g.strength_kpa}});
  json run = run_info(config);
  run["summary"] = summary;
  write_file_atomic(out / "run.json", to_json_text(run));
  return summary;
}

void ForcesRun::print(const json& summary, const ForcesVerdict& v) const {
  if (a.common.json) {
    fmt::print("{}", to_json_text(summary));
    return;
  }
  fmt::print(
      "mixture / aggregate      strength_kPa  max_internal_N (I / II / III)   mean_comp_III_N\n");
  for (const auto& jr : rows) {
    auto stage_v = [&](const char* s) {
      return jr.contains(s) ? fmt::format("{:.0f}", jr[s]["max_internal_N"].get<double>())
                            : std::string("-");
    };
    fmt::print("{:<24} {:12.0f}  {:>8} / {:>8} / {:>8}   {:>8}\n",
               jr["mixture"].get<std::string>() + " / " + jr["aggregate"].get<std::string>(),
               jr["strength_kPa"].get<double>(), stage_v("case_I_peak"),
               stage_v("case_II_half_peak"), stage_v("case_III_2kN"),
               jr.contains("case_III_2kN")
                   ? fmt::format("{:.1f}", jr["case_III_2kN"]["mean_compression_N"].get<double>())
                   : std::string("-"));
  }
  for (const auto& [agg, f] : v.finding.items())
    fmt::print("{}: highest max internal force at 2 kN: {}; lowest strength: {}\n", agg,
               f["highest_max_internal_force_case_III"].get<std::string>(),
               f["lowest_strength"].get<std::string>());
  fmt::print("written to {}\n", out.string());
}

void run_forces(const ForcesArgs& a) {
  check_forces_args(a);
  std::vector<std::string> left_out;
  const auto mixtures = resolve_mixtures(a.common, left_out);
  const auto aggregates = resolve_aggregates(a);
  // Checked before any work; a failed run's files are removed again, but a sweep's database is
  // kept for --resume (appkit/output_folder.h).
  OutputFolder folder(out_dir(a.common, "forces"));
  folder.keep_on_failure({"sweep.db*"});
  note_left_out(a.common, left_out);
  ForcesRun run(a, folder.path(), force_cells(mixtures, aggregates), !aggregates.empty(),
                aggregates.size() > 1);
  for (std::size_t k = 0; k < run.cells.size(); ++k) run.run_cell(k);
  const ForcesVerdict v = run.verdict();
  const json summary = run.write_files(v);
  run.print(summary, v);
}

// --- sweeps (variability, blend) ---------------------------------------------------------------

struct SweepArgs {
  unsigned threads = 0;
  bool resume = false;
};

void add_sweep_options(CLI::App& c, SweepArgs& s) {
  c.add_option("--threads", s.threads,
               "worker threads (0 = hardware threads; under mpirun: rank 0's workers, 0 = 1)")
      ->capture_default_str();
  c.add_flag("--resume", s.resume, "continue the sweep in --out/sweep.db (finished runs are kept)");
}

// Runs the sweep on threads, or over MPI ranks when started by mpirun (and built with MPI). Only
// the coordinator gets results (coordinator false on other ranks: they write nothing).
sw::SweepResult execute_sweep(const sw::Sweep& sweep, const sw::RunFunction& run,
                              const fs::path& out, const SweepArgs& s, bool quiet) {
  stop_requested.store(false);
  std::signal(SIGINT, [](int) { stop_requested.store(true); });
  std::signal(SIGTERM, [](int) { stop_requested.store(true); });
  sw::StreamProgress progress(sweep.name());
  sw::RunnerOptions o;
  o.database = out / "sweep.db";
  o.threads = s.threads;
  o.resume = s.resume;
  o.stop = &stop_requested;
  o.progress = quiet ? nullptr : &progress;
  if (sw::launched_under_mpi() && sw::mpi_built()) {
    int argc = 0;
    char** argv = nullptr;
    sw::MpiSession mpi(argc, argv);
    return sw::run_sweep_mpi(sweep, run, o);
  }
  return sw::run_sweep(sweep, run, o);
}

// The IDT of one sweep run: the specimen and materials of `config`, the bond strengths changed by
// `change`, no stage snapshots, one thread (the sweep runs its jobs in parallel).
template <class Change>
lab::LabResult sweep_idt(const json& config, Change change) {
  LabSetup setup = prepare_lab(config.at("specimen").get<std::string>(),
                               config.at("materials").get<std::string>(), lab::LabTest::idt,
                               config.at("thickness_mm").get<double>(), 1.0);
  change(setup.model);
  lab::add_loading_walls(setup.model, lab::LabTest::idt, setup.materials);
  return lab::run_lab_test(setup.model, lab::LabTest::idt, setup.specimen.size_m,
                           setup.specimen.width_m,
                           lab_options(config.at("velocity_mm_s").get<double>(),
                                       config.at("max_steps").get<std::size_t>(), false, 1));
}

json base_config(const std::string& analysis, const Mixture& m, const CommonArgs& a) {
  return {{"analysis", analysis},
          {"mixture", m.label},
          {"specimen", m.specimen},
          {"materials", m.materials},
          {"thickness_mm", a.thickness_mm},
          {"velocity_mm_s", a.loading.velocity_mm_s},
          {"max_steps", a.loading.max_steps}};
}

void stopped_note(const sw::SweepResult& r, const fs::path& out, const std::string& command) {
  if (r.complete()) return;
  throw std::runtime_error(fmt::format(
      "{}: the sweep is incomplete ({} finished, {} failed, {} not run{}); rerun the same command "
      "with --resume to finish it (results so far are in {})",
      command, r.earlier + r.finished, r.failed, r.not_run, r.stopped ? ", stopped on request" : "",
      (out / "sweep.db").string()));
}

// --- variability -------------------------------------------------------------------------------

struct VariabilityArgs {
  CommonArgs common;
  SweepArgs sweep;
  int repeats = 7;
  double cov = -1.0;  // < 0: each mixture's aggregate, single-particle CoV of seed table 5.4
  std::string distribution;
  double lower_bound = 0.0;
  std::uint64_t seed = 1;
  std::string lab_csv;
};

// "FAMILY:name=value,..." of the strength multiplier (parameter names as in `mixlab fit --json`).
stats::Distribution parse_multiplier(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    throw std::invalid_argument(
        fmt::format("--distribution: '{}' is not FAMILY:name=value,...", text));
  const stats::Family family = stats::parse_family(text.substr(0, colon));
  std::vector<std::string> names;
  for (auto name : stats::parameter_names(family)) names.emplace_back(name);
  const KeyValues given = parse_key_values(
      "--distribution " + std::string(stats::to_string(family)), text.substr(colon + 1), names);
  std::vector<double> p;
  for (const auto& name : names) p.push_back(given.number(name));
  return stats::Distribution(family, p);
}

json distribution_json(const stats::Distribution& d) {
  json p = json::object();
  auto names = stats::parameter_names(d.family());
  for (std::size_t k = 0; k < names.size(); ++k) p[std::string(names[k])] = d.parameters()[k];
  return {{"family", stats::to_string(d.family())}, {"parameters", p}};
}

stats::Distribution distribution_from_json(const json& j) {
  const stats::Family f = stats::parse_family(j.at("family").get<std::string>());
  std::vector<double> p;
  for (auto name : stats::parameter_names(f))
    p.push_back(j.at("parameters").at(std::string(name)).get<double>());
  return stats::Distribution(f, p);
}

void check_variability_args(const VariabilityArgs& a) {
  check_common(a.common);
  if (a.repeats < 1)
    throw std::invalid_argument(fmt::format("--repeats is {}, but must be >= 1", a.repeats));
  if (!(a.cov >= 0.0 || a.cov == -1.0) || !std::isfinite(a.cov))
    throw std::invalid_argument(fmt::format("--cov is {}, but must be >= 0", a.cov));
}

// The strength multiplier of a mixture's AA bonds.
stats::Distribution multiplier_of(const Mixture& m, const VariabilityArgs& a) {
  if (!a.distribution.empty()) return parse_multiplier(a.distribution);
  double cov = a.cov;
  if (cov < 0.0) {
    const fs::path t54 = data_dir() / "seed-tables" / "table_5_4_single_particle_strength.csv";
    const std::string rock = m.aggregate.empty() ? "hard_limestone" : m.aggregate;
    const auto mean = find_table_value(t54, "aggregate", rock, "sample_mean");
    const auto sd = find_table_value(t54, "aggregate", rock, "sample_sd");
    if (!mean || !sd || !(*mean > 0.0))
      throw std::invalid_argument(
          fmt::format("variability: {} has no single-particle mean and sd in {}; give --cov", rock,
                      t54.string()));
    cov = *sd / *mean;
  }
  return stats::Distribution(stats::Family::normal, {1.0, std::max(cov, 1e-12)});
}

// The sweep's runs: per mixture one reference run and --repeats runs with drawn strengths.
std::vector<json> variability_configs(const std::vector<Mixture>& mixtures,
                                      const VariabilityArgs& a, const json& multipliers) {
  std::vector<json> configs;
  for (const auto& m : mixtures) {
    json ref = base_config("variability", m, a.common);
    ref["reference"] = true;  // the constant-strength run the scatter is read against
    configs.push_back(ref);
    for (int r = 0; r < a.repeats; ++r) {
      json c = base_config("variability", m, a.common);
      c["reference"] = false;
      c["multiplier"] = multipliers[m.label];
      c["lower_bound"] = a.lower_bound;
      c["repeat"] = r;
      c["seed"] = a.seed + static_cast<std::uint64_t>(r);
      configs.push_back(c);
    }
  }
  return configs;
}

// One variability run: the IDT with its AA bond strengths drawn (none for the reference).
json run_variability_config(const json& config, const sw::RunContext&) {
  std::size_t changed = 0;
  const lab::LabResult r = sweep_idt(config, [&](dem::Model& model) {
    if (config.at("reference").get<bool>()) return;
    stats::Engine engine(config.at("seed").get<std::uint64_t>());
    changed =
        an::draw_aggregate_bond_strengths(model, distribution_from_json(config.at("multiplier")),
                                          config.at("lower_bound").get<double>(), engine);
  });
  return json{{"strength_kPa", r.strength * 1e-3},
              {"peak_N", r.peak_load},
              {"steps", r.steps},
              {"outcome", lab::to_string(r.outcome)},
              {"aa_bonds_drawn", changed}};
}

struct LabStrengths {
  std::map<std::string, double> mean, sd;
};

// Lab means (and sd where known): --lab, a CSV with columns mixture, mean_kPa, sd_kPa (sd may be
// empty); without it, a default mixture's table 3.3 strength, and for a --mixture the hard
// limestone means of data/lab/idt_strength_hard_limestone.csv (table 3.3 too).
LabStrengths read_lab_strengths(const VariabilityArgs& a, const std::vector<Mixture>& mixtures) {
  const fs::path lab_file =
      a.lab_csv.empty() ? data_dir() / "lab/idt_strength_hard_limestone.csv" : fs::path(a.lab_csv);
  LabStrengths lab;
  if (a.lab_csv.empty())
    for (const auto& m : mixtures)
      if (m.lab_strength_kPa > 0.0) lab.mean[m.label] = m.lab_strength_kPa;
  if (!a.lab_csv.empty() || lab.mean.size() < mixtures.size()) {
    CsvColumnOptions by_mixture;
    by_mixture.group_column = "mixture";
    by_mixture.skip_missing = true;
    const CsvColumn means = read_csv_column(lab_file, "mean_kPa", by_mixture);
    for (std::size_t i = 0; i < means.values.size(); ++i)
      lab.mean[means.groups[i]] = means.values[i];
    // An sd column whose cells are all empty (the seed tabulates no lab scatter) means "not
    // known"; any other problem with it is bad input as usual.
    try {
      const CsvColumn sds = read_csv_column(lab_file, "sd_kPa", by_mixture);
      for (std::size_t i = 0; i < sds.values.size(); ++i) lab.sd[sds.groups[i]] = sds.values[i];
    } catch (const std::invalid_argument& e) {
      if (std::string(e.what()).find("has no values") == std::string::npos) throw;
    }
  }
  return lab;
}

struct VariabilityTables {
  CsvWriter runs_csv{
      {"mixture", "reference", "repeat", "seed", "strength_kPa", "peak_N", "outcome"}};
  CsvWriter sum_csv{{"mixture", "reference_strength_kPa", "n", "mean_kPa", "sd_kPa", "cov_pct",
                     "lab_mean_kPa", "lab_sd_kPa"}};
  json rows = json::array();
  Figure fig =
      make_figure("Mixture strength with variable aggregate bond strength (seed figure 3.10)",
                  "mixture", "IDT strength (kPa)");
};

// The runs and summary tables, their rows and the figure, from the sweep's results.
VariabilityTables variability_tables(const sw::Sweep& sweep, const sw::SweepResult& res,
                                     const std::vector<Mixture>& mixtures,
                                     const LabStrengths& lab) {
  VariabilityTables t;
  Series model_pts = make_series("model repeats", SeriesStyle::points);
  Series model_mean =
      make_series("model mean (sd in variability_summary.csv)", SeriesStyle::points);
  model_mean.color = "#d62728";
  Series lab_pts = make_series("lab mean (seed table 3.3, or --lab)", SeriesStyle::points);
  lab_pts.color = "#2ca02c";
  for (std::size_t mi = 0; mi < mixtures.size(); ++mi) {
    std::vector<double> s;
    double ref = 0.0;
    for (const auto& rec : res.runs) {
      const json c = sweep.config(rec.index);
      if (c["mixture"] != mixtures[mi].label) continue;
      const double v = rec.summary.at("strength_kPa").get<double>();
      t.runs_csv.cells(mixtures[mi].label, c["reference"].get<bool>() ? 1 : 0,
                       c.value("repeat", -1), c.value("seed", std::uint64_t{0}), csv_cell(v),
                       csv_cell(rec.summary.at("peak_N").get<double>()),
                       rec.summary.at("outcome").get<std::string>());
      if (c["reference"].get<bool>()) {
        ref = v;
      } else {
        s.push_back(v);
        model_pts.x.push_back(static_cast<double>(mi + 1));
        model_pts.y.push_back(v);
      }
    }
    const an::MeanSd ms = an::mean_sd(s);
    model_mean.x.push_back(static_cast<double>(mi + 1)), model_mean.y.push_back(ms.mean);
    const auto lm = lab.mean.find(mixtures[mi].label);
    const auto ls = lab.sd.find(mixtures[mi].label);
    t.sum_csv.cells(mixtures[mi].label, csv_cell(ref), ms.n, csv_cell(ms.mean), csv_cell(ms.sd),
                    csv_cell(100.0 * ms.sd / ms.mean),
                    lm == lab.mean.end() ? "" : csv_cell(lm->second),
                    ls == lab.sd.end() ? "" : csv_cell(ls->second));
    json row{{"mixture", mixtures[mi].label},
             {"reference_strength_kPa", ref},
             {"n", ms.n},
             {"mean_kPa", ms.mean},
             {"sd_kPa", ms.sd},
             {"cov_pct", 100.0 * ms.sd / ms.mean},
             {"lab_mean_kPa", lm == lab.mean.end() ? json(nullptr) : json(lm->second)},
             {"lab_sd_kPa", ls == lab.sd.end() ? json(nullptr) : json(ls->second)}};
    if (lm != lab.mean.end()) {
      lab_pts.x.push_back(static_cast<double>(mi + 1) + 0.15), lab_pts.y.push_back(lm->second);
    }
    t.rows.push_back(row);
  }
  Figure& fig = t.fig;
  fig.series = {model_pts, model_mean};
  if (!lab_pts.x.empty()) fig.series.push_back(lab_pts);
  fig.x_min = 0.5, fig.x_max = static_cast<double>(mixtures.size()) + 0.5, fig.y_min = 0.0;
  for (std::size_t mi = 0; mi < mixtures.size(); ++mi)
    fig.x_tic_labels.emplace_back(static_cast<double>(mi + 1), mixtures[mi].label);
  return t;
}

// Writes the tables, the figure and run.json; returns the summary.
json write_variability(const fs::path& out, const VariabilityTables& t, const json& multipliers,
                       const json& description) {
  write_file_atomic(out / "variability_runs.csv", t.runs_csv.text());
  write_file_atomic(out / "variability_summary.csv", t.sum_csv.text());
  render_figure(t.fig, out / "variability");
  json summary{
      {"mixtures", t.rows},
      {"multiplier", multipliers},
      {"note",
       "AA bond strengths (normal and shear) x one draw per bond, truncated below at lower_bound"},
      {"files",
       {"variability_runs.csv", "variability_summary.csv", "variability.svg", "sweep.db"}}};
  json run_doc = run_info(description);
  run_doc["summary"] = summary;
  write_file_atomic(out / "run.json", to_json_text(run_doc));
  return summary;
}

void print_variability(const CommonArgs& a, const json& summary, const fs::path& out) {
  if (a.json) {
    fmt::print("{}", to_json_text(summary));
    return;
  }
  for (const auto& r : summary["mixtures"])
    fmt::print("{:<14} reference {:7.1f} kPa   mean {:7.1f} kPa  sd {:6.1f} kPa (n = {})\n",
               r["mixture"].get<std::string>(), r["reference_strength_kPa"].get<double>(),
               r["mean_kPa"].get<double>(), r["sd_kPa"].get<double>(), r["n"].get<std::size_t>());
  fmt::print("written to {}\n", out.string());
}

void run_variability(const VariabilityArgs& a) {
  check_variability_args(a);
  std::vector<std::string> left_out;
  const auto mixtures = resolve_mixtures(a.common, left_out);
  json multipliers = json::object();  // checked before the output folder is made
  for (const auto& m : mixtures) multipliers[m.label] = distribution_json(multiplier_of(m, a));
  check_count(fmt::format("variability: {} mixtures x ({} --repeats + 1 reference)",
                          mixtures.size(), a.repeats),
              static_cast<double>(mixtures.size()) * (a.repeats + 1.0), kMaxSweepRuns, "runs",
              "each run is a DEM IDT test");
  // Checked before any work; a failed run's files are removed again, but a sweep's database is
  // kept for --resume (appkit/output_folder.h).
  OutputFolder folder(out_dir(a.common, "variability"));
  folder.keep_on_failure({"sweep.db*"});
  const fs::path& out = folder.path();
  note_left_out(a.common, left_out);

  json description{{"command", "variability"}, {"repeats", a.repeats}, {"multiplier", multipliers}};
  const sw::Sweep sweep("variability", variability_configs(mixtures, a, multipliers), description);
  note(a.common, fmt::format("variability: {} runs ({} mixtures x ({} repeats + 1 reference))",
                             sweep.size(), mixtures.size(), a.repeats));
  const sw::SweepResult res =
      execute_sweep(sweep, run_variability_config, out, a.sweep, a.common.quiet);
  if (!res.coordinator) return;
  stopped_note(res, out, "variability");

  const LabStrengths lab = read_lab_strengths(a, mixtures);
  const VariabilityTables t = variability_tables(sweep, res, mixtures, lab);
  const json summary = write_variability(out, t, multipliers, description);
  print_variability(a.common, summary, out);
}

// --- blend -------------------------------------------------------------------------------------

struct BlendArgs {
  CommonArgs common;
  SweepArgs sweep;
  std::string seed_table = "4.1";  // the seed's study that sets the defaults below
  std::string soft_materials;      // empty: 4.2's soft limestone, or the ratios
  std::string ratios;              // empty: table 4.1's 1.70,2.13
  std::string percents;            // empty: 0:100:20 (table 4.1), 0:100:25 (table 4.2)
  int repeats = 3;
  std::uint64_t seed = 1;
  double central_radius_mm = 25.0;
  double picture_percent = 50.0;
  std::string chart_ratios;
  std::string chart_mixture;
  int chart_repeats = 3;
  std::string lab_csv;
};

// "a,b,c" or "FROM:TO:STEP", at most 10,000 values (--percents, --ratios, --chart-ratios).
std::vector<double> parse_numbers(const std::string& option, const std::string& text) {
  return parse_number_steps(option, text, 10000);
}

struct SoftSpec {
  double normal_factor = 1.0, shear_factor = 1.0;
  json description;
};

// The soft aggregate as factors on the hard one's AA bond strengths: from a soft preset (its AA
// strengths over the hard preset's, both as written: the same resolution conversion applies to
// both; ratio <= 0) or from a hard/soft strength ratio R > 0 (factors 1/R).
SoftSpec soft_spec(const BlendArgs& a, const std::string& hard_materials, double ratio) {
  SoftSpec s;
  if (ratio <= 0.0) {
    const dem::Materials hard = dem::load_materials(hard_materials);
    const dem::Materials soft =
        dem::load_materials(resolve_materials(a.soft_materials, a.common.pixel_mm).string());
    const auto& h = hard.contacts[dem::ContactType::aggregate_aggregate];
    const auto& w = soft.contacts[dem::ContactType::aggregate_aggregate];
    if (!(h.bond_normal > 0.0 && h.bond_shear > 0.0))
      throw std::invalid_argument(
          fmt::format("--materials {}: contact.AA bond strengths must be > 0", hard_materials));
    s.normal_factor = w.bond_normal / h.bond_normal;
    s.shear_factor = w.bond_shear / h.bond_shear;
    s.description = {{"source", "preset"}, {"soft_materials", a.soft_materials}};
  } else {
    if (!(ratio > 0.0) || !std::isfinite(ratio))
      throw std::invalid_argument(fmt::format("--ratio is {}, but must be > 0", ratio));
    s.normal_factor = s.shear_factor = 1.0 / ratio;
    s.description = {{"source", "ratio"},
                     {"note",
                      "soft aggregate = the hard preset's AA bond strengths / ratio (no calibrated "
                      "soft preset given)"}};
  }
  s.description["hard_to_soft_ratio_normal"] = 1.0 / s.normal_factor;
  s.description["normal_factor"] = s.normal_factor;
  s.description["shear_factor"] = s.shear_factor;
  return s;
}

struct BlendPick {
  LabSetup setup;
  std::vector<std::int32_t> grains, soft;
};

BlendPick blend_pick(const json& config) {
  BlendPick b{prepare_lab(config.at("specimen").get<std::string>(),
                          config.at("materials").get<std::string>(), lab::LabTest::idt,
                          config.at("thickness_mm").get<double>(), 1.0),
              {},
              {}};
  b.grains = an::grain_ids(b.setup.model);
  stats::Engine engine(config.at("seed").get<std::uint64_t>());
  b.soft = an::choose_soft_grains(b.grains, config.at("soft_percent").get<double>(), engine);
  return b;
}

json blend_run(const json& config, const sw::RunContext&) {
  BlendPick b = blend_pick(config);
  const std::size_t softened =
      an::soften_grains(b.setup.model, b.soft, config.at("soft_normal_factor").get<double>(),
                        config.at("soft_shear_factor").get<double>());
  const double central = an::central_soft_share(
      b.setup.model, b.soft, config.at("central_radius_mm").get<double>() * 1e-3);
  const double area = an::soft_area_share(b.setup.model, b.soft);
  lab::add_loading_walls(b.setup.model, lab::LabTest::idt, b.setup.materials);
  const lab::LabResult r = lab::run_lab_test(
      b.setup.model, lab::LabTest::idt, b.setup.specimen.size_m, b.setup.specimen.width_m,
      lab_options(config.at("velocity_mm_s").get<double>(),
                  config.at("max_steps").get<std::size_t>(), false, 1));
  return json{{"strength_kPa", r.strength * 1e-3},
              {"peak_N", r.peak_load},
              {"steps", r.steps},
              {"outcome", lab::to_string(r.outcome)},
              {"grains", b.grains.size()},
              {"soft_grains", b.soft.size()},
              {"soft_area_share", area},
              {"central_soft_share", central},
              {"aa_bonds_softened", softened}};
}

void write_blend_picture(const fs::path& path, const json& config, const std::string& title) {
  BlendPick b = blend_pick(config);
  Svg svg(half_extent(b.setup.model), 700);
  // matrix light, so the grains stand out
  for (const auto& d : b.setup.model.disks)
    if (d.grain < 0) svg.square(d.position.x, d.position.y, 2 * d.radius, "#f2f2f2");
  draw_aggregate(svg, b.setup.model, [&](std::int32_t g) {
    return std::binary_search(b.soft.begin(), b.soft.end(), g) ? std::string("#e6891f")
                                                               : std::string("#5a5a5a");
  });
  svg.label(10, 20, title);
  svg.label(10, 40, "hard aggregate (dark grey), soft aggregate (orange), matrix (light)");
  write_file_atomic(path, svg.finish());
}

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() < 3) return 0.0;
  const auto mx = an::mean_sd(x).mean, my = an::mean_sd(y).mean;
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx),
        syy += (y[i] - my) * (y[i] - my);
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}

// Linear interpolation of y(x) at xq (x ascending), or nullopt outside [x0, xn].
std::optional<double> interpolate(const std::vector<double>& x, const std::vector<double>& y,
                                  double xq) {
  for (std::size_t k = 0; k + 1 < x.size(); ++k)
    if (xq >= x[k] && xq <= x[k + 1])
      return y[k] + (xq - x[k]) / (x[k + 1] - x[k]) * (y[k + 1] - y[k]);
  if (x.size() == 1 && xq == x[0]) return y[0];
  return std::nullopt;
}

// The seed's blend studies as defaults (docs/analyses.md): table 4.1, the model's hard/soft AA
// strength ratios 1.70 and 2.13 at 20-80 % soft in the default mixtures; table 4.2, the lab's
// soft limestone into sandstone at 0-100 % in steps of 25, with both aggregates' presets.
BlendArgs with_seed_table(BlendArgs a) {
  if (a.seed_table == "4.1") {
    if (a.percents.empty()) a.percents = "0:100:20";
    if (a.ratios.empty() && a.soft_materials.empty()) a.ratios = "1.70,2.13";
  } else if (a.seed_table == "4.2") {
    if (a.percents.empty()) a.percents = "0:100:25";
    if (a.soft_materials.empty() && a.ratios.empty())
      a.soft_materials = a.common.convention == "cores"
                             ? "aggregate-soft_limestone"
                             : "aggregate-soft_limestone-" + a.common.convention;
    if (a.common.mixtures.empty() && a.common.materials.empty() && a.common.aggregates.empty())
      a.common.aggregates = "sandstone";
  } else {
    throw std::invalid_argument(
        fmt::format("--seed-table is '{}', but must be 4.1 or 4.2", a.seed_table));
  }
  if (!a.ratios.empty() && !a.soft_materials.empty())
    throw std::invalid_argument(
        "--ratios and --soft-materials are two ways to give the soft "
        "aggregate; give one");
  return a;
}

void check_blend_args(const BlendArgs& a) {
  check_common(a.common);
  if (a.repeats < 1)
    throw std::invalid_argument(fmt::format("--repeats is {}, but must be >= 1", a.repeats));
  if (a.chart_repeats < 1)
    throw std::invalid_argument(
        fmt::format("--chart-repeats is {}, but must be >= 1", a.chart_repeats));
  if (!(a.central_radius_mm > 0.0))
    throw std::invalid_argument(
        fmt::format("--central-radius-mm is {}, but must be > 0", a.central_radius_mm));
}

// --percents, sorted, without repeats and with 0 (the reference of every reduction).
std::vector<double> blend_percents(const BlendArgs& a) {
  std::vector<double> percents = parse_numbers("--percents", a.percents);
  std::sort(percents.begin(), percents.end());
  percents.erase(std::unique(percents.begin(), percents.end()), percents.end());
  for (double p : percents)
    if (!(p >= 0.0 && p <= 100.0))
      throw std::invalid_argument(fmt::format("--percents: {} is not in [0, 100]", p));
  if (percents.front() != 0.0)
    percents.insert(percents.begin(), 0.0);  // the reference of every reduction
  return percents;
}

// Refuses a value of `option` (a list of ratios) that is not > 0 or is given twice.
void check_ratio_list(const std::string& option, const std::vector<double>& ratios) {
  for (std::size_t i = 0; i < ratios.size(); ++i) {
    if (!(ratios[i] > 0.0))
      throw std::invalid_argument(fmt::format("{}: {} is not > 0", option, ratios[i]));
    for (std::size_t k = 0; k < i; ++k)
      if (ratios[k] == ratios[i])
        throw std::invalid_argument(fmt::format("{}: {} is given twice", option, ratios[i]));
  }
}

// --chart-ratios (`given`: the options as given, before --seed-table's defaults).
std::vector<double> blend_chart_ratios(const BlendArgs& a, const BlendArgs& given) {
  const std::vector<double> chart_ratios = a.chart_ratios.empty()
                                               ? std::vector<double>{}
                                               : parse_numbers("--chart-ratios", a.chart_ratios);
  if (!a.chart_ratios.empty() && !a.soft_materials.empty())
    throw std::invalid_argument(fmt::format(
        "--chart-ratios sweeps hard/soft ratios, so it cannot be combined with {}",
        given.soft_materials.empty() ? "--seed-table 4.2 (a soft preset)" : "--soft-materials"));
  check_ratio_list("--chart-ratios", chart_ratios);
  return chart_ratios;
}

// --ratios; {0} without it: the soft aggregate is --soft-materials (soft_spec).
std::vector<double> blend_ratios(const BlendArgs& a) {
  const std::vector<double> ratios =
      a.ratios.empty() ? std::vector<double>{0.0} : parse_numbers("--ratios", a.ratios);
  if (!a.ratios.empty()) check_ratio_list("--ratios", ratios);
  return ratios;
}

// A soft aggregate of the main study for one mixture.
struct BlendVariant {
  const Mixture* mixture;
  SoftSpec soft;
  std::string label;  // the mixture's label, with "-r<ratio>" when it has several ratios
};

// Per (study, ratio, mixture, percentage): strengths.
struct BlendKey {
  std::string study, mixture;
  double factor, percent;
  bool operator<(const BlendKey& o) const {
    return std::tie(study, mixture, factor, percent) <
           std::tie(o.study, o.mixture, o.factor, o.percent);
  }
};

// Mean / sd / reduction per percentage (table 4.1, figures 4.5 to 4.8) and segregation (4.9).
struct BlendSummary {
  CsvWriter sum_csv{{"mixture", "soft_pct", "n", "mean_kPa", "sd_kPa", "reduction_pct"}};
  Figure fig = make_figure("Blend strength against soft aggregate", "soft aggregate (% of grains)",
                           "IDT strength (kPa)");
  Figure seg_fig =
      make_figure("Segregation: strength against soft aggregate near the centre (seed figure 4.9)",
                  "central soft share - overall soft share", "strength / mean at its percentage");
  json rows = json::object();
  json seg_json = json::object();
  std::map<std::string, std::pair<std::vector<double>, std::vector<double>>>
      curve;  // mixture: p, mean
  CsvWriter seg_csv{
      {"mixture", "soft_pct", "central_minus_overall_soft_share", "strength_over_mean"}};
};

// Lab comparison (table 4.2).
struct BlendLabComparison {
  fs::path lab_file;
  CsvWriter cmp_csv{{"mixture", "soft_pct", "lab_change_pct", "model_change_pct"}};
  Figure cmp_fig =
      make_figure("Change in IDT strength against the 0 % blend: lab (table 4.2) and model",
                  "soft aggregate (%)", "change (%)");
  json cmp_json = json::object();
};

// mixlab blend after its options are checked: the study's variants, its sweep's results, and
// the tables, figures and JSON made from them. Holds pointers into `mixtures`: not copied.
struct BlendRun {
  const BlendArgs& a;
  std::vector<double> percents, chart_ratios;
  std::vector<Mixture> mixtures;
  std::vector<double> ratios;
  std::vector<BlendVariant> variants;
  std::map<std::string, double> reference_factor;
  std::string chart_mixture;
  const Mixture* chart_m = nullptr;  // null when chart_mixture is none of the mixtures
  json softs = json::array();
  std::map<BlendKey, std::vector<double>> strengths;
  std::map<BlendKey, std::vector<std::pair<double, double>>>
      segregation;  // (central - area share, strength)
  CsvWriter runs_csv{{"study", "mixture", "hard_to_soft_ratio", "soft_pct", "repeat", "seed",
                      "strength_kPa", "peak_N", "grains", "soft_grains", "soft_area_share",
                      "central_soft_share", "outcome"}};

  BlendRun(const BlendArgs& args, const BlendArgs& given, std::vector<std::string>& left_out)
      : a(args),
        percents(blend_percents(args)),
        chart_ratios(blend_chart_ratios(args, given)),
        mixtures(resolve_mixtures(args.common, left_out)),
        ratios(blend_ratios(args)) {}  // in this order: the order of their checks
  BlendRun(const BlendRun&) = delete;
  BlendRun& operator=(const BlendRun&) = delete;

  void check_run_count() const;
  void make_variants();
  void find_chart_mixture();
  bool main_factor(const std::string& mixture, double factor) const;
  std::vector<json> configs();
  json description() const;
  void collect(const sw::Sweep& sweep, const sw::SweepResult& res);
  const std::vector<double>& strengths_at(const std::string& study, const std::string& mixture,
                                          double factor, double p) const;
  double reference(const std::string& mixture) const;
  BlendSummary summarise() const;
  std::string table_4_1() const;
  BlendLabComparison compare_lab(const BlendSummary& s) const;
  json chart(const fs::path& out) const;
  json write_files(const fs::path& out, const BlendSummary& s, const std::string& t41,
                   const BlendLabComparison& cmp, const json& chart_json, const sw::Sweep& sweep,
                   const sw::SweepResult& res) const;
  void print(const json& summary, const BlendSummary& s, const fs::path& out) const;
};

void BlendRun::check_run_count() const {
  check_count(fmt::format("blend: {} mixtures x {} soft aggregates x {} --percents x {} --repeats "
                          "(+ {} --chart-ratios x {} --chart-repeats)",
                          mixtures.size(), ratios.size(), percents.size(), a.repeats,
                          chart_ratios.size(), a.chart_repeats),
              static_cast<double>(percents.size()) *
                  (static_cast<double>(mixtures.size() * ratios.size()) * a.repeats +
                   static_cast<double>(chart_ratios.size()) * a.chart_repeats),
              kMaxSweepRuns, "runs", "each run is a DEM IDT test");
}

// The soft aggregates of the main study, per mixture: one per ratio, or the soft preset against
// that mixture's own (hard) preset. A mixture's first variant holds its 0 % reference.
void BlendRun::make_variants() {
  for (const auto& m : mixtures)
    for (double ratio : ratios) {
      BlendVariant v{&m, soft_spec(a, m.materials, ratio), m.label};
      if (ratios.size() > 1) v.label += fmt::format("-r{:g}", ratio);
      reference_factor.emplace(m.label, v.soft.normal_factor);
      variants.push_back(v);
    }
}

void BlendRun::find_chart_mixture() {
  chart_mixture = a.chart_mixture.empty() ? mixtures.front().label : a.chart_mixture;
  const auto it = std::find_if(mixtures.begin(), mixtures.end(),
                               [&](const Mixture& m) { return m.label == chart_mixture; });
  if (!chart_ratios.empty() && it == mixtures.end())
    throw std::invalid_argument(
        fmt::format("--chart-mixture '{}' is not one of the mixtures", chart_mixture));
  chart_m = it == mixtures.end() ? nullptr : &*it;
}

// The main study's factors of the chart mixture (the chart reuses those runs).
bool BlendRun::main_factor(const std::string& mixture, double factor) const {
  return std::any_of(variants.begin(), variants.end(), [&](const BlendVariant& v) {
    return v.mixture->label == mixture && v.soft.normal_factor == factor;
  });
}

// Jobs. Repeat r draws its soft grains with seed + r: a partial Fisher-Yates shuffle whose first
// s picks are the soft grains, so with the same seed the soft set at a lower percentage is a
// subset of the one at a higher percentage (common random numbers: the curve of one repeat is
// smooth). 0 % and 100 % have a single possible blend, so they run once. Fills `softs`.
std::vector<json> BlendRun::configs() {
  std::vector<json> configs;
  auto add_jobs = [&](const std::string& study, const Mixture& m, const SoftSpec& soft, int repeats,
                      bool with_zero) {
    for (double p : percents) {
      if (p == 0.0 && !with_zero) continue;
      const int n = (p == 0.0 || p == 100.0) ? 1 : repeats;
      for (int r = 0; r < n; ++r) {
        json c = base_config("blend", m, a.common);
        c["study"] = study;
        c["soft_percent"] = p;
        c["repeat"] = r;
        c["seed"] = a.seed + static_cast<std::uint64_t>(r);
        c["soft_normal_factor"] = soft.normal_factor;
        c["soft_shear_factor"] = soft.shear_factor;
        c["central_radius_mm"] = a.central_radius_mm;
        configs.push_back(c);
      }
    }
  };
  for (const auto& v : variants) {
    add_jobs("main", *v.mixture, v.soft, a.repeats,
             reference_factor.at(v.mixture->label) == v.soft.normal_factor);
    softs.push_back({{"mixture", v.label}, {"soft", v.soft.description}});
  }
  for (double ratio : chart_ratios) {
    const SoftSpec soft = soft_spec(a, chart_m->materials, ratio);
    if (main_factor(chart_mixture, soft.normal_factor)) continue;  // the main study has it
    add_jobs("chart", *chart_m, soft, a.chart_repeats, false);
  }
  return configs;
}

json BlendRun::description() const {
  return {{"command", "blend"},
          {"seed_table", a.seed_table},
          {"percents", percents},
          {"repeats", a.repeats},
          {"seed", a.seed},
          {"soft", softs},
          {"chart_ratios", chart_ratios},
          {"chart_mixture", chart_mixture},
          {"chart_repeats", a.chart_repeats}};
}

// The sweep's strengths and segregation per key, and blend_runs.csv.
void BlendRun::collect(const sw::Sweep& sweep, const sw::SweepResult& res) {
  for (const auto& rec : res.runs) {
    const json& c = sweep.config(rec.index);
    const json& s = rec.summary;
    const BlendKey k{c["study"], c["mixture"], c["soft_normal_factor"], c["soft_percent"]};
    strengths[k].push_back(s["strength_kPa"].get<double>());
    segregation[k].emplace_back(
        s["central_soft_share"].get<double>() - s["soft_area_share"].get<double>(),
        s["strength_kPa"].get<double>());
    runs_csv.cells(
        k.study, k.mixture, csv_cell(1.0 / k.factor), csv_cell(k.percent), c["repeat"].get<int>(),
        c["seed"].get<std::uint64_t>(), csv_cell(s["strength_kPa"].get<double>()),
        csv_cell(s["peak_N"].get<double>()), s["grains"].get<std::size_t>(),
        s["soft_grains"].get<std::size_t>(), csv_cell(s["soft_area_share"].get<double>()),
        csv_cell(s["central_soft_share"].get<double>()), s["outcome"].get<std::string>());
  }
}

// A variant's strengths at p; 0 % is the mixture's one reference.
const std::vector<double>& BlendRun::strengths_at(const std::string& study,
                                                  const std::string& mixture, double factor,
                                                  double p) const {
  return p == 0.0 ? strengths.at(BlendKey{"main", mixture, reference_factor.at(mixture), 0.0})
                  : strengths.at(BlendKey{study, mixture, factor, p});
}

double BlendRun::reference(const std::string& mixture) const {
  return an::mean_sd(strengths_at("main", mixture, 0.0, 0.0)).mean;
}

BlendSummary BlendRun::summarise() const {
  BlendSummary t;
  for (const auto& v : variants) {
    const Mixture& m = *v.mixture;
    const double ref = reference(m.label);
    Series s = make_series(v.label, SeriesStyle::line);
    Series lo = make_series("", SeriesStyle::band);
    Series pts = make_series(v.label, SeriesStyle::points);
    std::vector<double> sx, sy;
    for (double p : percents) {
      const BlendKey k{"main", m.label, v.soft.normal_factor, p};
      const an::MeanSd ms = an::mean_sd(strengths_at("main", m.label, v.soft.normal_factor, p));
      const double red = an::reduction_percent(ms.mean, ref);
      t.sum_csv.cells(v.label, csv_cell(p), ms.n, csv_cell(ms.mean), csv_cell(ms.sd),
                      csv_cell(red));
      t.rows[v.label].push_back({{"soft_pct", p},
                                 {"n", ms.n},
                                 {"mean_kPa", ms.mean},
                                 {"sd_kPa", ms.sd},
                                 {"reduction_pct", red}});
      s.x.push_back(p), s.y.push_back(ms.mean);
      lo.x.push_back(p), lo.y.push_back(ms.mean + ms.sd), lo.y_low.push_back(ms.mean - ms.sd);
      t.curve[v.label].first.push_back(p), t.curve[v.label].second.push_back(ms.mean);
      if (p > 0.0 && p < 100.0)
        for (const auto& [dx, strength] : segregation.at(k)) {
          sx.push_back(dx), sy.push_back(strength / ms.mean);
          t.seg_csv.cells(v.label, csv_cell(p), csv_cell(dx), csv_cell(strength / ms.mean));
        }
    }
    t.fig.series.push_back(lo);
    t.fig.series.push_back(s);
    pts.x = sx, pts.y = sy;
    if (!sx.empty()) t.seg_fig.series.push_back(pts);  // only 0 % and 100 %: no blended run
    t.seg_json[v.label] = {{"pearson_r", pearson(sx, sy)}, {"runs", sx.size()}};
  }
  t.fig.y_min = 0.0;
  return t;
}

// Table 4.1 layout: reduction per soft percentage and ratio, one column per mixture (empty
// where a mixture has no soft aggregate of that ratio).
std::string BlendRun::table_4_1() const {
  std::string t41 = "soft_pct,hard_to_soft_ratio";
  for (const auto& m : mixtures) t41 += "," + m.label;
  t41 += "\n";
  for (double p : percents) {
    if (p == 0.0) continue;
    for (std::size_t r = 0; r < ratios.size(); ++r) {
      t41 += fmt::format("{},{}", csv_cell(p),
                         ratios[r] > 0.0 ? csv_cell(ratios[r]) : std::string("preset"));
      for (const auto& m : mixtures) {
        const auto v = std::find_if(variants.begin(), variants.end(),
                                    [&](const BlendVariant& x) { return x.mixture == &m; }) +
                       static_cast<std::ptrdiff_t>(r);
        t41 += ',';
        t41 += csv_cell(an::reduction_percent(
            an::mean_sd(strengths_at("main", m.label, v->soft.normal_factor, p)).mean,
            reference(m.label)));
      }
      t41 += "\n";
    }
  }
  return t41;
}

// Lab comparison (table 4.2): percent change against the 0 % blend, model interpolated to the
// lab's percentages.
BlendLabComparison BlendRun::compare_lab(const BlendSummary& s) const {
  BlendLabComparison c;
  c.lab_file = a.lab_csv.empty() ? data_dir() / "seed-tables/table_4_2_lab_blend_idt_psi.csv"
                                 : fs::path(a.lab_csv);
  const fs::path& lab_file = c.lab_file;
  const auto header = read_csv_header(lab_file);
  for (const auto& v : variants) {
    const Mixture& m = *v.mixture;
    std::string column;
    for (const auto& h : header)
      if (to_lower(h) == to_lower(m.gradation.empty() ? m.label : m.gradation)) column = h;
    if (column.empty()) continue;
    const CsvColumn pct = read_csv_column(lab_file, "soft_pct");
    const CsvColumn val = read_csv_column(lab_file, column);
    double lab0 = 0.0;
    for (std::size_t i = 0; i < pct.values.size(); ++i)
      if (pct.values[i] == 0.0) lab0 = val.values[i];
    if (!(lab0 > 0.0)) continue;
    Series ls = make_series(v.label + " lab", SeriesStyle::points);
    Series ms = make_series(v.label + " model", SeriesStyle::line);
    const auto& curve = s.curve.at(v.label);
    for (std::size_t i = 0; i < pct.values.size(); ++i) {
      const double lab_change = an::percent_change(val.values[i], lab0);
      const auto model = interpolate(curve.first, curve.second, pct.values[i]);
      const std::optional<double> model_change =
          model ? std::optional<double>(an::percent_change(*model, reference(m.label)))
                : std::nullopt;
      c.cmp_csv.cells(v.label, csv_cell(pct.values[i]), csv_cell(lab_change),
                      model_change ? csv_cell(*model_change) : std::string());
      c.cmp_json[v.label].push_back(
          {{"soft_pct", pct.values[i]},
           {"lab_change_pct", lab_change},
           {"model_change_pct", model_change ? json(*model_change) : json(nullptr)}});
      ls.x.push_back(pct.values[i]), ls.y.push_back(lab_change);
      if (model_change) ms.x.push_back(pct.values[i]), ms.y.push_back(*model_change);
    }
    c.cmp_fig.series.push_back(ls);
    c.cmp_fig.series.push_back(ms);
  }
  return c;
}

// Blending chart (figure 4.21): reduction over soft percentage x hard/soft ratio, drawn as
// iso-reduction lines (the soft percentage at which each ratio's mean curve first reaches the
// level, first_crossing). Writes blend_chart.csv and .svg; returns the chart's JSON (null without
// --chart-ratios).
json BlendRun::chart(const fs::path& out) const {
  json chart_json = nullptr;
  CsvWriter chart_csv{{"hard_to_soft_ratio", "soft_pct", "n", "mean_kPa", "reduction_pct"}};
  if (chart_ratios.empty()) return chart_json;
  std::vector<double> factors;
  for (const auto& [k, v] : strengths)
    if (k.mixture == chart_mixture && (k.study == "chart" || k.study == "main"))
      factors.push_back(k.factor);
  std::sort(factors.begin(), factors.end());
  factors.erase(std::unique(factors.begin(), factors.end()), factors.end());
  std::sort(factors.begin(), factors.end(), [](double x, double y) { return 1 / x < 1 / y; });
  const double ref = reference(chart_mixture);
  std::map<double, std::pair<std::vector<double>, std::vector<double>>>
      by_ratio;  // ratio: p, reduction
  for (double f : factors) {
    const std::string study = main_factor(chart_mixture, f) ? "main" : "chart";
    for (double p : percents) {
      const std::vector<double>& v = strengths_at(study, chart_mixture, f, p);
      const an::MeanSd ms = an::mean_sd(v);
      const double red = an::reduction_percent(ms.mean, ref);
      chart_csv.cells(csv_cell(1.0 / f), csv_cell(p), ms.n, csv_cell(ms.mean), csv_cell(red));
      by_ratio[1.0 / f].first.push_back(p), by_ratio[1.0 / f].second.push_back(red);
    }
  }
  Figure chart = make_figure(
      fmt::format("Blending chart ({}): iso-lines of strength reduction (seed figure 4.21)",
                  chart_mixture),
      "soft aggregate (%)", "hard/soft strength ratio");
  chart_json = json::object();
  for (double level : {5.0, 10.0, 20.0, 30.0, 40.0, 50.0}) {
    Series iso = make_series(fmt::format("{:g} % reduction", level), SeriesStyle::line);
    for (const auto& [ratio, pr] : by_ratio) {
      const auto p = an::first_crossing(pr.first, pr.second, level);
      if (p) iso.x.push_back(*p), iso.y.push_back(ratio);
      chart_json[fmt::format("{:g}", level)].push_back(
          {{"ratio", ratio}, {"soft_pct", p ? json(*p) : json(nullptr)}});
    }
    if (iso.x.size() >= 1) chart.series.push_back(iso);
  }
  chart.x_min = 0.0, chart.x_max = 100.0;
  write_file_atomic(out / "blend_chart.csv", chart_csv.text());
  if (!chart.series.empty()) render_figure(chart, out / "blend_chart");
  return chart_json;
}

// Writes the pictures, tables, figures and run.json; returns the summary.
json BlendRun::write_files(const fs::path& out, const BlendSummary& s, const std::string& t41,
                           const BlendLabComparison& cmp, const json& chart_json,
                           const sw::Sweep& sweep, const sw::SweepResult& res) const {
  for (const auto& m : mixtures) {
    json c = base_config("blend", m, a.common);
    c["soft_percent"] = a.picture_percent;
    c["seed"] = a.seed;
    write_blend_picture(
        out / fmt::format("blend_{}_{:g}pct.svg", m.label, a.picture_percent), c,
        fmt::format("{}: {:g} % soft grains (seed {})", m.label, a.picture_percent, a.seed));
  }
  write_file_atomic(out / "blend_runs.csv", runs_csv.text());
  write_file_atomic(out / "blend_summary.csv", s.sum_csv.text());
  write_file_atomic(out / "strength_reduction_table_4_1.csv", t41);
  write_file_atomic(out / "segregation.csv", s.seg_csv.text());
  write_file_atomic(out / "lab_comparison_table_4_2.csv", cmp.cmp_csv.text());
  render_figure(s.fig, out / "blend_strength");
  // A figure without a point is not drawn (gnuplot refuses an empty range) and not listed.
  json files{"blend_runs.csv",
             "blend_summary.csv",
             "strength_reduction_table_4_1.csv",
             "segregation.csv",
             "lab_comparison_table_4_2.csv",
             "blend_strength.svg",
             "sweep.db"};
  if (!s.seg_fig.series.empty()) {
    render_figure(s.seg_fig, out / "segregation");
    files.push_back("segregation.svg");
  }
  if (!cmp.cmp_fig.series.empty()) {
    render_figure(cmp.cmp_fig, out / "lab_comparison");
    files.push_back("lab_comparison.svg");
  }
  json summary{{"seed_table", a.seed_table},
               {"soft", softs},
               {"runs", sweep.size()},
               {"earlier_runs", res.earlier},
               {"mixtures", s.rows},
               {"segregation", s.seg_json},
               {"lab_comparison", cmp.cmp_json},
               {"lab_file", cmp.lab_file.string()},
               {"blend_chart", chart_json},
               {"files", files}};
  json run_doc = run_info(description());
  run_doc["summary"] = summary;
  write_file_atomic(out / "run.json", to_json_text(run_doc));
  return summary;
}

void BlendRun::print(const json& summary, const BlendSummary& s, const fs::path& out) const {
  if (a.common.json) {
    fmt::print("{}", to_json_text(summary));
    return;
  }
  fmt::print("strength reduction (%) against 0 % soft (seed table {} study):\n", a.seed_table);
  fmt::print("{:>8}", "soft_%");
  for (const auto& v : variants) fmt::print(" {:>18}", v.label);
  fmt::print("\n");
  for (std::size_t i = 0; i < percents.size(); ++i) {
    fmt::print("{:8g}", percents[i]);
    for (const auto& v : variants)
      fmt::print(" {:18.1f}", s.rows[v.label][i]["reduction_pct"].get<double>());
    fmt::print("\n");
  }
  fmt::print("written to {}\n", out.string());
}

void run_blend(const BlendArgs& given) {
  const BlendArgs a = with_seed_table(given);
  check_blend_args(a);
  std::vector<std::string> left_out;
  BlendRun b(a, given, left_out);
  b.check_run_count();
  b.make_variants();
  // Checked before any work; a failed run's files are removed again, but a sweep's database is
  // kept for --resume (appkit/output_folder.h).
  OutputFolder folder(out_dir(a.common, "blend"));
  folder.keep_on_failure({"sweep.db*"});
  const fs::path& out = folder.path();
  note_left_out(a.common, left_out);
  b.find_chart_mixture();

  const std::vector<json> configs = b.configs();
  const sw::Sweep sweep("blend", configs, b.description());
  note(a.common,
       fmt::format("blend: {} runs ({} mixtures x {} soft aggregates x {} percentages, {} repeats)",
                   sweep.size(), b.mixtures.size(), b.ratios.size(), b.percents.size(), a.repeats));
  const sw::SweepResult res = execute_sweep(sweep, blend_run, out, a.sweep, a.common.quiet);
  if (!res.coordinator) return;
  stopped_note(res, out, "blend");

  b.collect(sweep, res);
  const BlendSummary s = b.summarise();
  const std::string t41 = b.table_4_1();
  const BlendLabComparison cmp = b.compare_lab(s);
  const json chart_json = b.chart(out);
  const json summary = b.write_files(out, s, t41, cmp, chart_json, sweep, res);
  b.print(summary, s, out);
}

// --- cracks ------------------------------------------------------------------------------------

struct CracksArgs {
  CommonArgs common;
};

void write_crack_picture(const fs::path& path, const dem::Model& model, const dem::Snapshot& snap,
                         const std::string& title) {
  Svg svg(half_extent(model), 700);
  draw_aggregate(svg, model, [](std::int32_t) { return std::string("#d0d0d0"); });
  std::vector<std::pair<std::size_t, std::size_t>> intact;
  for (const auto& c : snap.contacts)
    if (!c.wall && c.bonded) intact.emplace_back(std::min(c.i, c.j), std::max(c.i, c.j));
  std::sort(intact.begin(), intact.end());
  const std::array<std::string, 3> colour{"#d62728", "#1f77b4", "#2ca02c"};  // AA, MM, AM
  for (const auto& b : model.bonds) {
    if (std::binary_search(intact.begin(), intact.end(),
                           std::pair{std::min(b.i, b.j), std::max(b.i, b.j)}))
      continue;
    const auto t = static_cast<std::size_t>(model.type_of(b.i, b.j));
    if (t >= 3) continue;
    // a crack segment across the broken bond: perpendicular to the line between the disks
    const auto& p = snap.disks[b.i].position;
    const auto& q = snap.disks[b.j].position;
    const double mx = 0.5 * (p.x + q.x), my = 0.5 * (p.y + q.y);
    const double dx = q.x - p.x, dy = q.y - p.y, len = std::hypot(dx, dy);
    if (!(len > 0)) continue;
    const double h = 0.5 * (snap.disks[b.i].radius + snap.disks[b.j].radius);
    svg.line(mx - dy / len * h, my + dx / len * h, mx + dy / len * h, my - dx / len * h, 2.0,
             colour[t]);
  }
  svg.label(10, 20, title);
  svg.label(10, 40, "broken bonds: aggregate (red), matrix (blue), interface (green)");
  write_file_atomic(path, svg.finish());
}

// The seed's chapter VI figures beside the model's (docs/analyses.md): the crack split at the peak
// of data/seed-tables/table_6_hard_limestone_crack_split_pct.csv (empty cells: not stated), and
// the rankings of table 6.2 among the mixtures of one aggregate that the run has, re-ranked
// within them (competition ranks, 1 = highest).
struct SeedCracks {
  std::map<std::pair<std::string, std::string>, json> split;  // (aggregate, mixture): percents
  std::map<std::pair<std::string, std::string>, std::array<double, 3>> ranks;  // matrix, AM, S
};

SeedCracks read_seed_cracks() {
  SeedCracks out;
  const fs::path tables = data_dir() / "seed-tables";
  const fs::path split = tables / "table_6_hard_limestone_crack_split_pct.csv";
  for (const auto& [column, key] : {std::pair{"matrix_pct", "MM"}, std::pair{"interface_pct", "AM"},
                                    std::pair{"aggregate_pct", "AA"}}) {
    CsvColumnOptions o{std::string("aggregate"), true};
    const CsvColumn by_aggregate = read_csv_column(split, column, o);
    o.group_column = "mixture";
    const CsvColumn by_mixture = read_csv_column(split, column, o);
    for (std::size_t i = 0; i < by_aggregate.values.size(); ++i)
      out.split[{by_aggregate.groups[i], by_mixture.groups[i]}][key] = by_aggregate.values[i];
  }
  const fs::path ranking = tables / "table_6_2_ranking_cracking_strength.csv";
  const std::array<const char*, 3> columns{"rank_matrix_cracking", "rank_interface_cracking",
                                           "rank_strength"};
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const CsvColumn by_aggregate =
        read_csv_column(ranking, columns[c], CsvColumnOptions{std::string("aggregate"), false});
    const CsvColumn by_mixture =
        read_csv_column(ranking, columns[c], CsvColumnOptions{std::string("mixture"), false});
    for (std::size_t i = 0; i < by_aggregate.values.size(); ++i)
      out.ranks[{by_aggregate.groups[i], by_mixture.groups[i]}][c] = by_aggregate.values[i];
  }
  return out;
}

// The per-mixture results of mixlab cracks, in the order of the mixtures.
struct CracksTables {
  CsvWriter stage_csv{{"mixture", "stage", "load_N", "broken_AA", "broken_MM", "broken_AM", "total",
                       "AA_pct", "MM_pct", "AM_pct"}};
  json rows = json::array();
  std::vector<double> matrix_pct, interface_pct, strength, energy;
  std::vector<std::string> files;
};

// One stage's row of cracks_by_stage.csv and its JSON in jr["stages"].
an::CrackCounts add_crack_stage(CracksTables& t, const std::string& mixture,
                                const dem::Model& model, const std::string& name, double load,
                                const dem::Snapshot& snap, json& jr) {
  const an::CrackCounts c = an::count_cracks(model, snap);
  t.stage_csv.cells(mixture, name, csv_cell(load), c.broken[0], c.broken[1], c.broken[2],
                    c.total_broken, csv_cell(c.percent[0]), csv_cell(c.percent[1]),
                    csv_cell(c.percent[2]));
  jr["stages"][name] = {
      {"load_N", load},
      {"broken", {{"AA", c.broken[0]}, {"MM", c.broken[1]}, {"AM", c.broken[2]}}},
      {"total", c.total_broken},
      {"percent", {{"AA", c.percent[0]}, {"MM", c.percent[1]}, {"AM", c.percent[2]}}},
      {"percent_of_initial",
       {{"AA", c.percent_of_initial[0]},
        {"MM", c.percent_of_initial[1]},
        {"AM", c.percent_of_initial[2]}}}};
  return c;
}

// The IDT of mixture m (the k-th of n): its stages' cracks, its energy to the peak and its crack
// picture.
void run_crack_mixture(CracksTables& t, const Mixture& m, std::size_t k, std::size_t n,
                       const CracksArgs& a, const SeedCracks& seed, const fs::path& out) {
  note(a.common, fmt::format("cracks: {} ({}/{})", m.label, k, n));
  const LabSetup setup = idt_setup(m.specimen, m.materials, a.common.thickness_mm, 1.0);
  lab::LabOptions o =
      lab_options(a.common.loading.velocity_mm_s, a.common.loading.max_steps, true, 0);
  o.progress = progress_bar(!a.common.quiet);
  const lab::LabResult r = lab::run_lab_test(setup.model, lab::LabTest::idt, setup.specimen.size_m,
                                             setup.specimen.width_m, o);
  if (!a.common.quiet) fmt::print(stderr, "\n");
  json jr{{"mixture", m.label},
          {"strength_kPa", r.strength * 1e-3},
          {"peak_N", r.peak_load},
          {"outcome", lab::to_string(r.outcome)}};
  an::CrackCounts peak;  // Case I: the shares the seed reports
  for (const auto& st : r.stages) {
    const an::CrackCounts c = add_crack_stage(
        t, m.label, setup.model, std::string(lab::to_string(st.stage)), st.load, st.snapshot, jr);
    if (st.stage == lab::LoadStage::case_I_peak) peak = c;
  }
  const an::CrackCounts end =
      add_crack_stage(t, m.label, setup.model, "end", r.curve.empty() ? 0.0 : r.curve.back().load,
                      r.final_snapshot, jr);
  const std::string& table_mixture = m.table_mixture;
  if (const auto it = seed.split.find({m.aggregate, table_mixture}); it != seed.split.end())
    jr["seed_percent_case_I"] = it->second;
  const double e =
      an::energy_to_peak(r.curve, r.peak_index, lab::LabTest::idt, setup.specimen.size_m,
                         setup.specimen.width_m, setup.model.thickness);
  jr["energy_to_peak_kJ_per_m3"] = e * 1e-3;
  jr["engine_broken_at_end"] = r.curve.empty() ? json(nullptr)
                                               : json{{"AA", r.curve.back().broken[0]},
                                                      {"MM", r.curve.back().broken[1]},
                                                      {"AM", r.curve.back().broken[2]}};
  t.matrix_pct.push_back(peak.percent[1]);
  t.interface_pct.push_back(peak.percent[2]);
  t.strength.push_back(r.strength);
  t.energy.push_back(e);
  const std::string pic = "cracks_" + m.label + ".svg";
  write_crack_picture(
      out / pic, setup.model, r.final_snapshot,
      fmt::format("{}: cracks at the end ({} broken bonds)", m.label, end.total_broken));
  t.files.push_back(pic);
  t.rows.push_back(jr);
}

struct CrackRanking {
  CsvWriter rank_csv{{"aggregate", "mixture", "matrix_pct", "interface_pct", "aggregate_pct",
                      "strength_kPa", "energy_to_peak_kJ_per_m3", "rank_matrix_cracking",
                      "rank_interface_cracking", "rank_strength", "rank_energy",
                      "seed_rank_matrix_cracking", "seed_rank_interface_cracking",
                      "seed_rank_strength"}};
  json agreement = json::object();
};

// Rankings (tables 6.2 and 6.3) among the mixtures of one aggregate, from the shares at the
// peak (Case I): 1 = the highest matrix share, interface share, strength, energy. Beside each,
// table 6.2's rank re-ranked among the same mixtures, and how many agree. Adds the ranks to the
// rows of t.
CrackRanking rank_cracks(CracksTables& t, const std::vector<Mixture>& mixtures,
                         const SeedCracks& seed) {
  CrackRanking out;
  json& rows = t.rows;
  std::map<std::string, std::vector<std::size_t>> groups;  // aggregate: row indices
  for (std::size_t i = 0; i < mixtures.size(); ++i) groups[mixtures[i].aggregate].push_back(i);
  const std::array<const char*, 3> ranked{"matrix_cracking", "interface_cracking", "strength"};
  for (const auto& [aggregate, idx] : groups) {
    auto pick = [&](const std::vector<double>& v) {
      std::vector<double> picked;
      for (std::size_t i : idx) picked.push_back(v[i]);
      return an::competition_rank(picked, false);
    };
    const auto r_matrix = pick(t.matrix_pct), r_interface = pick(t.interface_pct),
               r_strength = pick(t.strength), r_energy = pick(t.energy);
    // The seed's ranks of the same mixtures, where table 6.2 has all of them.
    std::array<std::vector<double>, 3> seed_values;
    bool seed_has_all = !aggregate.empty();
    for (std::size_t i : idx) {
      const auto it = seed.ranks.find({aggregate, mixtures[i].table_mixture});
      if (it == seed.ranks.end()) {
        seed_has_all = false;
        break;
      }
      for (std::size_t c = 0; c < 3; ++c) seed_values[c].push_back(-it->second[c]);
    }
    std::array<std::vector<int>, 3> seed_rank;
    if (seed_has_all)
      for (std::size_t c = 0; c < 3; ++c)
        seed_rank[c] = an::competition_rank(seed_values[c], false);
    std::array<int, 3> agree{0, 0, 0};
    for (std::size_t j = 0; j < idx.size(); ++j) {
      const std::size_t i = idx[j];
      const std::array<int, 3> model{r_matrix[j], r_interface[j], r_strength[j]};
      const json& stages = rows[i]["stages"];
      const double aa = stages.contains("case_I_peak")
                            ? stages["case_I_peak"]["percent"]["AA"].get<double>()
                            : 0.0;
      std::vector<std::string> row{aggregate,
                                   rows[i]["mixture"].get<std::string>(),
                                   csv_cell(t.matrix_pct[i]),
                                   csv_cell(t.interface_pct[i]),
                                   csv_cell(aa),
                                   csv_cell(t.strength[i] * 1e-3),
                                   csv_cell(t.energy[i] * 1e-3),
                                   std::to_string(r_matrix[j]),
                                   std::to_string(r_interface[j]),
                                   std::to_string(r_strength[j]),
                                   std::to_string(r_energy[j])};
      for (std::size_t c = 0; c < 3; ++c) {
        row.push_back(seed_has_all ? std::to_string(seed_rank[c][j]) : std::string());
        if (seed_has_all && seed_rank[c][j] == model[c]) ++agree[c];
      }
      out.rank_csv.row(row);
      rows[i]["ranks"] = {{"matrix_cracking", r_matrix[j]},
                          {"interface_cracking", r_interface[j]},
                          {"strength", r_strength[j]},
                          {"energy", r_energy[j]}};
      if (seed_has_all)
        rows[i]["seed_ranks"] = {{"matrix_cracking", seed_rank[0][j]},
                                 {"interface_cracking", seed_rank[1][j]},
                                 {"strength", seed_rank[2][j]}};
    }
    if (seed_has_all && idx.size() > 1) {
      json g{{"mixtures", idx.size()}};
      for (std::size_t c = 0; c < 3; ++c) g[ranked[c]] = agree[c];
      out.agreement[aggregate] = g;
    }
  }
  return out;
}

// Writes the tables and run.json; returns the summary.
json write_cracks(const fs::path& out, const CracksTables& t, const CrackRanking& rk,
                  const std::vector<Mixture>& mixtures, const CracksArgs& a) {
  write_file_atomic(out / "cracks_by_stage.csv", t.stage_csv.text());
  write_file_atomic(out / "crack_rankings.csv", rk.rank_csv.text());
  json summary{{"mixtures", t.rows},
               {"table_6_2_agreement", rk.agreement},
               {"definitions",
                {{"percent", "broken bonds of a type / all broken bonds x 100 (adds to 100)"},
                 {"ranking",
                  "among the mixtures of one aggregate, from the shares at the peak "
                  "(Case I); seed ranks re-ranked among the same mixtures"},
                 {"energy", "area under 2P/(pi D t) against u/D up to the peak (Case I)"},
                 {"ranks", "1 = highest"}}},
               {"files", {"cracks_by_stage.csv", "crack_rankings.csv"}}};
  for (const auto& f : t.files) summary["files"].push_back(f);
  json config{{"command", "cracks"},
              {"mixtures", json::array()},
              {"thickness_mm", a.common.thickness_mm},
              {"velocity_mm_per_s", a.common.loading.velocity_mm_s},
              {"max_steps", a.common.loading.max_steps},
              {"out", out.string()}};
  for (const auto& m : mixtures)
    config["mixtures"].push_back(
        {{"label", m.label}, {"specimen", m.specimen}, {"materials", m.materials}});
  json run_doc = run_info(config);
  run_doc["summary"] = summary;
  write_file_atomic(out / "run.json", to_json_text(run_doc));
  return summary;
}

// One mixture's line of the cracks table.
void print_crack_row(const json& r) {
  const json none = json::object();
  const json& p =
      r["stages"].contains("case_I_peak") ? r["stages"]["case_I_peak"]["percent"] : none;
  auto pct = [](const json& j, const char* type) {
    return j.contains(type) ? fmt::format("{:.0f}", j[type].get<double>()) : std::string("-");
  };
  const json& seed_pct = r.contains("seed_percent_case_I") ? r["seed_percent_case_I"] : none;
  const std::string seed_split =
      r.contains("seed_percent_case_I")
          ? pct(seed_pct, "MM") + "/" + pct(seed_pct, "AM") + "/" + pct(seed_pct, "AA")
          : std::string("-");
  const auto& rk = r["ranks"];
  const std::string seed_ranks =
      r.contains("seed_ranks")
          ? fmt::format("; {},{},{}", r["seed_ranks"]["matrix_cracking"].get<int>(),
                        r["seed_ranks"]["interface_cracking"].get<int>(),
                        r["seed_ranks"]["strength"].get<int>())
          : std::string();
  fmt::print("{:<22} {:>6} {:>6} {:>6} {:>17} {:12.1f} {:12.4f}  {},{},{},{}{}\n",
             r["mixture"].get<std::string>(), pct(p, "AA"), pct(p, "MM"), pct(p, "AM"), seed_split,
             r["strength_kPa"].get<double>(), r["energy_to_peak_kJ_per_m3"].get<double>(),
             rk["matrix_cracking"].get<int>(), rk["interface_cracking"].get<int>(),
             rk["strength"].get<int>(), rk["energy"].get<int>(), seed_ranks);
}

void print_cracks(const CommonArgs& a, const json& summary, const CracksTables& t,
                  const CrackRanking& rk, const fs::path& out) {
  if (a.json) {
    fmt::print("{}", to_json_text(summary));
    return;
  }
  fmt::print("broken bonds at the peak (Case I), % by type; the seed's where it states them\n");
  fmt::print(
      "{:<22} {:>6} {:>6} {:>6} {:>17} {:>12} {:>12}  ranks (matrix, interface, "
      "strength, energy; seed table 6.2)\n",
      "mixture", "AA_%", "MM_%", "AM_%", "seed MM/AM/AA %", "strength_kPa", "energy_kJ/m3");
  for (const auto& r : t.rows) print_crack_row(r);
  for (const auto& [aggregate, g] : rk.agreement.items())
    fmt::print(
        "table 6.2, {} ({} mixtures): ranks agree for matrix cracking {}, interface "
        "cracking {}, strength {}\n",
        aggregate, g["mixtures"].get<std::size_t>(), g["matrix_cracking"].get<int>(),
        g["interface_cracking"].get<int>(), g["strength"].get<int>());
  fmt::print("written to {}\n", out.string());
}

void run_cracks(const CracksArgs& a) {
  check_common(a.common);
  std::vector<std::string> left_out;
  const auto mixtures = resolve_mixtures(a.common, left_out);
  const SeedCracks seed = read_seed_cracks();
  // Checked before any work; a failed run's files are removed again, but a sweep's database is
  // kept for --resume (appkit/output_folder.h).
  OutputFolder folder(out_dir(a.common, "cracks"));
  folder.keep_on_failure({"sweep.db*"});
  const fs::path& out = folder.path();
  note_left_out(a.common, left_out);
  CracksTables t;
  for (std::size_t k = 0; k < mixtures.size(); ++k)
    run_crack_mixture(t, mixtures[k], k + 1, mixtures.size(), a, seed, out);
  const CrackRanking rk = rank_cracks(t, mixtures, seed);
  const json summary = write_cracks(out, t, rk, mixtures, a);
  print_cracks(a.common, summary, t, rk, out);
}

}  // namespace

void add_analysis_commands(CLI::App& app) {
  {
    auto a = std::make_shared<ForcesArgs>();
    CLI::App* c = app.add_subcommand(
        "forces", "internal contact forces at the load stages (seed tables 3.4 to 3.7)");
    add_common_options(*c, a->common);
    c->add_option("--aggregate", a->aggregates,
                  "LABEL=MATERIALS:STRENGTH_kPa (MATERIALS a TOML file or a preset name), "
                  "repeatable: aggregates "
                  "to rank by normalised compression (default: each mixture's own preset and its "
                  "aggregate's compressive strength, seed table 3.2)")
        ->take_all();
    c->add_option("--strength-scale", a->strength_scale,
                  "bond strength factor of the force runs (the seed's x10)")
        ->capture_default_str();
    c->add_option("--case-III-load-N", a->case_III_load, "the equal load of Case III (seed: 2 kN)")
        ->capture_default_str();
    c->add_option("--chain-fraction", a->chain_fraction,
                  "force-chain picture: draw contacts with |Fn| >= this x max")
        ->capture_default_str();
    c->callback([a] { run_forces(*a); });
  }
  {
    auto a = std::make_shared<VariabilityArgs>();
    CLI::App* c = app.add_subcommand(
        "variability",
        "mixture strength with aggregate bond strengths drawn per contact (seed figure 3.10)");
    add_common_options(*c, a->common);
    add_sweep_options(*c, a->sweep);
    c->add_option("--repeats", a->repeats, "runs per mixture, each with its own seed")
        ->capture_default_str();
    c->add_option("--cov", a->cov,
                  "coefficient of variation of the normal multiplier (mean 1); default: the "
                  "single-particle CoV (sd / mean, seed table 5.4) of each mixture's aggregate, "
                  "hard limestone's for a --mixture");
    c->add_option(
        "--distribution", a->distribution,
        "FAMILY:name=value,... multiplier of the AA bond strengths instead of normal(1, cov)");
    c->add_option("--lower-bound", a->lower_bound, "truncate the multiplier below here")
        ->capture_default_str();
    c->add_option("--seed", a->seed, "seed of repeat 0 (repeat r uses seed + r)")
        ->capture_default_str();
    c->add_option(
        "--lab", a->lab_csv,
        "CSV with mixture,mean_kPa,sd_kPa (default data/lab/idt_strength_hard_limestone.csv)");
    c->callback([a] { run_variability(*a); });
  }
  {
    auto a = std::make_shared<BlendArgs>();
    CLI::App* c =
        app.add_subcommand("blend", "blends of a hard and a soft aggregate (seed chapter IV)");
    add_common_options(*c, a->common);
    add_sweep_options(*c, a->sweep);
    c->add_option("--seed-table", a->seed_table,
                  "the seed's study that sets the defaults: 4.1 (ratios 1.70 and 2.13 in the "
                  "default mixtures) or 4.2 (soft limestone into the sandstone mixtures)")
        ->capture_default_str();
    c->add_option("--soft-materials", a->soft_materials,
                  "materials of the soft aggregate, a TOML file or a preset name (its AA bond "
                  "strengths are used; default with --seed-table 4.2: aggregate-soft_limestone "
                  "of --convention)");
    c->add_option("--ratios", a->ratios,
                  "hard/soft AA bond strength ratios, a list (default with --seed-table 4.1: "
                  "1.70,2.13)");
    c->add_option("--percents", a->percents,
                  "soft percentages, FROM:TO:STEP or a list (default 0:100:20, or 0:100:25 with "
                  "--seed-table 4.2)");
    c->add_option("--repeats", a->repeats, "random blends per percentage")->capture_default_str();
    c->add_option("--seed", a->seed, "seed of repeat 0 (repeat r uses seed + r)")
        ->capture_default_str();
    c->add_option("--central-radius-mm", a->central_radius_mm,
                  "radius of the centre for the segregation measure")
        ->capture_default_str();
    c->add_option("--picture-percent", a->picture_percent, "soft percentage of the blend pictures")
        ->capture_default_str();
    c->add_option("--chart-ratios", a->chart_ratios,
                  "hard/soft ratios of the blending chart (figure 4.21), e.g. 1.5,2.13,3,5");
    c->add_option("--chart-mixture", a->chart_mixture,
                  "mixture of the blending chart (default the first)");
    c->add_option("--chart-repeats", a->chart_repeats,
                  "random blends per percentage and ratio in the chart")
        ->capture_default_str();
    c->add_option("--lab", a->lab_csv,
                  "lab blend CSV (default data/seed-tables/table_4_2_lab_blend_idt_psi.csv)");
    c->callback([a] { run_blend(*a); });
  }
  {
    auto a = std::make_shared<CracksArgs>();
    CLI::App* c = app.add_subcommand(
        "cracks", "broken bonds by type, energy to peak and rankings (seed chapter VI)");
    add_common_options(*c, a->common);
    c->callback([a] { run_cracks(*a); });
  }
}

}  // namespace mixlab::apps
