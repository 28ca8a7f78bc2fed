// The MPI runner (see mpi.h). Message protocol on MPI_COMM_WORLD:
//   worker -> 0, tag kTagReport: JSON {"outcome": <Outcome or null>, "leaving": bool}; the first
//                                report of a worker carries no outcome, each later one carries the
//                                run it just finished. Every report also asks for the next job,
//                                unless "leaving".
//   0 -> worker, tag kTagJob:    one int64, the next job index, or -1: no more jobs, leave.
#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include <fmt/core.h>

#include "mixlab/sweep/errors.h"
#include "mixlab/sweep/mpi.h"
#include "session.h"

namespace mixlab::sweep {
using nlohmann::json;

namespace {

constexpr int kTagReport = 1;
constexpr int kTagJob = 2;
constexpr std::int64_t kNoJob = -1;

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS)
    throw std::runtime_error(fmt::format("run_sweep_mpi: {} failed (MPI error {})", what, rc));
}

void send_text(const std::string& text, int dest, int tag) {
  check(MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD),
        "MPI_Send");
}

std::string recv_text(const MPI_Status& probed) {
  int count = 0;
  check(MPI_Get_count(&probed, MPI_CHAR, &count), "MPI_Get_count");
  std::string text(static_cast<std::size_t>(count), '\0');
  check(MPI_Recv(text.data(), count, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE),
        "MPI_Recv");
  return text;
}

