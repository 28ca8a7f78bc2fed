#include "mixlab/sweep/runner.h"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>

#include <fmt/core.h>

#include "mixlab/sweep/errors.h"
#include "session.h"

namespace mixlab::sweep {

std::string to_string(RunStatus status) {
  switch (status) {
    case RunStatus::earlier:
      return "earlier";
    case RunStatus::finished:
      return "finished";
    case RunStatus::failed:
      return "failed";
    case RunStatus::not_run:
      return "not_run";
  }
  return "unknown";
}

SweepResult run_sweep(const Sweep& sweep, const RunFunction& run, const RunnerOptions& options) {
  if (!run) throw SweepInputError("run_sweep: the run function is empty");
  detail::Session session(sweep, options);
  const std::vector<std::size_t>& pending = session.pending();
  const detail::Layout layout = session.layout();

  unsigned threads = options.threads;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, pending.size()));

  auto stop_requested = [&] { return options.stop && options.stop->load(); };
  std::atomic<std::size_t> next{0};
  std::atomic<bool> abort{false};  // the writer failed: hand out nothing more
  std::mutex mutex;
  std::condition_variable ready;
  std::deque<detail::Outcome> queue;
  unsigned running = threads;

  const std::string process = process_name();
  auto worker = [&](unsigned number) {
    const std::string name = fmt::format("{}/t{}", process, number);
    for (;;) {
      if (abort.load() || stop_requested()) break;
      const std::size_t slot = next.fetch_add(1);
      if (slot >= pending.size()) break;
      detail::Outcome outcome = detail::execute_one(sweep, run, pending[slot], layout, name);
      {
        std::lock_guard lock(mutex);
        queue.push_back(std::move(outcome));
      }
      ready.notify_one();
    }
    {
      std::lock_guard lock(mutex);
      --running;
    }
    ready.notify_one();
  };

  std::vector<std::thread> pool;
  pool.reserve(threads);
  auto join_all = [&] {
    for (auto& t : pool)
      if (t.joinable()) t.join();
  };
  std::exception_ptr failure;
  try {
    for (unsigned k = 0; k < threads; ++k) pool.emplace_back(worker, k);
    // The single writer: commits outcomes in the order they arrive; records end up in job order
    // because the session files each one under its job index.
    for (;;) {
      std::unique_lock lock(mutex);
      ready.wait(lock, [&] { return !queue.empty() || running == 0; });
      if (queue.empty()) break;
      detail::Outcome outcome = std::move(queue.front());
      queue.pop_front();
      lock.unlock();
      session.commit(outcome);
    }
  } catch (...) {
    failure = std::current_exception();
    abort.store(true);
  }
  join_all();
  if (failure) std::rethrow_exception(failure);
  return session.finish(stop_requested());
}

}  // namespace mixlab::sweep
