// `mixlab reproduce` end to end ([slow]): the quick report with every section, an interrupted run
// continued with --resume giving the same numbers as an uninterrupted one, and the page rendered
// by headless Chromium (Debian's chromium package); and ([mpi]) three steps under mpirun -np 2.
#include <catch2/catch.hpp>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "mixlab/dem/specimen/image.h"
#include "mixlab/reproduce/items.h"

namespace fs = std::filesystem;
using mixlab::test::run_mixlab;
using mixlab::test::ScratchDir;
using nlohmann::json;

namespace {

json read_json(const fs::path& p) {
  return json::parse(std::ifstream(p));
}

// report.json without what differs between two runs of the same steps: times and commands.
json numbers(json report) {
  report.erase("wall_s");
  report.erase("steps_wall_s");
  report.erase("steps_cpu_s");
  report.erase("steps");
  for (auto& item : report["items"]) item.erase("notes");
  return report;
}

// A reduced report: the granite crack runs and the lab-blend sweep, resumable steps of both kinds.
const std::string some_steps = "--steps cracks-granite,blend-4.2";

}  // namespace

TEST_CASE("the quick report gives every section a verdict and a reason where not reproduced",
          "[reproduce][slow]") {
  ScratchDir dir;
  const auto r = run_mixlab("reproduce --pixel-mm 2 --out r --json --quiet", dir.path());
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  std::set<std::string> ids;
  for (const auto& item : j["items"]) {
    ids.insert(item["id"].get<std::string>());
    if (item["verdict"] != "reproduced") CHECK_FALSE(item["reason"].get<std::string>().empty());
    // Each row under its header's columns.
    if (item.contains("table"))
      for (const auto& row : item["table"]["rows"])
        CHECK(row.size() == item["table"]["header"].size());
  }
  for (const auto& s : mixlab::reproduce::item_specs()) CHECK(ids.count(s.id) == 1);
  for (const auto& step : j["steps"]) CHECK(step["finished"].get<bool>());
}

TEST_CASE(
    "a killed reproduce run continued with --resume gives the numbers of an uninterrupted one",
    "[reproduce][slow]") {
  ScratchDir dir;
  REQUIRE(run_mixlab("reproduce --out whole --quiet " + some_steps, dir.path()).exit_code == 0);
  // The same run in its own process group, killed (SIGKILL to the group: the program and its
  // steps) once its first step has finished, then continued.
  const fs::path out = dir.path() / "cut";
  std::string program = MIXLAB_EXE;
  std::vector<std::string> args{program,
                                "reproduce",
                                "--out",
                                out.string(),
                                "--quiet",
                                "--steps",
                                "cracks-granite,blend-4.2"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  pid_t pid = -1;
  REQUIRE(::posix_spawn(&pid, argv[0], nullptr, &attr, argv.data(), environ) == 0);
  posix_spawnattr_destroy(&attr);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(20);
  while (!fs::exists(out / "steps" / "cracks-granite.done") &&
         !fs::exists(out / "steps" / "blend-4.2.done") &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ::kill(-pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(WIFSIGNALED(status));
  REQUIRE_FALSE(fs::exists(out / "report.json"));
  const auto resumed = run_mixlab("reproduce --out cut --resume --quiet " + some_steps, dir.path());
  REQUIRE(resumed.exit_code == 0);
  CHECK(numbers(read_json(out / "report.json")) ==
        numbers(read_json(dir.path() / "whole" / "report.json")));
}

TEST_CASE("under mpirun -np 2 both ranks run steps and the report has the thread pool's numbers",
          "[reproduce][mpi]") {
  const std::string mpirun = MIXLAB_MPIEXEC;
  if (mpirun.empty()) {
    WARN("MPI test skipped: built without MPI");
    return;
  }
  // Three steps of 0.5-5 s of CPU each: rank 1 has started and asked for a step long before
  // rank 0's own worker could finish all three.
  const std::string steps = "--steps predicted-sandstone,predicted-soft_limestone,crush";
  ScratchDir dir;
  REQUIRE(run_mixlab("reproduce --out threads --quiet " + steps, dir.path()).exit_code == 0);
  const std::string command = "cd '" + dir.path().string() + "' && '" + mpirun +
                              "' -np 2 --allow-run-as-root --oversubscribe '" + MIXLAB_EXE +
                              "' reproduce --out mpi --quiet --json " + steps +
                              " >mpi.json 2>mpi.log";
  const int status = std::system(command.c_str());
  INFO(mixlab::test::read_file(dir.path() / "mpi.log"));
  REQUIRE(status == 0);
  const json report = read_json(dir.path() / "mpi.json");  // only rank 0 prints
  std::set<std::string> processes;
  for (const auto& step : report["steps"]) {
    CHECK(step["finished"].get<bool>());
    processes.insert(step["process"].get<std::string>());
  }
  CHECK(processes.size() == 2);
  CHECK(numbers(report) == numbers(read_json(dir.path() / "threads" / "report.json")));
}

TEST_CASE("the report page renders in headless Chromium to a picture that is not blank",
          "[reproduce][slow]") {
  ScratchDir dir;
  REQUIRE(run_mixlab("reproduce --out r --quiet --steps crush", dir.path()).exit_code == 0);
  const fs::path png = dir.path() / "page.png";
  const std::string command =
      "chromium --headless --no-sandbox --disable-gpu --hide-scrollbars "
      "--window-size=1200,2400 --screenshot=" +
      png.string() + " file://" + (dir.path() / "r" / "report.html").string() + " >/dev/null 2>&1";
  REQUIRE(std::system(command.c_str()) == 0);
  const auto image = mixlab::dem::specimen::read_grey_image(png);
  REQUIRE(image.width == 1200);
  const double white = image.bit_depth == 16 ? 65535.0 : 255.0;
  std::size_t inked = 0;
  std::set<int> levels;
  for (auto v : image.values) {
    inked += v < 0.9 * white ? 1 : 0;
    levels.insert(static_cast<int>(v));
  }
  // Text, tables, badges and the figure: a blank or failed page is one or two grey levels.
  CHECK(static_cast<double>(inked) / static_cast<double>(image.values.size()) > 0.01);
  CHECK(levels.size() > 20);
}

TEST_CASE("reproduce refuses bad input in one line with exit code 2 before any run",
          "[reproduce][cli]") {
  ScratchDir dir;
  auto check_error = [&](const std::string& args, const std::string& says) {
    const auto r = run_mixlab("reproduce --quiet " + args, dir.path());
    INFO(args << " -> " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(mixlab::test::line_count(r.err) == 1);
    CHECK(r.err.find(says) != std::string::npos);
    CHECK(r.out.empty());
  };
  check_error("--pixel-mm 3 --out a", "--pixel-mm 3: give 2 (quick), 1 (full) or 0.5");
  check_error("--out b --resume", "--resume: ");
  check_error("--out c --steps nosuch", "--steps nosuch: no step id starts with these");
  CHECK_FALSE(fs::exists(dir.path() / "a"));
  CHECK_FALSE(fs::exists(dir.path() / "c"));
  fs::create_directories(dir.path() / "d" / "steps");
  check_error("--out d", "already holds a reproduce run");
}
