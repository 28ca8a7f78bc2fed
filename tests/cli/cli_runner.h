#pragma once
// Runs the built `mixlab` program (path from CMake: MIXLAB_EXE) in a scratch folder and captures
// its exit code, stdout and stderr. Shared by every CLI test.
#include <filesystem>
#include <string>

namespace mixlab::test {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// A fresh empty folder under the system temp folder, removed when the object goes out of scope.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  /// Writes `content` to path()/name and returns the full path.
  std::filesystem::path write(const std::string& name, const std::string& content) const;

 private:
  std::filesystem::path path_;
};

/// Runs `mixlab ARGS` (ARGS is shell text, quote paths yourself) with the working directory `cwd`.
CliResult run_mixlab(const std::string& args, const std::filesystem::path& cwd);

/// The whole content of a file ("" if it cannot be opened).
std::string read_file(const std::filesystem::path& path);

/// Number of non-empty lines in a text.
int line_count(const std::string& text);

/// Path of a file in the source tree's data/ folder.
std::filesystem::path data_file(const std::string& relative);

}  // namespace mixlab::test
