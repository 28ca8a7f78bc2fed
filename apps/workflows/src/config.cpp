#include "mixlab/workflows/config.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/core.h>
#include <toml++/toml.h>

namespace mixlab::workflows {
namespace {

namespace fs = std::filesystem;

// One table of the config: reads typed keys, remembers which were read, and rejects the rest so
// that a misspelt key or a key without its unit is an error rather than a silent default.
class Table {
 public:
  Table(const toml::table* table, std::string name, const std::string& source)
      : table_(table), name_(std::move(name)), source_(source) {}

  bool present() const { return table_ != nullptr; }
  bool has(const std::string& key) const { return table_ && table_->contains(key); }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    const toml::node* node = table_ ? table_->get(key) : nullptr;
    if (node && node->source().begin.line > 0)
      throw ConfigError(fmt::format("{}:{}:{}: [{}] {}: {}", source_, node->source().begin.line,
                                    node->source().begin.column, name_, key, what));
    throw ConfigError(fmt::format("{}: [{}] {}: {}", source_, name_, key, what));
  }

  double number(const std::string& key, double fallback, double lower, bool lower_open,
                double upper = INFINITY) {
    accepted_.insert(key);
    if (!has(key)) return fallback;
    const toml::node& node = *table_->get(key);
    double v = 0.0;
    if (auto f = node.value_exact<double>())
      v = *f;
    else if (auto i = node.value_exact<std::int64_t>())
      v = static_cast<double>(*i);
    else
      fail(key, "expected a number");
    const bool low_ok = lower_open ? v > lower : v >= lower;
    if (!std::isfinite(v) || !low_ok || v > upper)
      fail(key, fmt::format("is {}, but must be {} {}{}", v, lower_open ? ">" : ">=", lower,
                            std::isfinite(upper) ? fmt::format(" and <= {}", upper) : ""));
    return v;
  }
  std::optional<double> optional_number(const std::string& key, double lower) {
    if (!has(key)) {
      accepted_.insert(key);
      return std::nullopt;
    }
    return number(key, 0.0, lower, false);
  }
  std::uint64_t integer(const std::string& key, std::uint64_t fallback, std::int64_t lower) {
    accepted_.insert(key);
    if (!has(key)) return fallback;
    auto i = table_->get(key)->value_exact<std::int64_t>();
    if (!i) fail(key, "expected an integer");
    if (*i < lower) fail(key, fmt::format("is {}, but must be >= {}", *i, lower));
    return static_cast<std::uint64_t>(*i);
  }
  std::string text(const std::string& key, const std::string& fallback) {
    accepted_.insert(key);
    if (!has(key)) return fallback;
    auto s = table_->get(key)->value_exact<std::string>();
    if (!s) fail(key, "expected a string");
    return *s;
  }
  bool flag(const std::string& key, bool fallback) {
    accepted_.insert(key);
    if (!has(key)) return fallback;
    auto b = table_->get(key)->value_exact<bool>();
    if (!b) fail(key, "expected true or false");
    return *b;
  }
  fs::path file(const std::string& key, const fs::path& base) {
    const std::string name = text(key, "");
    if (name.empty()) fail(key, "expected a file name");
    fs::path p(name);
    if (p.is_relative()) p = base / p;
    if (!fs::is_regular_file(p))
      fail(key, fmt::format("file '{}' does not exist (relative names are resolved against {})",
                            p.string(), base.string()));
    return p.lexically_normal();
  }
  std::vector<double> numbers(const std::string& key, std::vector<double> fallback) {
    accepted_.insert(key);
    if (!has(key)) return fallback;
    const toml::array* a = table_->get(key)->as_array();
    if (!a || a->empty()) fail(key, "expected a non-empty array of numbers");
    std::vector<double> out;
    for (const auto& e : *a) {
      auto v = e.value<double>();
      if (!v || !(*v > 0.0 && *v < 1.0)) fail(key, "expected numbers in (0, 1)");
      out.push_back(*v);
    }
    return out;
  }
  void reject_unknown() const {
    if (!table_) return;
    for (const auto& [k, node] : *table_) {
      const std::string key(k.str());
      if (accepted_.count(key)) continue;
      std::string list;
      for (const auto& a : accepted_) list += (list.empty() ? "" : ", ") + a;
      fail(key, fmt::format("unknown key (numbers carry their unit in the key name); accepted: {}",
                            list));
    }
  }

