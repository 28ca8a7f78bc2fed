#pragma once
// Each subcommand lives in its own cmd_*.cpp and adds itself to the CLI11 app here. A command's
// callback throws on failure; main() turns exceptions into one error line and an exit code:
//   std::invalid_argument (and CLI11 parse errors) -> 2, bad input
//   any other std::exception                        -> 1, failed computation
#include <CLI/CLI.hpp>

namespace mixlab::apps {

void add_fit_command(CLI::App& app);
void add_bench_fit_command(CLI::App& bench);

void add_prob_commands(CLI::App& app);          // forcefit, crush
void add_bench_prob_commands(CLI::App& bench);  // bench crush

void add_dem_commands(CLI::App& app);          // lab ...
void add_bench_dem_commands(CLI::App& bench);  // bench dem

void add_specimen_command(CLI::App& app);     // specimen
void add_lab_commands(CLI::App& app);         // lab ucs|brazilian|idt, calibrate
void add_bench_lab_command(CLI::App& bench);  // bench lab

void add_verify_commands(CLI::App& app);  // verify, report
void add_demo_command(CLI::App& app);
void add_presets_command(CLI::App& app);  // presets

void add_analysis_commands(CLI::App& app);  // forces, variability, blend, cracks
void add_reproduce_command(CLI::App& app);  // reproduce

}  // namespace mixlab::apps
