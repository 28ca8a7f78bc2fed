// mixlab presets [--json]: the shipped materials presets, one file a row: the name --materials
// takes, the kind, the [calibration] pixel size, the calibration target (appkit/presets.h).
#include <memory>

#include <fmt/core.h>

#include "appkit/presets.h"
#include "appkit/run_info.h"
#include "commands.h"

namespace mixlab::apps {

void add_presets_command(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("presets",
                                     "list the shipped materials presets (names for --materials, "
                                     "pixel sizes, calibration targets)");
  cmd->add_flag("--json", *json, "print them as a JSON array");
  cmd->callback([json] {
    const std::vector<PresetInfo> presets = list_presets();
    if (*json) {
      fmt::print("{}", to_json_text(presets_json(presets)));
      return;
    }
    std::size_t width = 4;
    for (const auto& p : presets)
      width = std::max(width, (p.by_name ? p.name : p.file_name).size());
    fmt::print("{:<{}}  {:<9}  {:>8}  {}\n", "name", width, "kind", "pixel_mm",
               "calibration target (file)");
    for (const auto& p : presets) {
      const std::string pixel = p.pixel_mm > 0.0 ? fmt::format("{:g}", p.pixel_mm) : "-";
      std::string target = p.calibration_target.empty() ? "-" : p.calibration_target;
      if (p.status != "calibrated" && p.status != "no calibration target")
        target += " [" + p.status + "]";
      fmt::print("{:<{}}  {:<9}  {:>8}  {} ({}.toml)\n", p.by_name ? p.name : p.file_name, width,
                 p.kind, pixel, target, p.file_name);
    }
    fmt::print(
        "--materials NAME takes the file of that name calibrated nearest to the specimen's pixel "
        "size; "
        "presets folder: {}\n",
        (data_dir() / "materials" / "presets").string());
  });
}

}  // namespace mixlab::apps
