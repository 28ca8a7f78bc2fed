#include "mixlab/reproduce/plan.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "appkit/atomic_file.h"
#include "appkit/mixture_defaults.h"

namespace mixlab::reproduce {
namespace fs = std::filesystem;

namespace {

// The shares convention: the presets whose aggregate strengths follow the crushing loads and
// whose crack split was fitted to the seed's (docs/mixture-model.md).
constexpr const char* convention = "shares";

// fmt writes a double as the shortest text that reads back to it: 2, 1, 0.5.
std::string pixel_text(double pixel_mm) {
  return fmt::format("{}", pixel_mm);
}

// Common options of the mixture analyses at the report's resolution.
std::vector<std::string> analysis_args(const std::string& command, const std::string& aggregate,
                                       double pixel_mm) {
  return {command,        "--aggregates", aggregate, "--pixel-mm", pixel_text(pixel_mm),
          "--convention", convention};
}

std::map<std::string, std::vector<apps::TableMixture>> mixtures_by_aggregate(double pixel_mm) {
  std::map<std::string, std::vector<apps::TableMixture>> out;
  for (auto& m : apps::table_mixtures({}, convention, pixel_mm))
    if (m.missing.empty()) out[m.aggregate].push_back(std::move(m));
  return out;
}

toml::table read_toml(const fs::path& file) {
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw std::runtime_error(fmt::format("{}: {}", file.string(), e.description()));
  }
}

// The verify configurations of the eight chapter V cases (data/examples/verify/<case>.toml).
std::vector<std::string> verify_cases(const fs::path& data_dir) {
  std::vector<std::string> cases;
  for (const auto& e : fs::directory_iterator(data_dir / "examples" / "verify"))
    if (e.path().extension() == ".toml" && e.path().stem() != "default")
      cases.push_back(e.path().stem().string());
  std::sort(cases.begin(), cases.end());
  return cases;
}

// "<stem>-<P>mm" beside `preset` (e.g. mixture-granite-Superpave-C-shares-1mm.toml at 1 mm), or
// `preset` itself when there is none: verify then converts it to the specimen's pixel size.
fs::path preset_at(const fs::path& preset, double pixel_mm) {
  const fs::path own =
      preset.parent_path() / fmt::format("{}-{}mm.toml", preset.stem().string(), pixel_mm);
  return fs::exists(own) ? own : preset;
}

// A chapter V verify config at `pixel_mm`: the shipped one with its relative paths made absolute,
// [specimen] pixel_mm replaced and the preset of that pixel size where there is one.
std::string verify_config_at(const fs::path& shipped, double pixel_mm) {
  std::ifstream in(shipped);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read", shipped.string()));
  std::string out = fmt::format("# {} at {} mm pixels (written by mixlab reproduce)\n",
                                shipped.filename().string(), pixel_mm);
  for (std::string line; std::getline(in, line);) {
    const auto quote = line.find("= \"../");
    if (line.rfind("pixel_mm =", 0) == 0) {
      line = fmt::format("pixel_mm = {}", pixel_mm);
    } else if (quote != std::string::npos) {
      const std::string relative = line.substr(quote + 3, line.size() - quote - 4);
      fs::path file = fs::weakly_canonical(shipped.parent_path() / relative);
      if (line.rfind("file =", 0) == 0) file = preset_at(file, pixel_mm);
      line = line.substr(0, quote) + "= \"" + file.string() + "\"";
    }
    out += line + "\n";
  }
  return out;
}

}  // namespace

std::vector<std::string> prepare_inputs(const PlanOptions& options) {
  const auto by_aggregate = mixtures_by_aggregate(options.pixel_mm);
  auto superpave = [&](const std::string& aggregate) -> const apps::TableMixture* {
    const auto it = by_aggregate.find(aggregate);
    if (it == by_aggregate.end()) return nullptr;
    for (const auto& m : it->second)
      if (m.mixture == "Superpave-C") return &m;
    return nullptr;
  };
  const apps::TableMixture* base = superpave("hard_limestone");
  if (base == nullptr)
    throw std::runtime_error(
        fmt::format("no hard_limestone-Superpave-C-{} preset calibrated at {} mm", convention,
                    pixel_text(options.pixel_mm)));
  for (const auto& c : verify_cases(options.data_dir))
    apps::write_file_atomic(
        options.inputs_dir / ("verify-" + c + ".toml"),
        verify_config_at(options.data_dir / "examples" / "verify" / (c + ".toml"),
                         options.pixel_mm));
  const toml::table matrix = read_toml(base->materials);
  std::vector<std::string> written;
  for (const auto& [aggregate, rows] : by_aggregate) {
    const apps::TableMixture* own = superpave(aggregate);
    if (aggregate == "hard_limestone" || own == nullptr) continue;
    const toml::table stone = read_toml(own->materials);
    toml::table swapped = matrix;
    swapped.insert_or_assign("aggregate", *stone["aggregate"].as_table());
    toml::table contact = *matrix["contact"].as_table();
    contact.insert_or_assign("AA", *stone["contact"]["AA"].as_table());
    swapped.insert_or_assign("contact", contact);
    for (const char* optional : {"stone_contacts", "mineral_grains"}) {
      swapped.erase(optional);
      if (const auto* t = stone[optional].as_table()) swapped.insert_or_assign(optional, *t);
    }
    std::ostringstream text;
    text << "# " << aggregate << " Superpave-C predicted: the matrix (MM, AM) of "
         << base->materials.filename().string()
         << ",\n# the aggregate ([aggregate], [contact.AA]) of "
         << own->materials.filename().string() << ". Written by mixlab reproduce.\n"
         << swapped << "\n";
    apps::write_file_atomic(options.inputs_dir / ("predicted-" + aggregate + ".toml"), text.str());
    written.push_back(aggregate);
  }
  return written;
}

