#pragma once
// The built `mixlab` as a child process that a test can kill (SIGKILL, SIGTERM) at a chosen
// moment, for the kill-and-resume tests (test_resume.cpp: dem ucs, test_lab_resume.cpp: lab).
// Shared so the two files poll, wait and compare the same way.
#include <sys/types.h>

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace mixlab::test {

struct Child {
  pid_t pid = -1;
  std::filesystem::path err;  // its stderr
};

/// Starts MIXLAB_EXE with `args`, stdout and stderr to log_dir/<tag>.out and .err.
Child start_mixlab(std::vector<std::string> args, const std::filesystem::path& log_dir,
                   const std::string& tag);

/// Waits for the child; its exit code, or 128 + signal if a signal ended it.
int wait_for(const Child& c);

/// The whole file as bytes (empty if it does not exist).
std::string slurp(const std::filesystem::path& p);

/// Polls every millisecond until `dir` holds a checkpoint of a step after `after` and returns
/// that step, or 0 when the child ended first. Fails the test after 60 s.
std::size_t wait_for_checkpoint_after(const std::filesystem::path& dir, std::size_t after,
                                      const Child& c);

/// Flips one bit in the middle of `file` (a corrupted checkpoint).
void flip_a_byte(const std::filesystem::path& file);

/// How kill_after_checkpoints kills: at most `attempts` kills; kill number k (0-based) lands
/// k x offset_ms after a fresh checkpoint appeared; the next kill waits for a checkpoint at least
/// `steps_between` steps after the last one.
struct KillPlan {
  int attempts = 3;
  int offset_ms = 2;
  std::size_t steps_between = 400;
};

/// Starts `first` (a run with checkpoints into `dir`), then repeatedly SIGKILLs it just after a
/// fresh checkpoint and restarts it with `resume`, as `plan` says; stops early when a run ends
/// before a new checkpoint. Logs go to log_dir/run.{out,err}. Returns the number of kills; the
/// run is left unfinished when the last attempt killed it.
int kill_after_checkpoints(const std::vector<std::string>& first,
                           const std::vector<std::string>& resume, const std::filesystem::path& dir,
                           const std::filesystem::path& log_dir, const KillPlan& plan);

/// Each named file must exist in `a` and `b`, be non-empty and hold the same bytes.
void require_same_files(const std::filesystem::path& a, const std::filesystem::path& b,
                        const std::vector<std::string>& names);

}  // namespace mixlab::test
