#include "mixlab/dem/materials.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "mixlab/dem/errors.h"
#include "text.h"

namespace mixlab::dem {
namespace {

// A key the format knows: its name, the factor to SI, whether it must be > 0 (else >= 0), and a
// plausible range in the key's own unit. The range catches unit slips that the sign cannot (a
// density of 2.7 is g/cm^3 written in a kg/m^3 key): 100-25,000 kg/m^3 spans foams to tungsten;
// Coulomb friction coefficients of real materials stay below about 2, so 10 is generous.
struct KeySpec {
  std::string_view name;
  double to_si;
  bool positive;
  double plausible_min = 0.0;
  double plausible_max = std::numeric_limits<double>::infinity();
};

// Bare names that users write without a unit, mapped to the spelling they should use.
const std::map<std::string, std::string, std::less<>> unitless_hints{
    {"kn", "kn_N_per_m"},
    {"ks", "ks_N_per_m"},
    {"density", "density_kg_per_m3"},
    {"rho", "density_kg_per_m3"},
    {"bond_normal", "bond_normal_N"},
    {"bond_shear", "bond_shear_N"},
    {"n_bond", "bond_normal_N"},
    {"s_bond", "bond_shear_N"},
    {"pixel", "pixel_mm"},
    {"thickness", "thickness_mm"},
    {"size", "size_mm"},
    {"friction", "friction_coefficient"},
    {"mu", "friction_coefficient"}};

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw DemInputError(source_ + ": " + where + ": " + what);
  }

  std::string line_of(const toml::node& n) const {
    const auto& s = n.source();
    return s.begin.line > 0 ? detail::format(" (line {})", s.begin.line) : std::string{};
  }

  // Reads the keys of `table` named `path`, checking that every key is one of `specs`.
  std::map<std::string, double, std::less<>> read(const toml::table& table, const std::string& path,
                                                  const std::vector<KeySpec>& specs) const {
    std::map<std::string, double, std::less<>> out;
    for (auto&& [key, node] : table) {
      const std::string k(key.str());
      const KeySpec* spec = nullptr;
      for (const KeySpec& s : specs)
        if (s.name == k) spec = &s;
      if (!spec) {
        std::string expected;
        for (const KeySpec& s : specs)
          expected += (expected.empty() ? "" : ", ") + std::string(s.name);
        const auto hint = unitless_hints.find(k);
        if (hint != unitless_hints.end())
          fail(path + "." + k + line_of(node), "key has no unit in its name; write " +
                                                   hint->second + " (expected one of: " + expected +
                                                   ")");
        fail(path + "." + k + line_of(node), "unknown key (expected one of: " + expected + ")");
      }
      const auto v = node.value<double>();
      if (!v) fail(path + "." + k + line_of(node), "expected a number");
      if (!std::isfinite(*v) || (spec->positive ? !(*v > 0.0) : !(*v >= 0.0)))
        fail(path + "." + k + line_of(node),
             detail::format("value is {}, but must be {}", *v, spec->positive ? "> 0" : ">= 0"));
      if (*v < spec->plausible_min || *v > spec->plausible_max)
        fail(path + "." + k + line_of(node),
             detail::format("value is {}, outside the plausible range [{}, {}]; check the unit "
                            "in the key name",
                            *v, spec->plausible_min, spec->plausible_max));
      if (out.count(std::string(spec->name))) fail(path + "." + k, "given twice");
      out[std::string(spec->name)] = *v * spec->to_si;
    }
    return out;
  }

  // Merges two spellings of one quantity (e.g. bond_normal_N / bond_normal_kN) into `name`.
  static void merge(std::map<std::string, double, std::less<>>& m, const std::string& name,
                    const std::string& alt) {
    const auto a = m.find(alt);
    if (a != m.end()) {
      m[name] = a->second;
      m.erase(a);
    }
  }

