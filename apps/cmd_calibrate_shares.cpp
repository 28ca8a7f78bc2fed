// mixlab calibrate shares: the aggregate multiple k and the interface ratio r that give a
// mixture the lab's crack split at its IDT peak, with the matrix calibrated to its IDT strength
// at every grid point (docs/calibration.md "Crack shares"; library: dem/lab/crack_shares.h).
//
//   mixlab calibrate shares --mixture Superpave-C --aggregate hard_limestone --pixel-mm 2
//       [--k-values 1.5,2,3] [--r-values 1,1.5,2] [the specimen options of calibrate matrix]
//     for each (k, r): the particle-convention aggregate with its AA bonds x k (calibrate particle
//     --multiple k), data/materials/mixture-start-am-equal.toml with AM = r x MM, the MM scale by
//     calibrate matrix's search on table 3.3's IDT strength, and the split of the bonds broken at
//     the peak against table 6. Writes OUT/shares.csv, calibration.json, run.json and the chosen
//     point's preset OUT/mixture-<aggregate>-<mixture>-<tag>.toml.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "appkit/atomic_file.h"
#include "appkit/csv_text.h"
#include "appkit/number_text.h"
#include "appkit/output_folder.h"
#include "appkit/run_info.h"
#include "cmd_lab_calibrate.h"
#include "cmd_lab_shared.h"
#include "mixlab/dem/lab/crack_shares.h"
#include "mixlab/dem/lab/specimen_model.h"