 private:
  const toml::table* table_;
  std::string name_;
  const std::string& source_;
  std::set<std::string> accepted_;
};

}  // namespace

VerifyConfig parse_verify_config(std::string_view toml_text, const std::string& source,
                                 const fs::path& base_dir) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: {}", source, e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
  const std::set<std::string> tables{"specimen", "materials", "strength", "loading", "analysis"};
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    if (!tables.count(key) || !node.is_table())
      throw ConfigError(fmt::format(
          "{}:{}:{}: unknown top-level key or not a table: '{}' (expected [specimen], [materials], "
          "[strength], [loading], [analysis])",
          source, node.source().begin.line, node.source().begin.column, key));
  }
  for (const char* required : {"specimen", "materials", "strength"})
    if (!root.contains(required))
      throw ConfigError(fmt::format("{}: missing table [{}]", source, required));

  VerifyConfig c;
  c.source = source;

  Table sp(root["specimen"].as_table(), "specimen", source);
  const std::string kind = sp.text("kind", "synthetic");
  if (kind == "synthetic") {
    c.specimen.kind = SpecimenConfig::Kind::synthetic;
    c.specimen.gradation = sp.file("gradation", base_dir);
  } else if (kind == "image") {
    c.specimen.kind = SpecimenConfig::Kind::image;
    c.specimen.image = sp.file("image", base_dir);
  } else {
    sp.fail("kind", fmt::format("is '{}', but must be \"synthetic\" or \"image\"", kind));
  }
  c.specimen.aggregate_dark = sp.flag("aggregate_dark", false);
  c.specimen.pixel_m = sp.number("pixel_mm", 1.0, 0.0, true, 10.0) * 1e-3;
  c.specimen.geometry = sp.text("geometry", "disk100");
  if (c.specimen.geometry != "disk100")
    sp.fail("geometry", fmt::format("is '{}', but the IDT of the verification needs \"disk100\"",
                                    c.specimen.geometry));
  c.specimen.seed = sp.integer("seed", 7, 0);
  c.specimen.area_fraction = sp.number("area_fraction", 0.45, 0.0, true, 0.9);
  c.specimen.void_fraction = sp.number("void_fraction", 0.0, 0.0, false, 0.5);
  c.specimen.touch_probability = sp.number("touch_probability", 0.0, 0.0, false, 1.0);
  sp.reject_unknown();

  Table ma(root["materials"].as_table(), "materials", source);
  c.materials = ma.file("file", base_dir);
  c.thickness_m = ma.number("thickness_mm", 50.0, 0.0, true) * 1e-3;
  ma.reject_unknown();

  Table st(root["strength"].as_table(), "strength", source);
  if (st.has("lab_csv")) {
    c.strength.lab_csv = st.file("lab_csv", base_dir);
    c.strength.column = st.text("column", "strength_N");
    for (const char* k : {"mean_N", "sd_N"})
      if (st.has(k)) st.fail(k, "give either lab_csv or mean_N/sd_N, not both");
  } else {
    for (const char* k : {"mean_N", "sd_N", "min_N", "max_N"})
      if (!st.has(k)) st.fail(k, "missing (without lab_csv, give mean_N, sd_N, min_N, max_N)");
    c.strength.mean_n = st.number("mean_N", 0.0, 0.0, true);
    c.strength.sd_n = st.number("sd_N", 0.0, 0.0, true);
  }
  st.text("column", "");  // accepted (with lab_csv)
  st.text("lab_csv", "");
  c.strength.min_n = st.optional_number("min_N", 0.0);
  c.strength.max_n = st.optional_number("max_N", 0.0);
  if (c.strength.min_n && c.strength.max_n && !(*c.strength.max_n > *c.strength.min_n))
    st.fail("max_N",
            fmt::format("is {}, but must be > min_N = {}", *c.strength.max_n, *c.strength.min_n));
  c.strength.particle_load_n = st.optional_number("particle_load_N", 0.0);
  if (c.strength.particle_load_n && !(*c.strength.particle_load_n > 0.0))
    st.fail("particle_load_N", "is 0, but must be > 0");
  c.strength.seed = st.integer("seed", 11, 0);
  st.reject_unknown();

  Table lo(root["loading"].as_table(), "loading", source);
  c.loading.velocity_m_s = lo.number("velocity_mm_s", 50.0, 0.0, true) * 1e-3;
  c.loading.stop_fraction = lo.number("stop_fraction", 0.7, 0.0, true, 0.99);
  c.loading.max_displacement_m = lo.number("max_displacement_mm", 2.0, 0.0, true) * 1e-3;
  c.loading.max_steps = lo.integer("max_steps", 400000, 1);
  c.loading.record_every = lo.integer("record_every", 20, 1);
  c.loading.snapshot_every = lo.integer("snapshot_every", 200, 1);
  c.loading.unbreakable_factor = lo.number("unbreakable_factor", 10.0, 1.0, false);
  c.loading.threads = static_cast<int>(lo.integer("threads", 0, 0));
  lo.reject_unknown();

  Table an(root["analysis"].as_table(), "analysis", source);
  const std::string mf = an.text("max_force", "tension_or_shear");
  if (mf == "tension_or_shear")
    c.analysis.max_force = dem::MaxForceDefinition::tension_or_shear;
  else if (mf == "magnitude")
    c.analysis.max_force = dem::MaxForceDefinition::magnitude;
  else
    an.fail("max_force",
            fmt::format("is '{}', but must be \"tension_or_shear\" or \"magnitude\"", mf));
  c.analysis.force_bins = an.integer("force_bins", 0, 0);
  c.analysis.force_fit_quantile = an.number("force_fit_quantile", 0.99, 0.0, true, 1.0);
  c.analysis.parting_tolerance = an.number("parting_tolerance", 0.05, 0.0, true, 1.0);
  c.analysis.breakage_levels = an.numbers("breakage_levels", c.analysis.breakage_levels);
  an.reject_unknown();
  return c;
}

