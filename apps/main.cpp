// mixlab: a virtual testing laboratory for asphalt mixtures. See README.md for one worked example
// per subcommand. main() owns the exit code; the libraries only throw.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <stdexcept>

#include <fmt/core.h>
#include <CLI/CLI.hpp>

#include "appkit/run_info.h"
#include "commands.h"

int main(int argc, char** argv) {
  // An installed program (P/bin/mixlab) loads the image codec module installed beside it
  // (P/lib/mixlab), not the build tree's, unless the caller named one.
  if (const char* codec = std::getenv("MIXLAB_IMAGE_CODEC"); codec == nullptr || *codec == '\0') {
    const std::filesystem::path installed = mixlab::apps::own_file().parent_path().parent_path() /
                                            "lib" / "mixlab" / "libmixlab_image_codec.so";
    std::error_code ec;
    if (std::filesystem::is_regular_file(installed, ec))
      ::setenv("MIXLAB_IMAGE_CODEC", installed.c_str(), 1);
  }
  // A file larger than the process's file-size limit (ulimit -f) must fail its write with EFBIG,
  // which the writer reports in one line and the output folder cleans up after, rather than
  // end the process by SIGXFSZ between two files. Ignoring it is inherited by gnuplot too.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"mixlab: virtual testing laboratory for asphalt mixtures", "mixlab"};
  app.set_version_flag("--version", std::string("mixlab ") + MIXLAB_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  mixlab::apps::add_fit_command(app);
  mixlab::apps::add_prob_commands(app);
  mixlab::apps::add_dem_commands(app);
  mixlab::apps::add_specimen_command(app);
  mixlab::apps::add_lab_commands(app);
  mixlab::apps::add_verify_commands(app);
  mixlab::apps::add_demo_command(app);
  mixlab::apps::add_presets_command(app);
  mixlab::apps::add_analysis_commands(app);
  mixlab::apps::add_reproduce_command(app);
  CLI::App* bench = app.add_subcommand("bench", "performance benchmarks that print figures");
  bench->require_subcommand(1);
  mixlab::apps::add_bench_fit_command(*bench);
  mixlab::apps::add_bench_prob_commands(*bench);
  mixlab::apps::add_bench_dem_commands(*bench);
  mixlab::apps::add_bench_lab_command(*bench);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "mixlab: error: {} (see mixlab --help)\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "mixlab: error: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "mixlab: failed: {}\n", e.what());
    return 1;
  }
  return 0;
}