namespace mixlab::apps::calibrate {

namespace {

namespace lab = mixlab::dem::lab;
using nlohmann::json;

// A share the chosen point misses by more than this (percentage points) is reported as a target
// the grid cannot meet; so is a best rms above it (which always has such a share).
constexpr double share_tolerance_points = 5.0;

struct SharesArgs {
  CalibrateArgs m;  // mixture, aggregate, specimen, IDT rate, search budget, --out, --json
  std::vector<double> k_values{1.5, 2.0, 3.0};
  std::vector<double> r_values{1.0, 1.5, 2.0};
  std::string split_table;  // default data/seed-tables/table_6_hard_limestone_crack_split_pct.csv
  std::string tag = "shares";
  SharesArgs() {
    m.pixel_mm = 2.0;
    m.loading.max_steps = 1500000;  // the budget the shipped shares presets were calibrated with
  }
};

std::string split_table_of(const SharesArgs& a) {
  return a.split_table.empty()
             ? (data_dir() / "seed-tables" / "table_6_hard_limestone_crack_split_pct.csv").string()
             : a.split_table;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells(1);
  for (char c : line) {
    if (c == ',')
      cells.emplace_back();
    else if (c != '\r')
      cells.back() += c;
  }
  return cells;
}

std::optional<double> share_cell(const std::string& cell, const std::string& table,
                                 const std::string& column) {
  if (cell.empty()) return std::nullopt;  // not stated
  const auto v = parse_finite_number(cell);
  if (!v || !(*v >= 0.0 && *v <= 100.0))
    throw std::invalid_argument(fmt::format(
        "{}: {} is '{}', but must be a share in [0, 100] or empty", table, column, cell));
  return v;
}

// The stated shares of the (aggregate, mixture) row of the crack-split table.
lab::ShareTargets split_targets(const std::string& table, const CalibrateArgs& a) {
  std::ifstream in(table);
  if (!in) throw std::invalid_argument(fmt::format("--split-table {}: cannot be read", table));
  std::string line;
  std::vector<std::string> header;
  std::string rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split_csv_line(line);
    if (header.empty()) {
      header = cells;
      continue;
    }
    const auto cell = [&](const std::string& name) {
      for (std::size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return i < cells.size() ? cells[i] : std::string();
      throw std::invalid_argument(fmt::format("{}: has no column '{}'", table, name));
    };
    if (cell("aggregate") != a.aggregate || cell("mixture") != a.mixture) {
      rows += fmt::format("{}{} {}", rows.empty() ? "" : ", ", cell("aggregate"), cell("mixture"));
      continue;
    }
    lab::ShareTargets t{share_cell(cell("matrix_pct"), table, "matrix_pct"),
                        share_cell(cell("interface_pct"), table, "interface_pct"),
                        share_cell(cell("aggregate_pct"), table, "aggregate_pct")};
    if (!t.matrix && !t.interface && !t.aggregate)
      throw std::invalid_argument(fmt::format("--mixture {} --aggregate {}: {} states no share",
                                              a.mixture, a.aggregate, table));
    return t;
  }
  throw std::invalid_argument(
      fmt::format("--mixture {} --aggregate {}: {} has no crack split for it (rows: {})", a.mixture,
                  a.aggregate, table, rows.empty() ? "none" : rows));
}

void check_grid(const SharesArgs& a) {
  if (a.k_values.empty() || a.r_values.empty())
    throw std::invalid_argument("--k-values and --r-values need at least one value each");
  for (double k : a.k_values)
    if (!(k > 0.0 && std::isfinite(k)))
      throw std::invalid_argument(fmt::format("--k-values has {}, but each must be > 0", k));
  for (double r : a.r_values)
    if (!(r >= 1.0 && std::isfinite(r)))
      throw std::invalid_argument(fmt::format(
          "--r-values has {}, but each must be >= 1 (the seed's interface bonds are stronger "
          "than its matrix bonds)",
          r));
  if (a.tag.empty() || a.tag.find_first_not_of("abcdefghijklmnopqrstuvwxyz") != std::string::npos)
    throw std::invalid_argument(fmt::format("--tag is '{}': lower-case letters only", a.tag));
}

// The particle-convention aggregate x k for every k, before any DEM work (bad rows fail here).
std::map<double, dem::Materials> aggregates_of(const SharesArgs& a) {
  std::map<double, dem::Materials> out;
  for (double k : a.k_values) {
    ParticleArgs p;
    p.lab_row = a.m.aggregate;
    p.pixel_mm = a.m.pixel_mm;
    p.multiple = k;
    out.emplace(k, particle_aggregate(p).materials);
  }
  return out;
}

// A file under the data folder as data/..., for the preset's header (any other path as given).
std::string shown(const std::string& path) {
  const std::string dir = data_dir().string() + "/";
  return path.rfind(dir, 0) == 0 ? "data/" + path.substr(dir.size()) : path;
}

std::string join(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += fmt::format("{}{}", s.empty() ? "" : ",", x);
  return s;
}

std::string target_text(const std::optional<double>& t) {
  return t ? fmt::format("{:g}", *t) : std::string("-");
}

struct Miss {
  std::string share;
  double achieved, target;
};

// The stated shares the chosen point misses by more than the tolerance (a best rms above the
// tolerance has at least one: rms <= the largest difference).
std::vector<Miss> misses_of(const lab::SharesPoint& p, const lab::ShareTargets& t) {
  std::vector<Miss> out;
  for (const auto& [name, achieved, target] :
       {std::tuple{"matrix", p.shares.matrix, t.matrix},
        std::tuple{"interface", p.shares.interface, t.interface},
        std::tuple{"aggregate", p.shares.aggregate, t.aggregate}})
    if (target && std::abs(achieved - *target) > share_tolerance_points)
      out.push_back({name, achieved, *target});
  return out;
}

const dem::ContactParams& bond(const lab::SharesPoint& p, dem::ContactType t) {
  return p.calibration.materials.contacts[t];
}

json point_json(const lab::SharesPoint& p, bool chosen) {
  using dem::ContactType;
  const lab::MatrixCalibration& c = p.calibration;
  json steps = json::array();
  for (const auto& s : c.search.steps) steps.push_back(scale_step_json(s));
  return {{"k", p.aggregate_multiple},
          {"r", p.interface_ratio},
          {"status", lab::to_string(c.status)},
          {"reason", c.reason},
          {"factor", c.search.parameter},
          {"MM_bond_normal_N", bond(p, ContactType::matrix_matrix).bond_normal},
          {"MM_bond_shear_N", bond(p, ContactType::matrix_matrix).bond_shear},
          {"AM_bond_normal_N", bond(p, ContactType::aggregate_matrix).bond_normal},
          {"AA_bond_normal_N", bond(p, ContactType::aggregate_aggregate).bond_normal},
          {"idt_strength_Pa", c.strength},
          {"idt_stiffness_N_per_m", c.stiffness},
          {"broken_at_peak", {{"MM", p.broken[1]}, {"AM", p.broken[2]}, {"AA", p.broken[0]}}},
          {"shares_pct",
           {{"matrix", p.shares.matrix},
            {"interface", p.shares.interface},
            {"aggregate", p.shares.aggregate}}},
          {"rms_points", std::isfinite(p.rms) ? json(p.rms) : json(nullptr)},
          {"chosen", chosen},
          {"iterations", steps}};
}

std::string rms_text(double rms) {
  return std::isfinite(rms) ? fmt::format("{:.2f}", rms) : std::string("-");
}

void print_table(std::FILE* f, const lab::SharesCalibration& c, const lab::ShareTargets& t) {
  fmt::print(f, "{:>6} {:>6} {:>10} {:>13} {:>14} {:>6} {:>6} {:>6} {:>13} {:>7}\n", "k", "r",
             "MM_bond_N", "strength_kPa", "status", "MM_%", "AM_%", "AA_%", "MM/AM/AA", "rms");
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const lab::SharesPoint& p = c.points[i];
    fmt::print(
        f, "{:>6g} {:>6g} {:>10.2f} {:>13.1f} {:>14} {:>6.1f} {:>6.1f} {:>6.1f} {:>13} {:>7}{}\n",
        p.aggregate_multiple, p.interface_ratio,
        bond(p, dem::ContactType::matrix_matrix).bond_normal, p.calibration.strength * 1e-3,
        lab::to_string(p.calibration.status), p.shares.matrix, p.shares.interface,
        p.shares.aggregate, fmt::format("{}/{}/{}", p.broken[1], p.broken[2], p.broken[0]),
        rms_text(p.rms), c.chosen && *c.chosen == i ? "  <- chosen" : "");
  }
  fmt::print(f, "{:>6} {:>6} {:>10} {:>13} {:>14} {:>6} {:>6} {:>6}\n", "", "", "", "", "target",
             target_text(t.matrix), target_text(t.interface), target_text(t.aggregate));
}

std::string csv_text(const lab::SharesCalibration& c) {
  CsvWriter out({"k", "r", "status", "MM_bond_normal_N", "idt_strength_kPa", "MM_pct", "AM_pct",
                 "AA_pct", "MM_broken", "AM_broken", "AA_broken", "rms_points", "chosen"});
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const lab::SharesPoint& p = c.points[i];
    out.cells(csv_exact(p.aggregate_multiple), csv_exact(p.interface_ratio),
              std::string(lab::to_string(p.calibration.status)),
              csv_number(bond(p, dem::ContactType::matrix_matrix).bond_normal, 17),
              csv_number(p.calibration.strength * 1e-3, 17), csv_number(p.shares.matrix, 17),
              csv_number(p.shares.interface, 17), csv_number(p.shares.aggregate, 17), p.broken[1],
              p.broken[2], p.broken[0],
              std::isfinite(p.rms) ? csv_number(p.rms, 17) : std::string(),
              c.chosen && *c.chosen == i ? 1 : 0);
  }
  return out.text();
}