std::vector<Job> reproduce_plan(const PlanOptions& options) {
  const auto by_aggregate = mixtures_by_aggregate(options.pixel_mm);
  const std::string pixel = pixel_text(options.pixel_mm);
  const std::string velocity = "3.125", max_steps = "1500000";
  std::vector<Job> jobs;
  for (const auto& [aggregate, rows] : by_aggregate) {
    const auto n = static_cast<double>(rows.size());
    jobs.push_back(
        {"cracks-" + aggregate, analysis_args("cracks", aggregate, options.pixel_mm), false, n});
    jobs.push_back({"forces-" + aggregate, analysis_args("forces", aggregate, options.pixel_mm),
                    false, 2.5 * n});
    Job v{"variability-" + aggregate, analysis_args("variability", aggregate, options.pixel_mm),
          true, n * (options.variability_repeats + 1)};
    v.args.insert(v.args.end(),
                  {"--repeats", std::to_string(options.variability_repeats), "--threads", "1"});
    jobs.push_back(v);
  }
  const std::string repeats = std::to_string(options.blend_repeats);
  for (const char* ratio : {"1.70", "2.13"}) {
    Job b{std::string("blend-4.1-") + ratio,
          {"blend", "--seed-table", "4.1", "--ratios", ratio, "--pixel-mm", pixel, "--repeats",
           repeats, "--threads", "1"},
          true,
          2.0 * (2 + 4 * options.blend_repeats)};
    jobs.push_back(b);
  }
  jobs.push_back({"blend-4.2",
                  {"blend", "--seed-table", "4.2", "--pixel-mm", pixel, "--repeats", repeats,
                   "--threads", "1"},
                  true,
                  2.0 * (2 + 3 * options.blend_repeats)});
  jobs.push_back(
      {"crush",
       {"crush", "--cases", (options.data_dir / "examples" / "chapter5-cases.csv").string()},
       false,
       0.1,
       false});
  for (const auto& c : verify_cases(options.data_dir))
    jobs.push_back(
        {"verify-" + c,
         {"verify", "--config", (options.inputs_dir / ("verify-" + c + ".toml")).string()},
         false,
         3.0});
  // The swapped-aggregate runs: prepare_inputs() writes their materials for each aggregate with a
  // Superpave-C preset, when hard limestone has one.
  auto has_superpave = [&](const std::string& aggregate) {
    const auto it = by_aggregate.find(aggregate);
    return it != by_aggregate.end() &&
           std::any_of(it->second.begin(), it->second.end(),
                       [](const apps::TableMixture& m) { return m.mixture == "Superpave-C"; });
  };
  const auto vol = apps::read_volumetrics(options.data_dir / "gradations" / "volumetrics.csv");
  for (const auto& [aggregate, rows] : by_aggregate) {
    if (aggregate == "hard_limestone" || !has_superpave("hard_limestone") ||
        !has_superpave(aggregate))
      continue;
    jobs.push_back(
        {"predicted-" + aggregate,
         {"lab", "idt", "--specimen",
          apps::design_specimen("superpave-c", vol.at("superpave-c"), options.pixel_mm, 1),
          "--materials", (options.inputs_dir / ("predicted-" + aggregate + ".toml")).string(),
          "--velocity-mm-s", velocity, "--max-steps", max_steps, "--no-stages", "--no-vtk",
          "--threads", "1"},
         false,
         1.0});
  }
  std::stable_sort(jobs.begin(), jobs.end(),
                   [](const Job& a, const Job& b) { return a.cost > b.cost; });
  return jobs;
}

}  // namespace mixlab::reproduce
