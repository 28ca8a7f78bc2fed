#include "mixlab/reproduce/jobs.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "appkit/atomic_file.h"

extern char** environ;

namespace mixlab::reproduce {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  std::size_t index = 0;
  Clock::time_point start;
};

fs::path done_file(const fs::path& steps, const std::string& id) {
  return steps / (id + ".done");
}
fs::path log_file(const fs::path& steps, const std::string& id) {
  return steps / (id + ".log");
}

// The last non-empty line of a log, at most 200 characters.
std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  if (last.size() > 200) last = last.substr(0, 197) + "...";
  return last.empty() ? std::string("no message") : last;
}

// A .done file holds "WALL CPU\n" in seconds.
void read_times(const fs::path& done, JobOutcome& out) {
  std::ifstream in(done);
  in >> out.wall_s >> out.cpu_s;
}

double cpu_seconds(const struct rusage& ru) {
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

// This process's environment with OMP_NUM_THREADS=1.
std::vector<std::string> child_environment() {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e)
    if (std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0) env.emplace_back(*e);
  env.emplace_back("OMP_NUM_THREADS=1");
  return env;
}

std::vector<std::string> child_arguments(const Job& job, const RunnerOptions& o, bool resume) {
  std::vector<std::string> argv{o.program.string()};
  argv.insert(argv.end(), job.args.begin(), job.args.end());
  argv.insert(argv.end(), {"--out", (o.steps_dir / job.id).string(), "--json"});
  if (job.quiet) argv.push_back("--quiet");
  if (resume) argv.push_back("--resume");
  return argv;
}

std::vector<char*> pointers(std::vector<std::string>& texts) {
  std::vector<char*> out;
  for (auto& t : texts) out.push_back(t.data());
  out.push_back(nullptr);
  return out;
}

pid_t start_job(const Job& job, const RunnerOptions& o, const std::vector<std::string>& env_text) {
  const fs::path folder = o.steps_dir / job.id;
  const bool resume_sweep = o.resume && job.sweep && fs::exists(folder / "sweep.db");
  if (!resume_sweep) fs::remove_all(folder);
  std::vector<std::string> args = child_arguments(job, o, resume_sweep);
  std::vector<std::string> env = env_text;
  auto argv = pointers(args);
  auto envp = pointers(env);
  const std::string out = (o.steps_dir / (job.id + ".json")).string();
  const std::string log = log_file(o.steps_dir, job.id).string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int err = ::posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0)
    throw std::runtime_error(
        fmt::format("cannot start {} for step {}: {}", argv[0], job.id, std::strerror(err)));
  return pid;
}

int exit_code_of(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

}  // namespace

std::string job_command(const Job& job, const fs::path& data_dir, const fs::path& out_dir) {
  std::string text = "mixlab";
  const std::pair<std::string, std::string> prefixes[] = {{data_dir.string() + "/", "data/"},
                                                          {out_dir.string() + "/", "OUT/"}};
  for (std::string a : job.args) {
    for (const auto& [prefix, short_form] : prefixes)
      for (std::size_t at; (at = a.find(prefix)) != std::string::npos;)
        a.replace(at, prefix.size(), short_form);
    // Quoted for a POSIX shell unless every character is one a shell leaves alone.
    const bool plain = !a.empty() && a.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyz"
                                         "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789._/-:=,") == std::string::npos;
    text += ' ';
    text += plain ? a : "'" + a + "'";
  }
  return text;
}

std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, const RunnerOptions& o) {
  if (o.workers < 1) throw std::invalid_argument("run_jobs: workers must be >= 1");
  fs::create_directories(o.steps_dir);
  std::vector<JobOutcome> outcomes(jobs.size());
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    outcomes[i].id = jobs[i].id;
    const fs::path done = done_file(o.steps_dir, jobs[i].id);
    if (o.resume && fs::exists(done)) {
      outcomes[i].finished = outcomes[i].skipped = true;
      read_times(done, outcomes[i]);
    } else {
      fs::remove(done);
      pending.push_back(i);
    }
  }
  auto note = [&](const std::string& text) {
    if (o.note) o.note(text);
  };
  const std::vector<std::string> env = child_environment();
  std::map<pid_t, Running> running;
  std::size_t next = 0, ended = 0;
  while (ended < pending.size()) {
    while (running.size() < o.workers && next < pending.size()) {
      const std::size_t i = pending[next++];
      running[start_job(jobs[i], o, env)] = {i, Clock::now()};
      note(fmt::format("started {} ({} of {})", jobs[i].id, next, pending.size()));
    }
    int status = 0;
    struct rusage usage {};
    const pid_t pid = ::wait4(-1, &status, 0, &usage);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(fmt::format("waiting for a step: {}", std::strerror(errno)));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Running r = it->second;
    running.erase(it);
    ++ended;
    JobOutcome& out = outcomes[r.index];
    out.exit_code = exit_code_of(status);
    out.wall_s = std::chrono::duration<double>(Clock::now() - r.start).count();
    out.cpu_s = cpu_seconds(usage);
    out.finished = out.exit_code == 0;
    if (out.finished)
      apps::write_file_atomic(done_file(o.steps_dir, out.id),
                              fmt::format("{} {}\n", out.wall_s, out.cpu_s));
    else
      out.error = last_line(log_file(o.steps_dir, out.id));
    note(fmt::format("{} {} in {:.0f} s, {:.0f} s CPU ({} of {} ended){}", out.id,
                     out.finished ? "finished" : "FAILED", out.wall_s, out.cpu_s, ended,
                     pending.size(), out.finished ? "" : ": " + out.error));
  }
  return outcomes;
}

}  // namespace mixlab::reproduce