// The options that change the result, as `calibrate shares` takes them (the preset's header).
std::string command_text(const SharesArgs& a, const std::string& gradation) {
  const CalibrateArgs& m = a.m;
  return fmt::format(
      "mixlab calibrate shares --mixture {} --aggregate {} --pixel-mm {} --k-values {} "
      "--r-values {} --velocity-mm-s {} --max-steps {} --gradation {} --specimen-seed {} "
      "--area-fraction {} --void-fraction {} --touch {} --thickness-mm {} --tolerance {} "
      "--max-iterations {}{}{}{}",
      m.mixture, m.aggregate, m.pixel_mm, join(a.k_values), join(a.r_values),
      m.loading.velocity_mm_s, m.loading.max_steps, shown(gradation), m.specimen_seed,
      m.area_fraction, m.void_fraction, m.touch, m.thickness_mm, m.tolerance, m.max_iterations,
      m.idt_table.empty() ? "" : " --idt-table " + m.idt_table,
      a.split_table.empty() ? "" : " --split-table " + a.split_table,
      a.tag == "shares" ? "" : " --tag " + a.tag);
}

std::string shares_text(const lab::CrackShares& s) {
  return fmt::format("{:.1f} / {:.1f} / {:.1f} %", s.matrix, s.interface, s.aggregate);
}

