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
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>

#include "appkit/atomic_file.h"
#include "mixlab/sweep/mpi.h"

extern char** environ;

namespace mixlab::reproduce {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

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

namespace {

// The launcher's variables (Open MPI, PMIx, PMI) are not passed on: a step started by an MPI rank
// is an ordinary program, not a rank of its own (sweep/mpi.h launched_under_mpi).
bool launcher_variable(const char* entry) {
  for (const char* prefix : {"OMPI_", "PMIX_", "PMI_"})
    if (std::strncmp(entry, prefix, std::strlen(prefix)) == 0) return true;
  return false;
}

// Starts the job, waits for it, and on exit 0 marks it done. The summary the sweep runner records.
nlohmann::json run_one(const Job& job, const RunnerOptions& o, const std::vector<std::string>& env,
                       const std::function<void(const std::string&)>& note) {
  const fs::path done = done_file(o.steps_dir, job.id);
  JobOutcome out;
  out.id = job.id;
  if (o.resume && fs::exists(done)) {
    read_times(done, out);
    return {{"finished", true},   {"skipped", true}, {"exit_code", 0}, {"wall_s", out.wall_s},
            {"cpu_s", out.cpu_s}, {"process", ""},   {"error", ""}};
  }
  fs::remove(done);
  note(fmt::format("started {}", job.id));
  const auto start = Clock::now();
  const pid_t pid = start_job(job, o, env);
  int status = 0;
  struct rusage usage {};
  while (::wait4(pid, &status, 0, &usage) < 0)
    if (errno != EINTR)
      throw std::runtime_error(
          fmt::format("waiting for step {}: {}", job.id, std::strerror(errno)));
  out.exit_code = exit_code_of(status);
  out.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  out.cpu_s = cpu_seconds(usage);
  out.finished = out.exit_code == 0;
  if (out.finished)
    apps::write_file_atomic(done, fmt::format("{} {}\n", out.wall_s, out.cpu_s));
  else
    out.error = last_line(log_file(o.steps_dir, job.id));
  note(fmt::format("{} {} in {:.0f} s, {:.0f} s CPU{}", job.id,
                   out.finished ? "finished" : "FAILED", out.wall_s, out.cpu_s,
                   out.finished ? "" : ": " + out.error));
  return {{"finished", out.finished}, {"skipped", false},   {"exit_code", out.exit_code},
          {"wall_s", out.wall_s},     {"cpu_s", out.cpu_s}, {"process", sweep::process_name()},
          {"error", out.error}};
}

// This process's environment without the launcher's variables and with OMP_NUM_THREADS=1.
std::vector<std::string> child_environment() {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e)
    if (!launcher_variable(*e) && std::strncmp(*e, "OMP_NUM_THREADS=", 16) != 0)
      env.emplace_back(*e);
  env.emplace_back("OMP_NUM_THREADS=1");
  return env;
}

JobOutcome outcome_of(const sweep::RunRecord& r, const std::string& id) {
  JobOutcome out;
  out.id = id;
  if (r.status != sweep::RunStatus::finished) {
    out.exit_code = -1;
    out.error = r.error.empty() ? std::string("not started") : r.error;
    return out;
  }
  const auto& s = r.summary;
  out.finished = s.at("finished").get<bool>();
  out.skipped = s.at("skipped").get<bool>();
  out.exit_code = s.at("exit_code").get<int>();
  out.wall_s = s.at("wall_s").get<double>();
  out.cpu_s = s.at("cpu_s").get<double>();
  out.process = s.at("process").get<std::string>();
  out.error = s.at("error").get<std::string>();
  return out;
}

}  // namespace

std::vector<JobOutcome> run_jobs(const std::vector<Job>& jobs, const RunnerOptions& o) {
  if (o.workers < 1) throw std::invalid_argument("run_jobs: workers must be >= 1");
  const std::vector<std::string> env = child_environment();
  std::mutex note_mutex;
  const std::function<void(const std::string&)> note = [&](const std::string& text) {
    const std::lock_guard lock(note_mutex);
    if (o.note) o.note(text);
  };
  // Every rank holds the whole plan (the same sweep id); a step finished in an earlier run is
  // recognised by its .done file where it is handed out.
  std::vector<nlohmann::json> configs;
  for (const Job& j : jobs) configs.push_back({{"step", j.id}});
  const sweep::Sweep plan("reproduce", configs);
  const sweep::RunFunction run = [&](const nlohmann::json&, const sweep::RunContext& c) {
    return run_one(jobs.at(c.job_index), o, env, note);
  };
  const fs::path dispatch = o.steps_dir / "dispatch.db";
  const fs::path run_root = o.steps_dir / "dispatch-runs";
  sweep::RunnerOptions so;
  so.database = dispatch;
  so.run_root = run_root;
  so.threads = o.workers;
  const bool coordinator = !o.mpi || o.rank == 0;
  if (coordinator) {
    fs::create_directories(o.steps_dir);
    // With its write-ahead log and index: a log left by a killed run must not replay into the
    // new database.
    for (const char* suffix : {"", "-wal", "-shm", "-journal"})
      fs::remove(dispatch.string() + suffix);
  }
  const sweep::SweepResult result =
      o.mpi ? sweep::run_sweep_mpi(plan, run, so) : sweep::run_sweep(plan, run, so);
  if (!result.coordinator) return {};
  fs::remove_all(run_root);
  std::vector<JobOutcome> outcomes;
  for (std::size_t i = 0; i < jobs.size(); ++i)
    outcomes.push_back(outcome_of(result.runs.at(i), jobs[i].id));
  return outcomes;
}

}  // namespace mixlab::reproduce
