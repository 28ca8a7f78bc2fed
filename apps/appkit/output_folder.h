#pragma once
// An output folder (--out DIR), checked before any work and cleaned up when the run fails.
//
// The constructor creates DIR (and missing parents), writes and removes a probe file, and throws
// std::invalid_argument (exit 2) in one line naming the option, the path and why it cannot be
// used ("... is a regular file", "permission denied", "no space left on device"). Nothing has
// been computed at that point.
//
// The folder records what it held when it was checked. If the object is destroyed while an
// exception unwinds the stack (the run failed, so main() is about to exit 1 or 2), every entry
// created since is removed, and DIR itself and the parents it created when they are empty again:
// a run that fails half way through writing its files leaves no folder that looks like a finished
// run. Entries a failed run must keep (checkpoints, a sweep's database: what --resume continues)
// are named with keep_on_failure(); entries that existed before the run (a --resume run's
// checkpoints and database, and anything else already there) are never touched. A normal return
// keeps everything.
//
// While a WritingFiles object lives, SIGINT and SIGTERM are held back (blocked) and delivered when
// it is destroyed: a signal that arrives while the results are being written ends the process
// after the last file, not between the figures and the tables.
#include <signal.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace mixlab::apps {

class OutputFolder {
 public:
  /// Checks `dir` (the value of `option`) as described above.
  explicit OutputFolder(std::filesystem::path dir, std::string option = "--out");
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& path() const { return dir_; }

  /// File-name patterns (a '*' matches any text, as "checkpoint-*.bin") that a failed run keeps.
  void keep_on_failure(std::vector<std::string> patterns) { keep_ = std::move(patterns); }

 private:
  std::filesystem::path dir_;
  std::vector<std::filesystem::path> created_;  // folders this object created, innermost first
  std::set<std::string> before_;                // entries of dir_ when it was checked
  std::vector<std::string> keep_;
  int uncaught_ = 0;  // std::uncaught_exceptions() when made
};

/// Holds SIGINT and SIGTERM back while the results are written (see above).
class WritingFiles {
 public:
  WritingFiles();
  ~WritingFiles();
  WritingFiles(const WritingFiles&) = delete;
  WritingFiles& operator=(const WritingFiles&) = delete;

 private:
  sigset_t old_{};
};

/// Checks that `file` (the value of `option`) can be written: its folder exists or can be
/// created and takes a probe file, and `file` is not a folder. std::invalid_argument otherwise.
/// Folders it had to create are removed again.
void check_output_file(const std::filesystem::path& file, const std::string& option);

/// True when `name` matches `pattern`, in which '*' matches any run of characters.
bool name_matches(const std::string& name, const std::string& pattern);

}  // namespace mixlab::apps