  const toml::table* table_at(const toml::table& root, std::string_view key,
                              const std::string& path) const {
    const toml::node* n = root.get(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(path + line_of(*n), "expected a table");
    return n->as_table();
  }

  double required(const std::map<std::string, double, std::less<>>& m, const std::string& path,
                  const std::string& key) const {
    const auto it = m.find(key);
    if (it == m.end()) fail(path, "missing key " + key);
    return it->second;
  }

 private:
  std::string source_;
};

// The file's tables: the whole file parsed, and every top-level key one of the known tables.
toml::table parse_root(const Reader& rd, std::string_view text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    rd.fail(detail::format("line {}, column {}", e.source().begin.line, e.source().begin.column),
            std::string(e.description()));
  }
  for (auto&& [key, node] : root) {
    const std::string k(key.str());
    if (k != "aggregate" && k != "matrix" && k != "wall" && k != "contact" && k != "calibration" &&
        k != "mineral_grains" && k != "stone_contacts")
      rd.fail(k + rd.line_of(node),
              "unknown table (expected aggregate, matrix, wall, contact, calibration, "
              "mineral_grains, stone_contacts)");
  }
  return root;
}

// [aggregate] and [matrix] (at least one), then [wall].
void read_phases_and_wall(const Reader& rd, const toml::table& root, Materials& mat) {
  const std::vector<KeySpec> ball_keys{{"density_kg_per_m3", 1.0, true, 100.0, 25000.0},
                                       {"kn_N_per_m", 1.0, true},
                                       {"ks_N_per_m", 1.0, true}};
  for (Phase p : {Phase::aggregate, Phase::matrix}) {
    const std::string name(to_string(p));
    const toml::table* t = rd.table_at(root, name, name);
    if (!t) continue;
    const auto m = rd.read(*t, name, ball_keys);
    PhaseMaterial& pm = mat.phase[static_cast<std::size_t>(p)];
    pm.density = rd.required(m, name, "density_kg_per_m3");
    pm.kn = rd.required(m, name, "kn_N_per_m");
    pm.ks = rd.required(m, name, "ks_N_per_m");
    pm.present = true;
  }
  if (!mat.phase[0].present && !mat.phase[1].present)
    rd.fail("file", "needs an [aggregate] or a [matrix] table");
  if (const toml::table* t = rd.table_at(root, "wall", "wall")) {
    const auto m = rd.read(*t, "wall", {{"kn_N_per_m", 1.0, true}, {"ks_N_per_m", 1.0, true}});
    mat.wall_kn = rd.required(m, "wall", "kn_N_per_m");
    mat.wall_ks = rd.required(m, "wall", "ks_N_per_m");
    mat.has_wall = true;
  }
}

// [contact.AA], [contact.MM], [contact.AM] (each required when both its phases are given) and
// [contact.wall]; the ball-ball stiffnesses are the series values of the phases'.
void read_contacts(const Reader& rd, const toml::table& root, Materials& mat) {
  const std::vector<KeySpec> contact_keys{{"friction_coefficient", 1.0, false, 0.0, 10.0},
                                          {"bond_normal_N", 1.0, false},
                                          {"bond_normal_kN", 1e3, false},
                                          {"bond_shear_N", 1.0, false},
                                          {"bond_shear_kN", 1e3, false}};
  const toml::table* contacts = rd.table_at(root, "contact", "contact");
  if (contacts) {
    for (auto&& [key, node] : *contacts) {
      const std::string k(key.str());
      if (k != "AA" && k != "MM" && k != "AM" && k != "wall")
        rd.fail("contact." + k + rd.line_of(node),
                "unknown contact type (expected AA, MM, AM, wall)");
    }
  }
  const PhaseMaterial& agg = mat.phase[static_cast<std::size_t>(Phase::aggregate)];
  const PhaseMaterial& mtx = mat.phase[static_cast<std::size_t>(Phase::matrix)];
  struct Row {
    const char* name;
    ContactType type;
    const PhaseMaterial* a;
    const PhaseMaterial* b;
  };
  for (const Row& row : {Row{"AA", ContactType::aggregate_aggregate, &agg, &agg},
                         Row{"MM", ContactType::matrix_matrix, &mtx, &mtx},
                         Row{"AM", ContactType::aggregate_matrix, &agg, &mtx}}) {
    ContactParams& cp = mat.contacts[row.type];
    if (row.a->present && row.b->present) {
      cp.kn = series_stiffness(row.a->kn, row.b->kn);
      cp.ks = series_stiffness(row.a->ks, row.b->ks);
    }
    const std::string path = std::string("contact.") + row.name;
    const toml::table* t = contacts ? rd.table_at(*contacts, row.name, path) : nullptr;
    if (!t) {
      if (row.a->present && row.b->present) rd.fail(path, "missing table (both phases are given)");
      continue;
    }
    auto m = rd.read(*t, path, contact_keys);
    if (m.count("bond_normal_N") && m.count("bond_normal_kN"))
      rd.fail(path, "bond_normal given twice");
    if (m.count("bond_shear_N") && m.count("bond_shear_kN"))
      rd.fail(path, "bond_shear given twice");
    Reader::merge(m, "bond_normal_N", "bond_normal_kN");
    Reader::merge(m, "bond_shear_N", "bond_shear_kN");
    cp.friction = rd.required(m, path, "friction_coefficient");
    cp.bond_normal = rd.required(m, path, "bond_normal_N");
    cp.bond_shear = rd.required(m, path, "bond_shear_N");
  }
  if (const toml::table* t = contacts ? rd.table_at(*contacts, "wall", "contact.wall") : nullptr) {
    const auto m = rd.read(*t, "contact.wall", {{"friction_coefficient", 1.0, false, 0.0, 10.0}});
    const double mu = rd.required(m, "contact.wall", "friction_coefficient");
    mat.contacts[ContactType::aggregate_wall].friction = mu;
    mat.contacts[ContactType::matrix_wall].friction = mu;
  }
}