std::string targets_text(const lab::ShareTargets& t) {
  return fmt::format("{} / {} / {} %", target_text(t.matrix), target_text(t.interface),
                     target_text(t.aggregate));
}

struct SharesSetup {
  double target = 0.0;  // Pa, table 3.3
  std::string idt_table, split_table, gradation, specimen_text, start_file;
  lab::ShareTargets shares;
  std::optional<LabSpecimen> specimen;  // LabSpecimen has no empty state
  dem::Materials start;                 // the AM = MM start, at its own calibration resolution
  std::map<double, dem::Materials> aggregates;  // by k
};

// Every input read and checked before the first DEM run.
SharesSetup prepare(const SharesArgs& a) {
  SharesSetup s;
  s.target = mixture_idt_target(a.m, &s.idt_table);
  s.split_table = split_table_of(a);
  s.shares = split_targets(s.split_table, a.m);
  s.gradation = mixture_gradation(a.m);
  s.specimen_text = synthetic_text(a.m, s.gradation, a.m.specimen_seed);
  s.specimen.emplace(make_specimen(s.specimen_text, lab::LabTest::idt));
  s.start_file = (data_dir() / "materials" / "mixture-start-am-equal.toml").string();
  s.start = dem::load_materials(s.start_file);
  s.aggregates = aggregates_of(a);
  return s;
}

lab::SharesCalibration run_grid(const SharesArgs& a, const SharesSetup& s) {
  const CalibrateArgs& m = a.m;
  lab::SharesCalibrationOptions o;
  o.aggregate_multiples = a.k_values;
  o.interface_ratios = a.r_values;
  o.matrix.thickness_m = m.thickness_mm * 1e-3;
  o.matrix.idt = lab_options(m, m.loading.velocity_mm_s);
  o.matrix.search.tolerance = m.tolerance;
  o.matrix.search.max_iterations = m.max_iterations;
  std::FILE* log = log_stream(m);
  const double mm0 =
      lab::at_resolution(s.start, s.specimen->raster.pixel_size_m(), o.matrix.thickness_m)
          .contacts[dem::ContactType::matrix_matrix]
          .bond_normal;
  o.on_point_start = [&](double k, double r) {
    if (!m.quiet) fmt::print(log, "point k = {:g}, r = {:g}:\n", k, r);
    std::fflush(log);
  };
  o.matrix.on_step = [&](const lab::ScaleStep& st) {
    if (!m.quiet)
      fmt::print(log,
                 "  matrix {:2}: factor {:.5g} (MM n_bond {:.5g} N) -> IDT strength {:.4g} kPa "
                 "(target {:.4g}, {})\n",
                 st.iteration, st.parameter, mm0 * st.parameter, st.response * 1e-3,
                 s.target * 1e-3, pct(st.relative_error));
    std::fflush(log);
  };
  o.on_point = [&](const lab::SharesPoint& p) {
    if (!m.quiet)
      fmt::print(log, "  {}: MM / AM / AA at the peak {} ({}/{}/{} bonds), rms {} points\n",
                 lab::to_string(p.calibration.status), shares_text(p.shares), p.broken[1],
                 p.broken[2], p.broken[0], rms_text(p.rms));
    std::fflush(log);
  };
  return lab::calibrate_shares(
      s.specimen->raster, s.start, [&](double k) { return s.aggregates.at(k); }, s.target, s.shares,
      o);
}

std::string shown_specimen(const SharesSetup& s) {
  const std::string g = "gradation=" + s.gradation;
  std::string text = s.specimen_text;
  const auto at = text.find(g);
  return at == std::string::npos ? text
                                 : text.replace(at, g.size(), "gradation=" + shown(s.gradation));
}

std::string preset_name(const SharesArgs& a) {
  return "mixture-" + a.m.aggregate + "-" + a.m.mixture + "-" + a.tag + ".toml";
}

