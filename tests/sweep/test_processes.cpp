// The sweep as a process: killed with SIGKILL and resumed, stopped with SIGTERM, and run under
// mpirun. The toy sweep runs in the sweep_driver program (tests/sweep/sweep_driver.cpp).
#include <catch2/catch.hpp>

#include <signal.h>

#include <chrono>
#include <thread>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "helpers.h"
#include "mixlab/sweep/database.h"

namespace sw = mixlab::sweep;
using nlohmann::json;
using sw::test::Scratch;

namespace {

constexpr int kJobs = 40;

std::string driver_command(const std::filesystem::path& db, const std::string& extra) {
  return fmt::format("'{}' --db '{}' --jobs {} {}", sw::test::driver(), db.string(), kJobs, extra);
}

/// Rows in `runs`, 0 while the database does not exist yet.
std::size_t finished_rows(const std::filesystem::path& db) {
  if (!std::filesystem::exists(db)) return 0;
  try {
    return sw::count_rows(db).runs;
  } catch (const std::exception&) {
    return 0;  // created but schema not committed yet
  }
}

/// Starts the driver, waits until at least `rows` runs are committed, then sends `signal`.
int interrupt_after(const std::filesystem::path& db, std::size_t rows, int signal,
                    const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {sw::test::driver(), "--db", db.string(), "--jobs",
                                   std::to_string(kJobs)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const int pid = sw::test::spawn(argv);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (finished_rows(db) < rows && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(pid, signal);
  return sw::test::wait_child(pid);
}

/// The reference: the same sweep, uninterrupted, on the thread pool.
std::vector<sw::StoredRun> uninterrupted(const Scratch& scratch) {
  const auto db = scratch / "reference/results.db";
  const auto r = sw::test::run_command(driver_command(db, "--threads 2 --quiet"), scratch);
  REQUIRE(r.exit_code == 0);
  return sw::read_runs(db);
}

/// The file lists name each database's own run folder `<stem>-runs/`; both databases here are
/// called results.db in their own folders, so the lists compare as text.
}  // namespace

TEST_CASE("a sweep killed with SIGKILL midway resumes to the table of an uninterrupted run",
          "[sweep]") {
  Scratch scratch;
  const auto reference = uninterrupted(scratch);
  REQUIRE(reference.size() == kJobs);

  const auto db = scratch / "killed/results.db";
  // 25 ms per run on 2 threads: 40 runs take about half a second, the kill lands after 12.
  const int code =
      interrupt_after(db, 12, SIGKILL, {"--threads", "2", "--delay-ms", "25", "--quiet"});
  CHECK(code == 128 + SIGKILL);
  const std::size_t committed = finished_rows(db);
  INFO("runs committed before the kill: " << committed);
  REQUIRE(committed >= 12);
  REQUIRE(committed < kJobs);  // really midway

  const auto r = sw::test::run_command(driver_command(db, "--threads 2 --resume --quiet"), scratch);
  REQUIRE(r.exit_code == 0);
  const json summary = json::parse(r.out);
  // Never repeated: every committed run is skipped; never lost: the rest run exactly once.
  CHECK(summary.at("earlier").get<std::size_t>() == committed);
  CHECK(summary.at("finished").get<std::size_t>() == kJobs - committed);
  CHECK(sw::read_runs(db) == reference);
}

TEST_CASE("SIGTERM stops the sweep cleanly and resume completes it", "[sweep]") {
  Scratch scratch;
  const auto reference = uninterrupted(scratch);
  const auto db = scratch / "stopped/results.db";
  const int code =
      interrupt_after(db, 5, SIGTERM, {"--threads", "2", "--delay-ms", "25", "--quiet"});
  // The handler sets the stop flag; the driver lets running jobs commit and exits with 4
  // ("not complete"), not by the signal.
  CHECK(code == 4);
  const std::size_t committed = finished_rows(db);
  CHECK(committed >= 5);
  CHECK(committed < kJobs);
  const auto r = sw::test::run_command(driver_command(db, "--threads 1 --resume --quiet"), scratch);
  REQUIRE(r.exit_code == 0);
  CHECK(json::parse(r.out).at("earlier").get<std::size_t>() == committed);
  CHECK(sw::read_runs(db) == reference);
}

TEST_CASE("the driver reports a database of another sweep as bad input", "[sweep]") {
  Scratch scratch;
  const auto db = scratch / "r.db";
  REQUIRE(sw::test::run_command(driver_command(db, "--quiet"), scratch).exit_code == 0);
  const auto r = sw::test::run_command(driver_command(db, "--seed 7 --resume --quiet"), scratch);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("belongs to another sweep"));
}

TEST_CASE("progress goes to stderr, one line per run when stderr is not a terminal", "[sweep]") {
  Scratch scratch;
  const auto r = sw::test::run_command(driver_command(scratch / "r.db", "--threads 2"), scratch);
  REQUIRE(r.exit_code == 0);
  // on_start + one line per run + on_finish.
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == kJobs + 2);
  CHECK_THAT(r.err, Catch::Contains("sweep toy: 40/40 done, 0 left"));
  CHECK(json::parse(r.out).at("complete").get<bool>());
}

