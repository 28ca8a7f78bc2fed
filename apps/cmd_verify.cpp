// mixlab verify / mixlab report: the DEM against the analytic fracture probability.
//
//   mixlab verify --config data/examples/verify/hard_limestone_superpave.toml --out out/v
//   mixlab report out/v        # rebuilds out/v/report.html from report.json and the CSVs
//
// The workflow lives in apps/workflows (verify.h, report.h, run.h; docs/verify.md); this file is
// the edge: options, progress on stderr, exit codes (a bad config is a std::invalid_argument,
// which main() turns into one error line and exit 2).
#include <memory>

#include <fmt/core.h>

#include "appkit/output_folder.h"
#include "appkit/run_info.h"
#include "cmd_lab_shared.h"
#include "commands.h"
#include "mixlab/workflows/report.h"
#include "mixlab/workflows/run.h"

namespace mixlab::apps {

void add_verify_commands(CLI::App& app) {
  struct Args {
    std::string config, out;
    bool json = false, quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* v = app.add_subcommand(
      "verify", "DEM against the analytic fracture probability (seed chapter V)");
  v->add_option("--config", a->config, "verification config (TOML, see data/examples/verify/)")
      ->required();
  v->add_option("--out", a->out, "output folder (default out/verify-<timestamp>)");
  v->add_flag("--json", a->json, "print the comparison and breakage limits as JSON on stdout");
  v->add_flag("--quiet", a->quiet, "no progress on stderr");
  v->callback([a] {
    const workflows::VerifyConfig config = workflows::load_verify_config(a->config);
    check_specimen_fits(
        fmt::format("{}: [specimen] pixel_mm = {}", a->config, config.specimen.pixel_m * 1e3),
        dem::specimen::Geometry::disk100, config.specimen.pixel_m, true);
    // Checked before any work; a failed run's files are removed again (appkit/output_folder.h).
    const OutputFolder folder(a->out.empty() ? default_out_dir("verify")
                                             : std::filesystem::path(a->out));
    const std::filesystem::path& out = folder.path();
    nlohmann::json summary;
    std::function<void(const workflows::VerifyProgress&)> progress;
    if (!a->quiet) progress = workflows::progress_printer(stderr);
    const auto html = workflows::verify_to_folder(config, out, progress, &summary);
    if (!a->quiet) fmt::print(stderr, "\n");
    if (a->json) {
      summary["report"] = html.string();
      fmt::print("{}", to_json_text(summary));
    } else {
      fmt::print("report: {}\n", html.string());
    }
  });

  auto dir = std::make_shared<std::string>();
  CLI::App* r =
      app.add_subcommand("report", "rebuild a verify report (report.html) from its saved results");
  r->add_option("DIR", *dir, "output folder of a verify run")->required();
  r->callback([dir] { fmt::print("report: {}\n", workflows::build_report(*dir).string()); });
}

}  // namespace mixlab::apps
