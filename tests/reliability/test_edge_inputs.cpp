// Inputs that are well-formed but unreasonable (docs/reliability.md "Edge table"): a specimen or a
// sweep too large for the machine, an output place that cannot be written, numbers at the edge of
// double range, and a file-size limit or a signal while the results are written. Each row is held
// to the contract of the bad-input tables: exit 2 (exit 1 for a computation that fails), at most
// three lines on stderr, nothing on stdout, no result file left.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "cli_runner.h"
#include "refusal.h"

namespace fs = std::filesystem;
using mixlab::test::CliResult;
using mixlab::test::count_files;
using mixlab::test::data_file;
using mixlab::test::line_count;
using mixlab::test::read_file;
using mixlab::test::ScratchDir;

namespace {

// `mixlab ARGS` run by the shell after PREFIX (an environment assignment, or `ulimit -f N;`), in
// `cwd`; stdout and stderr captured.
CliResult run_with(const std::string& prefix, const std::string& args, const fs::path& cwd) {
  const auto out = cwd / ".stdout";
  const auto err = cwd / ".stderr";
  const std::string command = "cd '" + cwd.string() + "' && " + prefix + " '" MIXLAB_EXE "' " +
                              args + " > '" + out.string() + "' 2> '" + err.string() +
                              "' < /dev/null";
  const int status = std::system(command.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_file(out);
  r.err = read_file(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

std::string expand(std::string args, const fs::path& scratch) {
  const std::vector<std::pair<std::string, std::string>> files{
      {"{glass}", data_file("reference-datasets/glass_fibre_1p5cm_smith_naylor.csv").string()},
      {"{slice}", data_file("images/ct-like-cmhb-c-seed7-0.5mm.png").string()},
      {"{gradation}", data_file("gradations/superpave-c.csv").string()},
      {"{mixture}", data_file("materials/presets/mixture-hard_limestone.toml").string()},
      {"{aggregate}", data_file("materials/presets/aggregate-hard_limestone.toml").string()},
      {"{lattice}", data_file("materials/lattice.toml").string()},
      {"{scratch}", scratch.string()}};
  for (const auto& [key, path] : files)
    for (auto at = args.find(key); at != std::string::npos; at = args.find(key))
      args.replace(at, key.size(), "'" + path + "'");
  return args;
}

// The contract: `code`, 1 to 3 lines on stderr starting with mixlab's prefix and naming
// `mention`, nothing on stdout, no file under `out`.
void require_contract(const CliResult& r, int code, const fs::path& out,
                      const std::string& mention) {
  INFO("stderr: " << r.err.substr(0, 800));
  INFO("stdout: " << r.out.substr(0, 300));
  CHECK(r.exit_code == code);
  CHECK(r.out.empty());
  CHECK(line_count(r.err) >= 1);
  CHECK(line_count(r.err) <= 3);
  CHECK(r.err.rfind("mixlab: ", 0) == 0);
  CHECK(r.err.find(mention) != std::string::npos);
  CHECK(r.err.find("boost::") == std::string::npos);
  CHECK(count_files(out) == 0);
}

struct EdgeCase {
  std::string prefix;   // before the program: environment, ulimit
  std::string args;     // after `mixlab`; {glass}, {mixture}, ... as in expand()
  int code;             // 2 bad input, 1 failed computation
  const char* mention;  // what the error line must name
};

const std::string kCrushStrength = "--strength normal:mean=149,sd=60";
const std::string kCrushPdf = "--force-pdf a=2.03,b=64,c=24,d=49";

std::vector<EdgeCase> edge_table() {
  return {
      // Sizes: estimated from the inputs and refused before anything is allocated.
      {"", "lab idt --materials {mixture} --specimen uniform:pixel_mm=0.002", 2, "disks"},
      {"",
       "lab idt --materials {mixture} --specimen synthetic:gradation={gradation},pixel_mm=0.003", 2,
       "disks"},
      {"", "lab brazilian --materials {mixture} --specimen image:{slice},pixel_mm=0.001", 2,
       "disks"},
      {"MIXLAB_MEMORY_LIMIT_GB=1",
       "lab ucs --materials {lattice} --specimen lattice:nx=4000,ny=4000,pixel_mm=1", 2,
       "MIXLAB_MEMORY_LIMIT_GB=1"},
      {"MIXLAB_MEMORY_LIMIT_GB=0.01", "lab idt --materials {mixture} --specimen uniform:pixel_mm=4",
       2, "memory limit"},
      {"MIXLAB_MEMORY_LIMIT_GB=lots", "lab idt --materials {mixture} --specimen uniform:pixel_mm=4",
       2, "MIXLAB_MEMORY_LIMIT_GB"},
      {"", "dem ucs --materials {lattice} --specimen lattice:nx=100000,ny=100000,pixel_mm=1", 2,
       "cap"},
      {"", "specimen --gradation {gradation} --pixel-mm 0.003", 2, "--pixel-mm"},
      {"", "variability --pixel-mm 0.002", 2, "--pixel-mm"},
      {"", "variability --repeats 1000000000", 2, "runs"},
      {"", "blend --percents 0:100:0.02 --repeats 100000", 2, "runs"},
      {"", "calibrate cores --materials {aggregate} --pixel-mm 0.001", 2, "--pixel-mm"},
      // 1,000,000 replicates (the options' own maximum) x 200 values = 2e8 refitted values.
      {"", "fit {scratch}/200.csv --column x --bootstrap 1000000", 2,
       "--bootstrap 1000000 x 200 values"},
      {"", "fit {scratch}/200.csv --column x --gof-bootstrap 1000000", 2,
       "--gof-bootstrap 1000000 x 200 values"},
      // Output places: checked before any work.
      {"", "fit {glass} --column strength --out {scratch}/a_file/out", 2, "a_file"},
      {"", "forcefit {glass} --column strength --out {scratch}/a_file", 2, "a_file"},
      {"", "crush " + kCrushPdf + " " + kCrushStrength + " --out {scratch}/a_file/out", 2,
       "a_file"},
      {"", "lab idt --materials {mixture} --specimen uniform:pixel_mm=4 --out {scratch}/a_file/out",
       2, "a_file"},
      {"", "specimen --gradation {gradation} --pixel-mm 2 --out {scratch}/a_file/out", 2, "a_file"},
      {"",
       "dem ucs --materials {lattice} --specimen lattice:nx=10,ny=10,pixel_mm=1 --out "
       "{scratch}/a_file/x",
       2, "a_file"},
      {"", "variability --out {scratch}/a_file/out", 2, "a_file"},
      {"", "crush " + kCrushPdf + " " + kCrushStrength + " --out /proc/mixlab-out", 2,
       "/proc/mixlab-out"},
      // Numbers past double range: refused with the coefficient named, before the computation.
      {"", "crush --force-pdf a=2.03,b=1e308,c=24,d=49 " + kCrushStrength, 2, "coefficient b"},
      {"", "crush --force-pdf a=2.03,b=64,c=1e-300,d=49 " + kCrushStrength, 2, "coefficient c"},
      {"", "crush --force-pdf a=2.03,b=64,c=24,d=-1e6 " + kCrushStrength, 2, "coefficient d"},
      {"", "crush --force-pdf a=1e308,b=64,c=24,d=49 " + kCrushStrength, 2, "coefficient a"},
      {"", "crush --force-pdf a=2.03,b=64,c=1e-300,d=49 --normalize-force-pdf " + kCrushStrength, 2,
       "coefficient c"},
      // h's density at its median 1 / (x sdlog sqrt(2 pi)) with x = e^-700 and sdlog = 1e-10:
      // 4e313.
      {"", "crush " + kCrushPdf + " --strength lognormal:meanlog=-700,sdlog=1e-10", 2,
       "strength density"},
      // (x - mean) / sd with both near the top of the range: the density is NaN.
      {"", "crush " + kCrushPdf + " --strength normal:mean=1e308,sd=1e308", 2, "strength density"},
      // shape 1e-300: a mean of Gamma(1 + 1e300) = inf.
      {"", "crush " + kCrushPdf + " --strength weibull:shape=1e-300,scale=1", 2,
       "strength density"},
  };
}

}  // namespace

TEST_CASE("every unreasonable input of the edge table is refused within the contract",
          "[cli][reliability]") {
  const auto table = edge_table();
  const auto& row =
      table[static_cast<std::size_t>(GENERATE(range(0, static_cast<int>(edge_table().size()))))];
  ScratchDir dir;
  dir.write("a_file", "a regular file where a folder is expected\n");
  std::string sample = "x\n";
  for (int i = 1; i <= 200; ++i) sample += std::to_string(100 + (i * 37) % 101) + "\n";
  dir.write("200.csv", sample);
  const bool has_out = row.args.find("--out") != std::string::npos;
  const std::string args = expand(row.args, dir.path()) + (has_out ? "" : " --out out");
  CAPTURE(row.prefix, args);
  const CliResult r = run_with(row.prefix, args, dir.path());
  require_contract(r, row.code, dir.path() / "out", row.mention);
  // Nothing else appeared in the scratch folder (no folder below the file, no default out/).
  CHECK(count_files(dir.path()) == 2);
}

TEST_CASE("fit --out below a regular file refuses before gnuplot runs and says so in one line",
          "[cli][reliability]") {
  ScratchDir dir;
  dir.write("results", "x\n");
  const std::string args = expand("fit {glass} --column strength --out results/fit", dir.path());
  const CliResult r = run_with("", args, dir.path());
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  CHECK(line_count(r.err) == 1);
  CHECK(r.err.find("results") != std::string::npos);
  CHECK(r.err.find("gnuplot") == std::string::npos);
  CHECK(r.err.find("svg") == std::string::npos);
}

TEST_CASE(
    "a file-size limit hit while fit writes its results fails in one line and leaves no folder",
    "[cli][reliability]") {
  // ulimit -f counts 512-byte blocks in /bin/sh (dash): 24 KiB per file takes the folder's 4 KiB
  // probe but not the gnuplot script of the first figure (about 65 KB with its data), the first
  // file fit writes; the shell's own redirections stay smaller.
  ScratchDir dir;
  const std::string args = expand("fit {glass} --column strength --out results", dir.path());
  const CliResult r = run_with("ulimit -f 48;", args, dir.path());
  INFO(r.err);
  CHECK(r.exit_code == 1);
  CHECK(r.out.empty());
  CHECK(line_count(r.err) == 1);
  CHECK(r.err.find("mixlab: failed: ") == 0);
  CHECK_FALSE(fs::exists(dir.path() / "results"));
}

TEST_CASE("a file-size limit hit while specimen writes its files leaves no folder",
          "[cli][reliability]") {
  ScratchDir dir;
  const std::string args =
      expand("specimen --gradation {gradation} --pixel-mm 1 --out results", dir.path());
  const CliResult r = run_with("ulimit -f 48;", args, dir.path());
  INFO(r.err);
  CHECK(r.exit_code == 1);
  CHECK(r.out.empty());
  CHECK(line_count(r.err) <= 3);
  CHECK_FALSE(fs::exists(dir.path() / "results"));
}

TEST_CASE("a results folder that already held files keeps them when the run fails",
          "[cli][reliability]") {
  ScratchDir dir;
  dir.write("results/notes.txt", "mine\n");
  const std::string args = expand("fit {glass} --column strength --out results", dir.path());
  const CliResult r = run_with("ulimit -f 48;", args, dir.path());
  CHECK(r.exit_code == 1);
  CHECK(read_file(dir.path() / "results/notes.txt") == "mine\n");
  CHECK(count_files(dir.path() / "results") == 1);
}

TEST_CASE("a failed --resume keeps the checkpoints it was given as they were",
          "[cli][reliability]") {
  ScratchDir dir;
  const std::string garbage = "not a checkpoint, but must survive a failed resume\n";
  dir.write("run/checkpoint-000000000100.bin", garbage);
  const std::string args = expand(
      "dem ucs --materials {lattice} --specimen lattice:nx=10,ny=10,pixel_mm=1 --checkpoint-every "
      "100 --resume run",
      dir.path());
  const CliResult r = run_with("", args, dir.path());
  INFO(r.err);
  CHECK(r.exit_code == 2);
  CHECK(line_count(r.err) <= 3);
  CHECK(read_file(dir.path() / "run/checkpoint-000000000100.bin") == garbage);
  CHECK(count_files(dir.path() / "run") == 1);
}

TEST_CASE("SIGTERM while fit writes its results ends the run after the last file",
          "[cli][reliability]") {
  // The signal is sent as soon as the first file appears in the folder: the writing phase holds
  // SIGTERM back, so the folder ends complete (fit.json, cells.csv, run.json and both figures),
  // never as figures without their tables.
  ScratchDir dir;
  const fs::path out = dir.path() / "results";
  const mixlab::test::Child child = mixlab::test::start_mixlab(
      {"fit", data_file("reference-datasets/glass_fibre_1p5cm_smith_naylor.csv").string(),
       "--column", "strength", "--out", out.string()},
      dir.path(), "fit");
  // Files being written have hidden temporary names (.NAME.tmp-...), as has the folder's probe:
  // the first visible file is the first one finished.
  auto finished_files = [&] {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out, ec))
      n += e.path().filename().string().front() != '.' ? 1 : 0;
    return n;
  };
  bool sent = false;
  for (int k = 0; k < 60000 && !sent; ++k) {
    if (finished_files() > 0) {
      ::kill(child.pid, SIGTERM);
      sent = true;
      break;
    }
    int status = 0;
    if (::waitpid(child.pid, &status, WNOHANG) == child.pid) {
      // Ended before any file was seen: nothing to test on this run.
      WARN("fit ended before the first file was seen");
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  REQUIRE(sent);
  const int code = mixlab::test::wait_for(child);
  CHECK((code == 128 + SIGTERM || code == 0));
  for (const char* name : {"fit.json", "cells.csv", "run.json"}) {
    CAPTURE(name);
    CHECK(fs::exists(out / name));
  }
}
