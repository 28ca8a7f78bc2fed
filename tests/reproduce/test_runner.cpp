// The step runner (apps/reproduce/jobs.h) with a stand-in program: a shell script that records
// its arguments, writes a JSON document and exits with the code its job asks for.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.h"
#include "mixlab/reproduce/jobs.h"

namespace fs = std::filesystem;
namespace rp = mixlab::reproduce;
using mixlab::test::read_file;

namespace {

// A folder with a stand-in program: `prog ID CODE --out DIR --json --quiet [--resume]` appends
// its arguments to calls.txt, its OMPI_COMM_WORLD_SIZE and OMP_NUM_THREADS to env.txt, creates DIR,
// prints {"id": ID} and exits CODE (after a message on stderr when CODE is not 0).
struct Bench {
  fs::path dir;
  fs::path program;
  Bench() {
    dir = fs::temp_directory_path() / ("mixlab-reproduce-runner-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    program = dir / "prog.sh";
    std::ofstream(program) << "#!/bin/sh\n"
                              "echo \"$*\" >> '"
                           << (dir / "calls.txt").string()
                           << "'\n"
                              "echo \"${OMPI_COMM_WORLD_SIZE}:${OMP_NUM_THREADS}\" > '"
                           << (dir / "env.txt").string()
                           << "'\n"
                              "id=$1; code=$2; shift 2\n"
                              "while [ $# -gt 0 ]; do [ \"$1\" = --out ] && mkdir -p \"$2\"; "
                              "shift; done\n"
                              "echo \"{\\\"id\\\": \\\"$id\\\"}\"\n"
                              "[ \"$code\" = 0 ] || echo \"it broke: $id\" >&2\n"
                              "exit $code\n";
    fs::permissions(program, fs::perms::owner_all);
  }
  ~Bench() { fs::remove_all(dir); }
  rp::RunnerOptions options(bool resume) const {
    rp::RunnerOptions o;
    o.program = program;
    o.steps_dir = dir / "steps";
    o.workers = 2;
    o.resume = resume;
    return o;
  }
  int calls() const {
    std::ifstream in(dir / "calls.txt");
    int n = 0;
    for (std::string line; std::getline(in, line);) ++n;
    return n;
  }
};

}  // namespace

TEST_CASE("every job runs once with its arguments and its stdout becomes its document",
          "[reproduce]") {
  Bench b;
  const std::vector<rp::Job> jobs{
      {"a", {"a", "0"}, false, 1.0}, {"b", {"b", "0"}, false, 2.0}, {"c", {"c", "0"}, false, 3.0}};
  const auto out = rp::run_jobs(jobs, b.options(false));
  REQUIRE(out.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(out[i].id == jobs[i].id);
    CHECK(out[i].finished);
    CHECK_FALSE(out[i].skipped);
    CHECK(read_file(b.dir / "steps" / (jobs[i].id + ".json")) ==
          "{\"id\": \"" + jobs[i].id + "\"}\n");
    CHECK(fs::exists(b.dir / "steps" / (jobs[i].id + ".done")));
  }
  CHECK(b.calls() == 3);
  CHECK(read_file(b.dir / "calls.txt")
            .find("a 0 --out " + (b.dir / "steps" / "a").string() + " --json --quiet") !=
        std::string::npos);
}

TEST_CASE("a failed job reports its exit code and last message, and others still run",
          "[reproduce]") {
  Bench b;
  const auto out = rp::run_jobs(
      {{"bad", {"bad", "3"}, false, 1.0}, {"good", {"good", "0"}, false, 1.0}}, b.options(false));
  CHECK_FALSE(out[0].finished);
  CHECK(out[0].exit_code == 3);
  CHECK(out[0].error == "it broke: bad");
  CHECK_FALSE(fs::exists(b.dir / "steps" / "bad.done"));
  CHECK(out[1].finished);
}

TEST_CASE(
    "with resume, finished jobs are skipped with their recorded times and the unfinished run "
    "again",
    "[reproduce]") {
  Bench b;
  const auto first = rp::run_jobs({{"x", {"x", "0"}, false, 1.0}, {"y", {"y", "5"}, false, 1.0}},
                                  b.options(false));
  REQUIRE(b.calls() == 2);
  // A shell's start alone takes CPU time, so wait4's rusage of a finished job is above zero.
  CHECK(first[0].cpu_s > 0.0);
  CHECK(first[0].wall_s > 0.0);
  const auto again =
      rp::run_jobs({{"x", {"x", "0"}, false, 1.0}, {"y", {"y", "0"}, false, 1.0}}, b.options(true));
  CHECK(again[0].skipped);
  CHECK(again[0].finished);
  // Read back from x.done, written with fmt's shortest round-trip form of each double.
  CHECK(again[0].wall_s == first[0].wall_s);
  CHECK(again[0].cpu_s == first[0].cpu_s);
  CHECK_FALSE(again[1].skipped);
  CHECK(again[1].finished);
  CHECK(b.calls() == 3);  // only y again
}

TEST_CASE("an unfinished sweep continues its database with --resume, another job starts afresh",
          "[reproduce]") {
  Bench b;
  const fs::path steps = b.dir / "steps";
  fs::create_directories(steps / "sweep");
  std::ofstream(steps / "sweep" / "sweep.db") << "runs so far";
  fs::create_directories(steps / "plain");
  std::ofstream(steps / "plain" / "half-written.csv") << "1,2";
  rp::run_jobs({{"sweep", {"sweep", "0"}, true, 1.0}, {"plain", {"plain", "0"}, false, 1.0}},
               b.options(true));
  const std::string calls = read_file(b.dir / "calls.txt");
  CHECK(calls.find("sweep 0 --out " + (steps / "sweep").string() + " --json --quiet --resume") !=
        std::string::npos);
  CHECK(calls.find("plain 0 --out " + (steps / "plain").string() + " --json --quiet\n") !=
        std::string::npos);
  CHECK(fs::exists(steps / "sweep" / "sweep.db"));
  CHECK_FALSE(fs::exists(steps / "plain" / "half-written.csv"));
}

TEST_CASE(
    "a job's command names data and output files from data/ and OUT/ and is quoted for a shell",
    "[reproduce]") {
  const rp::Job j{"v",
                  {"verify", "--config", "/x/data/examples/a.toml", "--note", "two words",
                   "--materials", "/tmp/r/inputs/m.toml"},
                  false,
                  1.0};
  CHECK(rp::job_command(j, "/x/data", "/tmp/r") ==
        "mixlab verify --config data/examples/a.toml --note 'two words' --materials "
        "OUT/inputs/m.toml");
}

TEST_CASE("a step runs on one OpenMP thread and without the MPI launcher's variables",
          "[reproduce]") {
  Bench b;
  // As under mpirun (OMPI_COMM_WORLD_SIZE is what sweep::launched_under_mpi reads), with a
  // thread count the step must not take.
  ::setenv("OMPI_COMM_WORLD_SIZE", "2", 1);
  ::setenv("OMP_NUM_THREADS", "4", 1);
  const auto out = rp::run_jobs({{"e", {"e", "0"}, false, 1.0}}, b.options(false));
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
  ::unsetenv("OMP_NUM_THREADS");
  REQUIRE(out.at(0).finished);
  CHECK(read_file(b.dir / "env.txt") == ":1\n");
}
