#include "appkit/presets.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <fmt/core.h>
#include <fmt/format.h>
#include <toml++/toml.h>

#include "appkit/run_info.h"

namespace mixlab::apps {
namespace fs = std::filesystem;

namespace {

bool starts_with(const std::string& s, const std::string& head) {
  return s.rfind(head, 0) == 0;
}

// "target_idt_strength_kPa = 827, achieved ..." -> "IDT 827 kPa".
std::string target_text(const std::string& key, const std::string& value) {
  static const std::vector<std::pair<std::string, std::string>> known{
      {"idt_strength", "IDT"}, {"modulus", "modulus"}, {"ucs", "UCS"}, {"tensile", "tensile"}};
  const auto underscore = key.rfind('_');
  std::string what = underscore == std::string::npos ? key : key.substr(0, underscore);
  const std::string unit = underscore == std::string::npos ? "" : key.substr(underscore + 1);
  for (const auto& [k, label] : known)
    if (what == k) what = label;
  return unit.empty() ? fmt::format("{} {}", what, value)
                      : fmt::format("{} {} {}", what, value, unit);
}

// The "# target_<what>_<unit> = <value>" comment lines of the [calibration] table, joined.
std::string calibration_targets(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  bool in_calibration = false;
  std::vector<std::string> targets;
  static const std::regex target(R"(^#\s*target_([A-Za-z0-9_]+)\s*=\s*([-+0-9.eE]+))");
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '[') in_calibration = starts_with(line, "[calibration]");
    std::smatch m;
    if (in_calibration && std::regex_search(line, m, target))
      targets.push_back(target_text(m[1], m[2]));
  }
  return fmt::format("{}", fmt::join(targets, ", "));
}

PresetInfo describe(const fs::path& file) {
  PresetInfo p;
  p.file = file;
  p.file_name = file.stem().string();
  std::string base = p.file_name;
  const bool not_calibrated = base.find(".NOT-CALIBRATED") != std::string::npos ||
                              base.find(".UNCALIBRATED") != std::string::npos;
  const bool variant = base.find("-at-") != std::string::npos;
  for (const char* mark : {".NOT-CALIBRATED", ".UNCALIBRATED"})
    if (const auto at = base.find(mark); at != std::string::npos) base.erase(at);
  static const std::regex pixel_suffix(R"(-[0-9]+(\.[0-9]+)?mm$)");
  if (!variant) base = std::regex_replace(base, pixel_suffix, "");
  // The aggregate-strength convention: a "-particle" or "-shares" tag before the pixel suffix,
  // else the cores'.
  std::string convention = "cores";
  std::string untagged = base;
  for (const std::string tag : {"particle", "shares"}) {
    const std::string suffix = "-" + tag;
    if (base.size() > suffix.size() &&
        base.compare(base.size() - suffix.size(), suffix.size(), suffix) == 0) {
      convention = tag;
      untagged = base.substr(0, base.size() - suffix.size());
    }
  }
  if (starts_with(base, "mixture-")) {
    p.kind = "mixture";
    p.name = base.substr(8);
    const std::string body = untagged.substr(8);
    const auto dash = body.find('-');
    p.aggregate = body.substr(0, dash);
    if (dash != std::string::npos) p.mixture = body.substr(dash + 1);
    p.convention = convention;
  } else if (starts_with(base, "aggregate-")) {
    p.kind = "aggregate";
    p.name = base;
    p.aggregate = untagged.substr(10);
    p.convention = convention;
  } else {
    p.kind = base == "matrix" ? "matrix" : "other";
    p.name = base;
  }
  try {
    const toml::table t = toml::parse_file(file.string());
    if (const auto px = t["calibration"]["pixel_mm"].value<double>()) p.pixel_mm = *px;
  } catch (const toml::parse_error& e) {
    p.status = fmt::format("unreadable ({})", e.description());
  }
  p.calibration_target = calibration_targets(file);
  if (!p.status.empty()) {
    p.by_name = false;
  } else if (not_calibrated) {
    p.status = "not calibrated";
    p.by_name = false;
  } else if (variant) {
    p.status = "variant";
    p.by_name = false;
  } else {
    p.status = p.calibration_target.empty() ? "no calibration target" : "calibrated";
  }
  return p;
}

// Levenshtein distance, case-insensitive, for the "did you mean" list.
std::size_t distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::vector<PresetInfo> list_presets() {
  const fs::path dir = data_dir() / "materials" / "presets";
  std::vector<PresetInfo> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_regular_file() && entry.path().extension() == ".toml")
      out.push_back(describe(entry.path()));
  if (ec)
    throw std::runtime_error(
        fmt::format("cannot list the presets in {}: {}", dir.string(), ec.message()));
  std::sort(out.begin(), out.end(), [](const PresetInfo& a, const PresetInfo& b) {
    if (a.name != b.name) return a.name < b.name;
    if (a.pixel_mm != b.pixel_mm) return a.pixel_mm < b.pixel_mm;
    return a.file_name < b.file_name;
  });
  return out;
}

fs::path resolve_materials(const std::string& name_or_path, double pixel_mm) {
  if (name_or_path.empty())
    throw std::invalid_argument("--materials is empty (a TOML file or a preset name)");
  if (fs::is_regular_file(name_or_path)) return fs::path(name_or_path);
  const std::vector<PresetInfo> presets = list_presets();
  const PresetInfo* best = nullptr;
  double best_gap = std::numeric_limits<double>::infinity();
  // A name before a file name: "aggregate-hard_limestone" is both the name of the files at every
  // pixel size and the file name of the 2 mm one, and the pixel size must pick among them.
  for (const auto& p : presets) {
    if (!p.by_name || p.name != name_or_path) continue;
    // pixel_mm <= 0 (unknown): the coarsest file of the name.
    const double gap = pixel_mm > 0.0 && p.pixel_mm > 0.0
                           ? std::abs(std::log(p.pixel_mm / pixel_mm))
                           : -p.pixel_mm;
    if (best == nullptr || gap < best_gap) best = &p, best_gap = gap;
  }
  if (best != nullptr) return best->file;
  for (const auto& p : presets)
    if (p.file_name == name_or_path) return p.file;
  std::vector<std::pair<std::size_t, std::string>> near;
  for (const auto& p : presets) {
    const std::string& n = p.by_name ? p.name : p.file_name;
    if (std::none_of(near.begin(), near.end(), [&](const auto& x) { return x.second == n; }))
      near.emplace_back(distance(name_or_path, n), n);
  }
  std::stable_sort(near.begin(), near.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> names;
  for (std::size_t i = 0; i < near.size() && i < 5; ++i) names.push_back(near[i].second);
  throw std::invalid_argument(
      fmt::format("--materials: '{}' is neither a file nor a preset name (nearest presets: {}; "
                  "all: mixlab presets)",
                  name_or_path, fmt::join(names, ", ")));
}

nlohmann::json presets_json(const std::vector<PresetInfo>& presets) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& p : presets)
    out.push_back(
        {{"name", p.name},
         {"file_name", p.file_name},
         {"file", p.file.string()},
         {"kind", p.kind},
         {"convention", p.convention},
         {"pixel_mm", p.pixel_mm > 0.0 ? nlohmann::json(p.pixel_mm) : nlohmann::json(nullptr)},
         {"aggregate", p.aggregate},
         {"mixture", p.mixture},
         {"calibration_target", p.calibration_target},
         {"status", p.status},
         {"by_name", p.by_name}});
  return out;
}

}  // namespace mixlab::apps
