#include "child_process.h"

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <thread>

#include "mixlab/dem/checkpoint.h"

namespace fs = std::filesystem;

namespace mixlab::test {

Child start_mixlab(std::vector<std::string> args, const fs::path& log_dir, const std::string& tag) {
  Child c;
  c.err = log_dir / (tag + ".err");
  const fs::path out = log_dir / (tag + ".out");
  args.insert(args.begin(), MIXLAB_EXE);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  c.pid = ::fork();
  REQUIRE(c.pid >= 0);
  if (c.pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, 1), ::dup2(e, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return c;
}

int wait_for(const Child& c) {
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t wait_for_checkpoint_after(const fs::path& dir, std::size_t after, const Child& c) {
  for (int k = 0; k < 60000; ++k) {
    for (const fs::path& f : mixlab::dem::list_checkpoints(dir)) {
      const std::string name = f.filename().string();  // checkpoint-<12 digits>.bin
      const std::size_t step = std::stoull(name.substr(11, 12));
      if (step > after) return step;
    }
    int status = 0;
    if (::waitpid(c.pid, &status, WNOHANG) == c.pid) return 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  FAIL("no new checkpoint after step " << after << " within 60 s");
  return 0;
}

void flip_a_byte(const fs::path& file) {
  std::string bytes = slurp(file);
  REQUIRE_FALSE(bytes.empty());
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 1);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << bytes;
}

int kill_after_checkpoints(const std::vector<std::string>& first,
                           const std::vector<std::string>& resume, const fs::path& dir,
                           const fs::path& log_dir, const KillPlan& plan) {
  std::size_t after = 0;
  int kills = 0;
  for (int attempt = 0; attempt < plan.attempts; ++attempt) {
    const Child c = start_mixlab(attempt == 0 ? first : resume, log_dir, "run");
    const std::size_t step = wait_for_checkpoint_after(dir, after, c);
    if (step == 0) break;  // it finished before a new checkpoint: nothing left to kill
    // Kill at different offsets after the checkpoint, so the kills land at different points of
    // the steps that follow it.
    std::this_thread::sleep_for(std::chrono::milliseconds(plan.offset_ms * attempt));
    ::kill(c.pid, SIGKILL);
    wait_for(c);
    ++kills;
    after = step + plan.steps_between;
  }
  return kills;
}

void require_same_files(const fs::path& a, const fs::path& b,
                        const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    INFO(name);
    const std::string x = slurp(a / name), y = slurp(b / name);
    REQUIRE_FALSE(x.empty());
    CHECK(x == y);  // byte for byte
  }
}

}  // namespace mixlab::test
