#pragma once
// Runs the jobs of a plan (plan.h) as child processes of the mixlab program, `workers` at a time.
//
// Job J runs `PROGRAM J.args... --out STEPS/J.id --json [--quiet]` with OMP_NUM_THREADS=1 (the
// pool parallelises over jobs, not inside them), stdout into STEPS/J.id.json and stderr into
// STEPS/J.id.log. A job that exits 0 is marked finished by STEPS/J.id.done (its wall and CPU
// seconds),
// written atomically after its output. With `resume`, finished jobs are skipped; an unfinished
// sweep continues its database (--resume); any other unfinished job starts again in an emptied
// folder. Jobs are started in the order given (reproduce_plan sorts them longest first).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mixlab/reproduce/plan.h"

namespace mixlab::reproduce {

struct JobOutcome {
  std::string id;
  bool finished = false;  // exited 0 (now or in an earlier run)
  bool skipped = false;   // finished in an earlier run (resume)
  int exit_code = 0;      // the child's exit code, 128 + signal if killed, -1 if not started
  double wall_s = 0.0;    // s, the job's own wall time (from its .done file when skipped)
  /// s, user + system CPU of the job's process and its threads (wait4's rusage): unlike wall_s
  /// it does not grow when other programs share the cores.
  double cpu_s = 0.0;
  std::string error;  // the last line of its log when it failed
};

struct RunnerOptions {
  std::filesystem::path program;    // the mixlab executable
  std::filesystem::path steps_dir;  // OUT/steps
  unsigned workers = 2;             // >= 1
  bool resume = false;
  /// Called on each start and end with a one-line message (progress); may be empty.
  std::function<void(const std::string&)> note;
};

/// Runs every job; returns one outcome per job in the order of `jobs`. Throws std::runtime_error
/// when a child cannot be started or waited for (not when a child fails: its outcome says so).
std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, const RunnerOptions& options);

/// The command line of a job for the report: program name "mixlab", paths inside `data_dir`
/// written as data/... (as typed in the source tree) and paths inside `out_dir` as OUT/...
std::string job_command(const Job& job, const std::filesystem::path& data_dir,
                        const std::filesystem::path& out_dir);

}  // namespace mixlab::reproduce