/// Rank 0 broadcasts a string to every rank.
std::string broadcast_text(std::string text, int rank) {
  std::int64_t size = static_cast<std::int64_t>(text.size());
  check(MPI_Bcast(&size, 1, MPI_INT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
  if (rank != 0) text.assign(static_cast<std::size_t>(size), '\0');
  check(MPI_Bcast(text.data(), static_cast<int>(size), MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return text;
}

/// What the coordinator tells everyone after opening the database: whether it can go on, and
/// where runs put their files.
struct Start {
  bool ok = false;
  bool input_error = false;
  std::string message;
  detail::Layout layout;
};

void worker_loop(const Sweep& sweep, const RunFunction& run, const RunnerOptions& options,
                 const detail::Layout& layout, int rank) {
  const std::string name = fmt::format("{}/rank{}", process_name(), rank);
  json report = {{"outcome", nullptr}, {"leaving", false}};
  for (;;) {
    const bool leaving = options.stop && options.stop->load();
    report["leaving"] = leaving;
    send_text(report.dump(), 0, kTagReport);
    if (leaving) return;
    std::int64_t job = kNoJob;
    check(MPI_Recv(&job, 1, MPI_INT64_T, 0, kTagJob, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "MPI_Recv");
    if (job == kNoJob) return;
    const auto index = static_cast<std::size_t>(job);
    if (index >= sweep.size())
      throw std::runtime_error(
          fmt::format("run_sweep_mpi: rank {} was handed job {} of {}", rank, job, sweep.size()));
    report["outcome"] = detail::to_json(detail::execute_one(sweep, run, index, layout, name));
  }
}

SweepResult coordinate(detail::Session& session, const Sweep& sweep, const RunFunction& run,
                       const RunnerOptions& options, int size) {
  const std::vector<std::size_t>& pending = session.pending();
  const detail::Layout layout = session.layout();
  auto stop_requested = [&] { return options.stop && options.stop->load(); };

  // One dispenser for local threads and remote ranks: dynamic load balancing over both.
  std::atomic<std::size_t> next{0};
  std::atomic<bool> abort{false};
  auto dispense = [&]() -> std::int64_t {
    if (abort.load() || stop_requested()) return kNoJob;
    const std::size_t slot = next.fetch_add(1);
    return slot < pending.size() ? static_cast<std::int64_t>(pending[slot]) : kNoJob;
  };

  std::mutex mutex;
  std::deque<detail::Outcome> local_results;
  const unsigned local_threads = options.threads == 0 ? 1u : options.threads;
  std::atomic<unsigned> local_running{local_threads};
  const std::string process = process_name();
  auto local_worker = [&](unsigned number) {
    const std::string name = fmt::format("{}/rank0/t{}", process, number);
    for (;;) {
      const std::int64_t job = dispense();
      if (job == kNoJob) break;
      detail::Outcome o =
          detail::execute_one(sweep, run, static_cast<std::size_t>(job), layout, name);
      std::lock_guard lock(mutex);
      local_results.push_back(std::move(o));
    }
    local_running.fetch_sub(1);
  };
  std::vector<std::thread> pool;
  // Local threads must be joined on every way out, also when an MPI call or a malformed report
  // throws.
  struct JoinOnExit {
    std::vector<std::thread>& pool;
    std::atomic<bool>& abort;
    ~JoinOnExit() {
      abort.store(true);
      for (auto& t : pool)
        if (t.joinable()) t.join();
    }
  } join_on_exit{pool, abort};
  for (unsigned k = 0; k < local_threads; ++k) pool.emplace_back(local_worker, k);

  // After a failed commit nothing more is written, but the loop goes on until every worker has
  // been told to leave, so no rank is left waiting.
  std::exception_ptr failure;
  auto commit = [&](const detail::Outcome& o) {
    if (failure) return;
    try {
      session.commit(o);
    } catch (...) {
      failure = std::current_exception();
      abort.store(true);
    }
  };

  int remote_active = size - 1;
  for (;;) {
    bool busy = false;
    int flag = 0;
    MPI_Status status;
    check(MPI_Iprobe(MPI_ANY_SOURCE, kTagReport, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
    if (flag) {
      busy = true;
      const json report = json::parse(recv_text(status));
      if (!report.at("outcome").is_null()) commit(detail::outcome_from_json(report.at("outcome")));
      if (report.at("leaving").get<bool>()) {
        --remote_active;
      } else {
        std::int64_t job = dispense();
        check(MPI_Send(&job, 1, MPI_INT64_T, status.MPI_SOURCE, kTagJob, MPI_COMM_WORLD),
              "MPI_Send");
        if (job == kNoJob) --remote_active;
      }
    }
    std::deque<detail::Outcome> batch;
    {
      std::lock_guard lock(mutex);
      batch.swap(local_results);
    }
    for (const auto& o : batch) commit(o);
    busy = busy || !batch.empty();
    if (remote_active == 0 && local_running.load() == 0) {
      std::lock_guard lock(mutex);
      if (local_results.empty()) break;
      continue;
    }
    // Poll gently: a blocking MPI receive would spin a core that the local workers need.
    if (!busy) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return session.finish(stop_requested());
}

}  // namespace

bool mpi_built() {
  return true;
}

MpiSession::MpiSession(int& argc, char**& argv) {
  int provided = 0;
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  if (provided < MPI_THREAD_FUNNELED) {
    MPI_Finalize();
    throw std::runtime_error("MpiSession: the MPI library does not support MPI_THREAD_FUNNELED");
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  MPI_Finalize();
}

SweepResult run_sweep_mpi(const Sweep& sweep, const RunFunction& run,
                          const RunnerOptions& options) {
  if (!run) throw SweepInputError("run_sweep_mpi: the run function is empty");
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized)
    throw SweepInputError("run_sweep_mpi: MPI is not initialised (create an MpiSession first)");
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);

  // Every rank must hold the same jobs, or the indices rank 0 hands out would mean other runs.
  const std::string id0 = broadcast_text(sweep.id(), rank);
  int mismatch = id0 != sweep.id() ? 1 : 0, any_mismatch = 0;
  check(MPI_Allreduce(&mismatch, &any_mismatch, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD),
        "MPI_Allreduce");
  if (any_mismatch)
    throw SweepInputError(fmt::format(
        "run_sweep_mpi: the ranks hold different sweeps (rank 0 id {}, rank {} id {}); start every "
        "rank with the same command line",
        id0.substr(0, 12), rank, sweep.id().substr(0, 12)));

  std::unique_ptr<detail::Session> session;
  Start start;
  std::exception_ptr opening_failure;
  if (rank == 0) {
    try {
      session = std::make_unique<detail::Session>(sweep, options);
      start.ok = true;
      start.layout = session->layout();
    } catch (const std::invalid_argument& e) {
      start.input_error = true;
      start.message = e.what();
      opening_failure = std::current_exception();
    } catch (const std::exception& e) {
      start.message = e.what();
      opening_failure = std::current_exception();
    }
  }
  const json start_json =
      json::parse(broadcast_text(json{{"ok", start.ok},
                                      {"input_error", start.input_error},
                                      {"message", start.message},
                                      {"run_root", start.layout.run_root.string()},
                                      {"db_folder", start.layout.db_folder.string()}}
                                     .dump(),
                                 rank));
  if (rank == 0 && opening_failure) std::rethrow_exception(opening_failure);
  if (!start_json.at("ok").get<bool>()) {
    const std::string message =
        "run_sweep_mpi: rank 0 could not start: " + start_json.at("message").get<std::string>();
    if (start_json.at("input_error").get<bool>()) throw SweepInputError(message);
    throw std::runtime_error(message);
  }

  if (rank == 0) return coordinate(*session, sweep, run, options, size);
  detail::Layout layout;
  layout.run_root = start_json.at("run_root").get<std::string>();
  layout.db_folder = start_json.at("db_folder").get<std::string>();
  worker_loop(sweep, run, options, layout, rank);
  SweepResult result;
  result.coordinator = false;
  return result;
}

}  // namespace mixlab::sweep