// The optional tables: [calibration], [mineral_grains] and [stone_contacts] (the last two need
// the aggregate).
void read_optional_tables(const Reader& rd, const toml::table& root, Materials& mat) {
  const bool aggregate = mat.phase[static_cast<std::size_t>(Phase::aggregate)].present;
  if (const toml::table* t = rd.table_at(root, "calibration", "calibration")) {
    const auto m =
        rd.read(*t, "calibration", {{"pixel_mm", 1.0, true}, {"thickness_mm", 1.0, true}});
    if (m.count("pixel_mm")) mat.pixel_mm = m.at("pixel_mm");
    if (m.count("thickness_mm")) mat.thickness_mm = m.at("thickness_mm");
  }
  if (const toml::table* t = rd.table_at(root, "mineral_grains", "mineral_grains")) {
    if (!aggregate) rd.fail("mineral_grains", "needs an [aggregate] table (grains are the rock's)");
    // A grain below 10 um or above 100 mm is a unit slip (size_mm written in m or in um); the
    // factor is a strength ratio >= 1 (1: the grains are not there).
    const auto m =
        rd.read(*t, "mineral_grains",
                {{"size_mm", 1.0, true, 0.01, 100.0}, {"bond_factor", 1.0, true, 1.0, 1e9}});
    MineralGrains g;
    g.size_mm = rd.required(m, "mineral_grains", "size_mm");
    g.bond_factor = rd.required(m, "mineral_grains", "bond_factor");
    mat.mineral_grains = g;
  }
  if (const toml::table* t = rd.table_at(root, "stone_contacts", "stone_contacts")) {
    if (!aggregate) rd.fail("stone_contacts", "needs an [aggregate] table (they join its grains)");
    const auto m = rd.read(*t, "stone_contacts",
                           {{"bond_normal_N", 1.0, true},
                            {"bond_normal_kN", 1e3, true},
                            {"bond_shear_N", 1.0, true},
                            {"bond_shear_kN", 1e3, true}});
    auto merged = m;
    Reader::merge(merged, "bond_normal_N", "bond_normal_kN");
    Reader::merge(merged, "bond_shear_N", "bond_shear_kN");
    mat.stone_contacts = StoneContacts{rd.required(merged, "stone_contacts", "bond_normal_N"),
                                       rd.required(merged, "stone_contacts", "bond_shear_N")};
  }
}

}  // namespace

Materials parse_materials(std::string_view text, const std::string& source) {
  const Reader rd(source);
  const toml::table root = parse_root(rd, text, source);
  Materials mat;
  mat.source = source;
  read_phases_and_wall(rd, root, mat);
  read_contacts(rd, root, mat);
  read_optional_tables(rd, root, mat);
  return mat;
}

Materials load_materials(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DemInputError(path.string() + ": cannot open the materials file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_materials(text.str(), path.string());
}

}  // namespace mixlab::dem