namespace {
/// "" when MPI can be used, else why not.
std::string mpi_unavailable(std::string& mpirun) {
#ifndef MIXLAB_WITH_MPI
  (void)mpirun;
  return "mixlab::sweep was built without MPI";
#else
  mpirun = sw::test::find_mpirun();
  return mpirun.empty() ? "mpirun not found" : "";
#endif
}

std::string mpi_command(const std::string& mpirun, int ranks, const std::string& driver_args) {
  return fmt::format("'{}' -np {} --allow-run-as-root --oversubscribe {} --mpi", mpirun, ranks,
                     driver_args);
}
}  // namespace

TEST_CASE("under mpirun -np 2 the table equals the thread pool's", "[sweep][mpi]") {
  std::string mpirun;
  if (const auto why = mpi_unavailable(mpirun); !why.empty()) {
    WARN("MPI test skipped: " << why);
    return;
  }
  Scratch scratch;
  const auto reference = uninterrupted(scratch);
  const auto db = scratch / "mpi/results.db";
  // 50 ms per run (2 s of work in all), so rank 1 has started and asked for work before rank 0's
  // own worker could finish every run alone: instant toy runs made the "both ranks computed"
  // check below depend on how fast mpirun started rank 1 (it failed once on a loaded machine).
  const auto r = sw::test::run_command(
      mpi_command(mpirun, 2, driver_command(db, "--delay-ms 50 --quiet")), scratch);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json summary = json::parse(r.out);  // only rank 0 prints
  CHECK(summary.at("finished").get<int>() == kJobs);
  CHECK(sw::read_runs(db) == reference);
  // Both ranks computed: rank 0's local worker and rank 1 appear in the worker column.
  CHECK(sw::test::query_one(db, "SELECT count(*) FROM runs WHERE worker LIKE '%/rank1'") != "0");
  CHECK(sw::test::query_one(db, "SELECT count(*) FROM runs WHERE worker LIKE '%/rank0/%'") != "0");
}

TEST_CASE("a sweep stopped on the thread pool resumes under mpirun to the same table",
          "[sweep][mpi]") {
  std::string mpirun;
  if (const auto why = mpi_unavailable(mpirun); !why.empty()) {
    WARN("MPI test skipped: " << why);
    return;
  }
  Scratch scratch;
  const auto reference = uninterrupted(scratch);
  const auto db = scratch / "mixed/results.db";
  interrupt_after(db, 10, SIGKILL, {"--threads", "2", "--delay-ms", "25", "--quiet"});
  const std::size_t committed = finished_rows(db);
  REQUIRE(committed < kJobs);
  const auto r = sw::test::run_command(
      mpi_command(mpirun, 3, driver_command(db, "--resume --quiet")), scratch);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(json::parse(r.out).at("earlier").get<std::size_t>() == committed);
  CHECK(sw::read_runs(db) == reference);
}
