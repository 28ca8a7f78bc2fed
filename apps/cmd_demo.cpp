// mixlab demo: the main job on the embedded default. Runs `mixlab verify` on the
// embedded config (workflows::default_config_text(): the hard-limestone Superpave-C design
// specimen at 2 mm pixels on its shares preset at 3.125 mm/s, seed Table 5.5 hard limestone
// Superpave-C strengths converted like the preset's AA bonds) and prints where the report is.
// Progress goes to stderr; about 1.5 min (docs/verify.md).
//
//   mixlab demo [--out DIR] [--threads N] [--quiet]
#include <memory>

#include <fmt/core.h>

#include "appkit/output_folder.h"
#include "appkit/run_info.h"
#include "commands.h"
#include "mixlab/workflows/config.h"
#include "mixlab/workflows/run.h"

namespace mixlab::apps {

void add_demo_command(CLI::App& app) {
  struct Args {
    std::string out;
    int threads = 0;
    bool quiet = false;
    bool print_config = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("demo",
                                     "DEM against analytic fracture probability on the embedded "
                                     "default mixture (writes a report)");
  cmd->add_option("--out", a->out, "output folder (default out/demo-<timestamp>)");
  cmd->add_option("--threads", a->threads, "OpenMP threads (0 = default)")
      ->check(CLI::Range(0, 256));
  cmd->add_flag("--quiet", a->quiet, "no progress on stderr");
  cmd->add_flag("--print-config", a->print_config, "print the embedded config (TOML) and exit");
  cmd->callback([a] {
    if (a->print_config) {
      fmt::print("{}", workflows::default_config_text());
      return;
    }
    workflows::VerifyConfig config = workflows::parse_verify_config(
        workflows::default_config_text(), "embedded default config", data_dir());
    config.loading.threads = a->threads;
    // Checked before any work; a failed run's files are removed again (appkit/output_folder.h).
    const OutputFolder folder(a->out.empty() ? default_out_dir("demo")
                                             : std::filesystem::path(a->out));
    const std::filesystem::path& out = folder.path();
    if (!a->quiet)
      fmt::print(stderr,
                 "demo: {} (100 mm IDT, {:g} mm pixels, {:g} % voids, stone contacts {:g}) with "
                 "{}, {:g} mm/s; Table 5.5 strengths (mean {:g} N, sd {:g} N) x AA bond / {:g} N\n",
                 config.specimen.gradation.filename().string(), config.specimen.pixel_m * 1e3,
                 100.0 * config.specimen.void_fraction, config.specimen.touch_probability,
                 config.materials.filename().string(), config.loading.velocity_m_s * 1e3,
                 config.strength.mean_n, config.strength.sd_n,
                 config.strength.particle_load_n.value_or(1.0));
    std::function<void(const workflows::VerifyProgress&)> progress;
    if (!a->quiet) progress = workflows::progress_printer(stderr);
    nlohmann::json summary;
    const auto html = workflows::verify_to_folder(config, out, progress, &summary);
    if (!a->quiet) fmt::print(stderr, "\n");
    const nlohmann::json& cmp = summary.at("comparison");
    const std::string used = cmp.contains("as_given") ? "fitted g" : "empirical force distribution";
    const nlohmann::json& c = cmp.at(cmp.contains("as_given") ? "as_given" : "empirical");
    auto num = [](const nlohmann::json& v) {
      return v.is_number() ? fmt::format("{:.4g}", v.get<double>()) : "n/a";
    };
    fmt::print(
        "DEM vs analytic ({}): at low force (Fbar <= {} N) DEM - P is at most {}; within {} up to "
        "Fbar = {} N; "
        "the curves part at Fbar = {} N\n",
        used, num(c["low_force_upto_fbar_N"]), num(c["low_force_largest_difference_signed"]),
        num(c["largest_agreement_difference"]), num(c["agreement_upto_fbar_N"]),
        num(c["parting_fbar_N"]));
    fmt::print("report: {}\n", html.string());
  });
}

}  // namespace mixlab::apps