VerifyConfig load_verify_config(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(fmt::format("{}: cannot read the config file", path.string()));
  std::ostringstream text;
  text << in.rdbuf();
  const fs::path base = path.has_parent_path() ? path.parent_path() : fs::path(".");
  return parse_verify_config(text.str(), path.string(), base);
}

std::string_view default_config_text() {
  return R"(# Embedded default of `mixlab demo`. Relative names resolve against data/.
# The hard-limestone Superpave-C of the mixture analyses: its design specimen (seed 1, 4 % voids,
# stone contacts as in data/gradations/volumetrics.csv) and the preset calibrated on it, in the
# shares convention (docs/mixture-model.md).
[specimen]
kind = "synthetic"
gradation = "gradations/superpave-c.csv"
pixel_mm = 2.0          # 2 mm disks: ~2,000 disks (docs/design.md: the seed's elements were a few mm)
geometry = "disk100"
seed = 1
area_fraction = 0.45
void_fraction = 0.04
touch_probability = 0.5

[materials]
file = "materials/presets/mixture-hard_limestone-Superpave-C-shares.toml"
thickness_mm = 50.0

[strength]
# Seed Table 5.5, hard limestone, Superpave-C: normal bond-strength input of the DEM (N), which
# the seed says tracks the single-particle crushing loads (table 5.4, figure 5.14). The preset's
# AA bonds stand for hard limestone's mean crushing load, 171 N (table 5.4); h is converted to the
# preset's resolution by the same factor (AA bond / 171 N).
mean_N = 149.0
sd_N = 60.0
min_N = 0.0
max_N = 349.0
particle_load_N = 171.0
seed = 11

[loading]
# The preset's calibration rate (docs/analyses.md "Loading rate": converged for Superpave-C).
velocity_mm_s = 3.125
max_steps = 1500000
stop_fraction = 0.7
max_displacement_mm = 2.0
snapshot_every = 200

[analysis]
max_force = "tension_or_shear"
force_fit_quantile = 0.99   # NLS histogram on [0, 99 % quantile]: the forces reach 15x their mean
parting_tolerance = 0.05
)";
}

}  // namespace mixlab::workflows