void write_preset(const SharesArgs& a, const SharesSetup& s, const lab::SharesPoint& p,
                  const std::filesystem::path& out) {
  const lab::MatrixCalibration& c = p.calibration;
  const std::vector<std::string> header{
      fmt::format("{} asphalt mixture with {} aggregate in the {} convention "
                  "(docs/calibration.md \"Crack shares\"), made by",
                  a.m.mixture, a.m.aggregate, a.tag),
      fmt::format("`{}`.", command_text(a, s.gradation)),
      fmt::format("Chosen grid point: k = {:g} (AA bonds: calibrate particle --multiple {:g}), "
                  "r = {:g} (AM = {:g} x MM; start {}),",
                  p.aggregate_multiple, p.aggregate_multiple, p.interface_ratio, p.interface_ratio,
                  shown(s.start_file)),
      fmt::format("the MM and AM bonds scaled to the IDT strength of seed table 3.3 on {}.",
                  shown_specimen(s)),
      fmt::format("Bonds broken at the IDT peak, MM / AM / AA: {} ({} / {} / {}), the lab's {} "
                  "({}); rms {} points.",
                  shares_text(p.shares), p.broken[1], p.broken[2], p.broken[0],
                  targets_text(s.shares), shown(s.split_table), rms_text(p.rms)),
      "Matrix stiffness NOT calibrated (table 3.3 has no stiffness): as in " + shown(s.start_file) +
          "."};
  const std::vector<std::string> record{
      fmt::format("target_idt_strength_kPa = {:.6g}, achieved {:.6g} ({})", s.target * 1e-3,
                  c.strength * 1e-3, pct(c.strength / s.target - 1.0)),
      fmt::format("idt_stiffness_N_per_m achieved = {:.6g} (no lab value to compare)", c.stiffness),
      fmt::format("shares_pct MM / AM / AA = {:.4g} / {:.4g} / {:.4g}, targets {}, rms {} points",
                  p.shares.matrix, p.shares.interface, p.shares.aggregate, targets_text(s.shares),
                  rms_text(p.rms))};
  write_file_atomic(out / preset_name(a), preset_text(c.materials, header, record));
}

json summary_json(const SharesArgs& a, const SharesSetup& s, const lab::SharesCalibration& c,
                  const std::vector<Miss>& misses) {
  json points = json::array(), missed = json::array();
  for (std::size_t i = 0; i < c.points.size(); ++i)
    points.push_back(point_json(c.points[i], c.chosen && *c.chosen == i));
  for (const Miss& m : misses)
    missed.push_back({{"share", m.share},
                      {"achieved_pct", m.achieved},
                      {"target_pct", m.target},
                      {"difference_points", m.achieved - m.target}});
  const auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  return {{"aggregate", a.m.aggregate},
          {"mixture", a.m.mixture},
          {"status", lab::to_string(c.status)},
          {"reason", c.reason},
          {"targets",
           {{"idt_strength_Pa", s.target},
            {"idt_source", s.idt_table},
            {"shares_pct",
             {{"matrix", opt(s.shares.matrix)},
              {"interface", opt(s.shares.interface)},
              {"aggregate", opt(s.shares.aggregate)}}},
            {"shares_source", s.split_table}}},
          {"share_tolerance_points", share_tolerance_points},
          {"points", points},
          {"chosen", c.chosen ? json(*c.chosen) : json(nullptr)},
          {"targets_missed", missed},
          {"specimen", s.specimen->description},
          {"start", s.start_file},
          {"preset", c.chosen ? json(preset_name(a)) : json(nullptr)}};
}

void print_result(const SharesArgs& a, const SharesSetup& s, const lab::SharesCalibration& c,
                  const std::vector<Miss>& misses, const std::filesystem::path& out) {
  std::FILE* f = a.m.json ? stderr : stdout;
  print_table(f, c, s.shares);
  if (!c.chosen) return;
  const lab::SharesPoint& p = c.points[*c.chosen];
  if (p.rms > share_tolerance_points)
    fmt::print(f, "crack split not met: rms {} points (more than {:g}) at the best point\n",
               rms_text(p.rms), share_tolerance_points);
  for (const Miss& m : misses)
    fmt::print(f, "target not met: {} share {:.1f} % against {:g} % ({:+.1f} points)\n", m.share,
               m.achieved, m.target, m.achieved - m.target);
  fmt::print(f,
             "chosen: k = {:g}, r = {:g}: IDT strength {:.4g} kPa ({}), MM / AM / AA {} "
             "(lab {}), rms {} points\nwritten to {}\n",
             p.aggregate_multiple, p.interface_ratio, p.calibration.strength * 1e-3,
             pct(p.calibration.strength / s.target - 1.0), shares_text(p.shares),
             targets_text(s.shares), rms_text(p.rms), (out / preset_name(a)).string());
}

