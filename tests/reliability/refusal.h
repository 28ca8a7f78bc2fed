#pragma once
// The contract every bad-input case is held to (docs/reliability.md "The contract"): exit code
// 2, exactly one short error line on stderr that names what was wrong, nothing on stdout, and no
// output file left behind that could pass for a complete result.
#include <filesystem>
#include <string>

#include "../cli/cli_runner.h"

namespace mixlab::test {

/// Files (recursively) under `dir`; 0 when it does not exist.
int count_files(const std::filesystem::path& dir);

/// Checks the contract above with Catch2 assertions; `mention` must appear in the error line.
/// A "short" line is at most 600 bytes: an error that echoes a 10 MB cell is not one clear line.
void require_clean_refusal(const CliResult& r, const std::filesystem::path& out_dir,
                           const std::string& mention);

}  // namespace mixlab::test
