#pragma once
// Runs the jobs of a plan (plan.h) as child processes of the mixlab program.
//
// Job J runs `PROGRAM J.args... --out STEPS/J.id --json [--quiet]` with OMP_NUM_THREADS=1 (the
// pool parallelises over jobs, not inside them), stdout into STEPS/J.id.json and stderr into
// STEPS/J.id.log. A job that exits 0 is marked finished by STEPS/J.id.done (its wall and CPU
// seconds), written atomically after its output. With `resume`, finished jobs are skipped; an
// unfinished sweep continues its database (--resume); any other unfinished job starts again in an
// emptied folder.
//
// The jobs are handed out by the sweep runner (mixlab/sweep/runner.h, mpi.h) in the order given
// (reproduce_plan sorts them longest first): to `workers` threads, each waiting for its child, or
// over the ranks of MPI_COMM_WORLD. Its database STEPS/dispatch.db is this invocation's record of
// which worker ran each step and when (made afresh by each invocation; the .done files are what a
// resume reads). The children do not inherit the MPI launcher's variables.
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
  std::string process;  // "host/pid" that started it (under MPI: its rank); "" when skipped
  std::string error;    // the last line of its log when it failed
};

struct RunnerOptions {
  std::filesystem::path program;    // the mixlab executable
  std::filesystem::path steps_dir;  // OUT/steps
  unsigned workers = 2;             // >= 1
  bool resume = false;
  /// Hand the jobs out over the ranks of MPI_COMM_WORLD (the caller holds a sweep::MpiSession and
  /// every rank calls run_jobs with the same jobs); `workers` is then rank 0's own number of
  /// jobs at once, and `rank` this process's rank.
  bool mpi = false;
  int rank = 0;
  /// Called on each start and end with a one-line message (progress), from one thread at a
  /// time; may be empty.
  std::function<void(const std::string&)> note;
};

/// Runs every job; returns one outcome per job in the order of `jobs` (on MPI ranks other than 0:
/// none). A job that fails, or whose child cannot be started, has an outcome that says so
/// (exit_code -1 when it never ran). Throws sweep::SweepInputError or std::runtime_error when
/// the runner itself cannot work (the dispatch database, MPI).
std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, const RunnerOptions& options);

/// The command line of a job for the report: program name "mixlab", paths inside `data_dir`
/// written as data/... (as typed in the source tree) and paths inside `out_dir` as OUT/...
std::string job_command(const Job& job, const std::filesystem::path& data_dir,
                        const std::filesystem::path& out_dir);

}  // namespace mixlab::reproduce