void run_calibrate_shares(const SharesArgs& a) {
  check_common(a.m);
  check_grid(a);
  // Checked before any work; a failed run's files are removed again (appkit/output_folder.h).
  const OutputFolder folder(a.m.out.empty() ? default_out_dir("calibrate-shares")
                                            : std::filesystem::path(a.m.out));
  const SharesSetup s = prepare(a);
  if (!a.m.quiet)
    fmt::print(log_stream(a.m),
               "calibrate shares {} {}: target IDT strength {:.4g} kPa (table 3.3), MM / AM / AA "
               "{} ({}), {} x {} grid, specimen {}\n",
               a.m.aggregate, a.m.mixture, s.target * 1e-3, targets_text(s.shares), s.split_table,
               a.k_values.size(), a.r_values.size(), s.specimen_text);
  const lab::SharesCalibration c = run_grid(a, s);
  const std::filesystem::path& out = folder.path();
  const std::vector<Miss> misses =
      c.chosen ? misses_of(c.points[*c.chosen], s.shares) : std::vector<Miss>{};
  const json summary = summary_json(a, s, c, misses);
  if (c.chosen) write_preset(a, s, c.points[*c.chosen], out);
  write_file_atomic(out / "shares.csv", csv_text(c));
  write_file_atomic(out / "calibration.json", to_json_text(summary));
  json config{{"command", "calibrate shares"},
              {"command_line", command_text(a, s.gradation)},
              {"specimen", s.specimen_text},
              {"start", s.start_file},
              {"out", out.string()}};
  json run = run_info(config);
  run["summary"] = summary;
  write_file_atomic(out / "run.json", to_json_text(run));
  print_result(a, s, c, misses, out);
  if (a.m.json) fmt::print("{}", to_json_text(summary));
  if (!c.chosen)
    throw std::runtime_error(
        fmt::format("calibrate shares {} {}: not calibrated: {}; no preset "
                    "written (every point in {})",
                    a.m.aggregate, a.m.mixture, c.reason, (out / "shares.csv").string()));
}

}  // namespace

void add_calibrate_shares_command(CLI::App& cal) {
  auto a = std::make_shared<SharesArgs>();
  CLI::App* c = cal.add_subcommand(
      "shares", "aggregate and interface bonds for the lab's crack split at the IDT peak (grid)");
  c->add_option("--mixture", a->m.mixture, "mixture of tables 3.3 and 6 (e.g. Superpave-C)")
      ->required();
  c->add_option("--aggregate", a->m.aggregate, "aggregate of tables 3.3, 5.4 and 6")->required();
  // CLI11 converts an empty value ("--k-values ''") to 0 without complaint: refuse it.
  const CLI::Validator no_empty_item(
      [](std::string& item) {
        return item.empty() ? std::string("an empty value") : std::string();
      },
      "VALUE");
  c->add_option("--k-values", a->k_values,
                "AA bonds = k x the particle convention's (calibrate particle --multiple k)")
      ->delimiter(',')
      ->check(no_empty_item)
      ->capture_default_str();
  c->add_option("--r-values", a->r_values, "AM bonds = r x MM bonds, each r >= 1")
      ->delimiter(',')
      ->check(no_empty_item)
      ->capture_default_str();
  c->add_option("--split-table", a->split_table,
                "crack-split table (default "
                "data/seed-tables/table_6_hard_limestone_crack_split_pct.csv)")
      ->check(CLI::ExistingFile);
  c->add_option("--tag", a->tag, "the preset's name: mixture-<aggregate>-<mixture>-<tag>.toml")
      ->capture_default_str();
  add_specimen_options(c, a->m);
  add_common_options(c, a->m);
  c->callback([a] { run_calibrate_shares(*a); });
}

}  // namespace mixlab::apps::calibrate
