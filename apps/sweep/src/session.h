#pragma once
// The parts of a sweep shared by the thread-pool and MPI runners, internal to the library:
// executing one job (on any thread or rank) and the coordinator's session (database, progress,
// results in job order). Only the coordinator's thread touches a Session.
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mixlab/sweep/runner.h"
#include "sqlite.h"

namespace mixlab::sweep::detail {

/// What one attempt at a job produced, in the form stored in the database. Travels between ranks
/// as JSON (summary as text, so it arrives bit-identical).
struct Outcome {
  std::size_t index = 0;
  bool ok = false;
  std::string summary;             ///< canonical_text of the summary, when ok
  std::vector<std::string> files;  ///< relative to the database folder, sorted
  std::string error;               ///< when !ok
  std::string started_utc, finished_utc;
  double wall_s = 0.0;
  std::string worker;
};
nlohmann::json to_json(const Outcome& o);
Outcome outcome_from_json(const nlohmann::json& j);

/// Where runs put their files; the same on every rank.
struct Layout {
  std::filesystem::path run_root;   ///< absolute
  std::filesystem::path db_folder;  ///< absolute; files are stored relative to it
};

/// Runs job `index` of `sweep` in a fresh run folder and never throws for a failure of the run
/// itself (it becomes !ok with the message).
Outcome execute_one(const Sweep& sweep, const RunFunction& run, std::size_t index,
                    const Layout& layout, const std::string& worker);

/// Current time as "2024-05-01T12:34:56.789Z".
std::string utc_now();

class Session {
 public:
  /// Opens and checks the database (see runner.h for the rules), loads earlier rows.
  Session(const Sweep& sweep, const RunnerOptions& options);

  const Layout& layout() const { return layout_; }
  /// Job indices still to run, ascending.
  const std::vector<std::size_t>& pending() const { return pending_; }
  /// Commits one outcome in its own transaction and reports progress.
  void commit(const Outcome& outcome);
  /// Fills the counts, reports the end and hands over the result.
  SweepResult finish(bool stopped);

 private:
  Progress progress() const;
  const Sweep& sweep_;
  ProgressObserver* observer_;
  Layout layout_;
  std::unique_ptr<Connection> db_;
  std::vector<std::size_t> pending_;
  SweepResult result_;
  std::size_t earlier_ = 0, finished_ = 0, failed_ = 0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace mixlab::sweep::detail
