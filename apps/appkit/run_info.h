#pragma once
// Provenance every run records in run.json: the program version, the full command line, the
// resolved options, the seed and the start time. Also where the shipped data lives.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace mixlab::apps {

/// Root of the shipped data folder (presets, gradations, seed tables, examples, reference data):
///   1. $MIXLAB_DATA_DIR when it is set and not empty;
///   2. data/ of the source tree the code was built from, when this code's own file (the program,
///      /proc/self/exe, or the Python module that holds it) is inside the build tree;
///   3. else A/share/mixlab for the nearest ancestor folder A (up to five levels) of that file: an
///      installed tree;
///   4. else the source tree's data/, if it is still there.
/// std::runtime_error when none of them is a folder.
std::filesystem::path data_dir();

/// The file this code was loaded from: the Python module's shared object, else /proc/self/exe.
std::filesystem::path own_file();

/// "out/<subcommand>-<YYYYmmdd-HHMMSS>" relative to the working directory.
std::filesystem::path default_out_dir(const std::string& subcommand);

/// {"program": "mixlab", "version", "command", "started_utc"} plus `config` under "config".
/// "command" is this process's command line (read from /proc/self/cmdline).
nlohmann::json run_info(const nlohmann::json& config);

/// This process's command line, arguments joined by spaces.
std::string process_command_line();

/// Pretty JSON text with a final newline.
std::string to_json_text(const nlohmann::json& document);

}  // namespace mixlab::apps
