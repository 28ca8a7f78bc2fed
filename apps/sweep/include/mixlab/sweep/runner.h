#pragma once
// The sweep runner: executes the jobs of a Sweep on a thread pool and records each finished run
// in an SQLite results database as it completes (schema in database.h and docs/sweep.md).
//
// Guarantees:
// - Each finished run is committed in its own transaction before the next result is handled, so
//   an interrupted sweep (Ctrl-C, SIGKILL, power cut) loses at most the runs still in flight.
// - With `resume`, jobs whose row is already in `runs` are skipped and their stored summaries are
//   returned; only the others run. Failed runs are not in `runs`, so they run again.
// - The returned records are in job order and the stored columns key, config, summary and files
//   depend only on the jobs and the run function, not on the thread count or completion order.
//
// Thread pool: `threads` workers take the next job index from an atomic counter (dynamic load
// balancing: a slow run never holds up the others); the calling thread is the single writer that
// commits results and reports progress.
#include <atomic>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mixlab/sweep/job.h"
#include "mixlab/sweep/progress.h"

namespace mixlab::sweep {

struct RunnerOptions {
  /// The results database (created if missing, with its parent folders).
  std::filesystem::path database;
  /// Parent of the per-run folders. Empty: `<database folder>/<database stem>-runs`.
  std::filesystem::path run_root;
  /// Worker threads; 0 means std::thread::hardware_concurrency() (at least 1).
  unsigned threads = 0;
  /// false: the database must be new or hold no finished run of this sweep (else SweepInputError,
  /// so a sweep is never silently mixed with an old one). true: continue a previous session.
  bool resume = false;
  /// When it becomes true (e.g. set by a SIGINT handler the program owns) no new job is handed
  /// out; running jobs finish and are committed, then run_sweep returns with `stopped` set.
  /// Not owned; may be null.
  const std::atomic<bool>* stop = nullptr;
  /// Receives progress from the writer thread. Not owned; may be null.
  ProgressObserver* progress = nullptr;
};

enum class RunStatus {
  earlier,   ///< finished in an earlier session; summary read from the database
  finished,  ///< finished in this session
  failed,    ///< threw in this session; `error` holds the message
  not_run,   ///< not started because the sweep was stopped
};
std::string to_string(RunStatus status);

/// One job's outcome, as the caller sees it.
struct RunRecord {
  std::size_t index = 0;
  std::string key;
  RunStatus status = RunStatus::not_run;
  nlohmann::json summary;          ///< the run function's return value (null unless finished)
  std::vector<std::string> files;  ///< the run's files, relative to the database's folder
  std::string error;               ///< message of the exception, when failed
};

struct SweepResult {
  std::vector<RunRecord> runs;  ///< one per job, in job order
  std::size_t earlier = 0, finished = 0, failed = 0, not_run = 0;
  bool stopped = false;  ///< the stop flag ended the sweep early
  /// false on MPI ranks other than 0: they computed runs but hold no results; only the
  /// coordinator reports and writes output.
  bool coordinator = true;
  /// Every job has a finished row (earlier or now).
  bool complete() const { return earlier + finished == runs.size(); }
};

/// Runs `sweep` with `run` on a thread pool. Throws SweepInputError for bad options, a database of
/// another sweep, or a fresh start on a database with finished runs; KeyCollisionError when a
/// stored row's config text differs from its job's; DatabaseError when SQLite fails (the workers
/// are stopped and joined first; rows already committed stay valid).
SweepResult run_sweep(const Sweep& sweep, const RunFunction& run, const RunnerOptions& options);

/// "host/pid1234": a readable name for this process, the start of the database's `worker` column
/// (a thread or rank is added after it).
std::string process_name();

}  // namespace mixlab::sweep
