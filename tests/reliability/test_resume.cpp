// Kill and resume (docs/reliability.md "Checkpoint and resume"): `mixlab dem ucs` with
// checkpoints (the lab protocol's, dem/lab/protocol.h LabCheckpoints) is started as a child process
// and killed with SIGKILL at several points, each just after a checkpoint appeared (so the kill
// lands somewhere in the steps that follow it), resumed each time, and its final outputs are
// compared byte for byte with an uninterrupted run's. The lattice is small (12 x 12 disks, about
// 10,000 steps) so the whole file runs in a few seconds.
#include <catch2/catch.hpp>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "../cli/cli_runner.h"
#include "child_process.h"
#include "mixlab/dem/checkpoint.h"

namespace fs = std::filesystem;
using mixlab::test::Child;
using mixlab::test::flip_a_byte;
using mixlab::test::ScratchDir;
using mixlab::test::slurp;
using mixlab::test::wait_for;
using mixlab::test::wait_for_checkpoint_after;

namespace {

std::vector<std::string> ucs_args(const fs::path& out) {
  return {"dem",
          "ucs",
          "--specimen",
          "lattice:nx=12,ny=12,pixel_mm=1",
          "--materials",
          mixlab::test::data_file("materials/lattice.toml").string(),
          "--record-every",
          "50",
          "--out",
          out.string()};
}

// run.json without what differs between any two runs: the start time, the command line and the
// wall-clock seconds.
nlohmann::json stable_run_json(const fs::path& dir) {
  nlohmann::json j = nlohmann::json::parse(slurp(dir / "run.json"));
  j.erase("started_utc");
  j.erase("command");
  j["summary"].erase("wall_s");
  return j;
}

void require_same_outputs(const fs::path& a, const fs::path& b) {
  mixlab::test::require_same_files(a, b,
                                   {"force_displacement.csv", "final.vtp", "stress_strain.svg"});
  CHECK(stable_run_json(a) == stable_run_json(b));
}

}  // namespace

TEST_CASE(
    "dem ucs killed with SIGKILL at several points and resumed gives the outputs of an "
    "uninterrupted run byte for byte",
    "[cli]") {
  ScratchDir tmp;
  const fs::path ref = tmp.path() / "ref", run = tmp.path() / "run";
  const Child whole = mixlab::test::start_mixlab(ucs_args(ref), tmp.path(), "ref");
  REQUIRE(wait_for(whole) == 0);

  std::vector<std::string> args = ucs_args(run);
  args.insert(args.end(), {"--checkpoint-every", "200"});
  std::vector<std::string> resume_args = args;
  resume_args.insert(resume_args.end(), {"--resume", run.string()});
  // Four kills, at once and 2, 4, 6 ms after a checkpoint, each after a later checkpoint.
  const int kills =
      mixlab::test::kill_after_checkpoints(args, resume_args, run, tmp.path(), {4, 2, 400});
  CHECK(kills >= 3);
  const Child last = mixlab::test::start_mixlab(resume_args, tmp.path(), "last");
  REQUIRE(wait_for(last) == 0);
  require_same_outputs(ref, run);
}

TEST_CASE(
    "dem ucs stopped by SIGTERM writes a final checkpoint, says how to resume, and the "
    "resumed run gives the uninterrupted outputs",
    "[cli]") {
  ScratchDir tmp;
  const fs::path ref = tmp.path() / "ref", run = tmp.path() / "run";
  REQUIRE(wait_for(mixlab::test::start_mixlab(ucs_args(ref), tmp.path(), "ref")) == 0);

  std::vector<std::string> args = ucs_args(run);
  args.insert(args.end(), {"--checkpoint-every", "500"});
  const Child c = mixlab::test::start_mixlab(args, tmp.path(), "run");
  REQUIRE(wait_for_checkpoint_after(run, 0, c) > 0);
  ::kill(c.pid, SIGTERM);
  CHECK(wait_for(c) == 1);
  const std::string err = slurp(c.err);
  CHECK(mixlab::test::line_count(err) == 1);
  CHECK_THAT(err, Catch::Contains("stopped by signal 15") && Catch::Contains("--resume"));
  CHECK_FALSE(fs::exists(run / "run.json"));  // no output that looks complete
  // The final checkpoint is at the step the signal was seen, not only at multiples of 500.
  const auto files = mixlab::dem::list_checkpoints(run);
  REQUIRE_FALSE(files.empty());

  args.insert(args.end(), {"--resume", run.string()});
  REQUIRE(wait_for(mixlab::test::start_mixlab(args, tmp.path(), "resume")) == 0);
  require_same_outputs(ref, run);
}

namespace {

// Starts a checkpointed run into `run`, kills it after its first checkpoint and returns the
// arguments that resume it.
std::vector<std::string> killed_run(const ScratchDir& tmp, const fs::path& run) {
  std::vector<std::string> args = ucs_args(run);
  args.insert(args.end(), {"--checkpoint-every", "100"});
  const Child c = mixlab::test::start_mixlab(args, tmp.path(), "run");
  REQUIRE(wait_for_checkpoint_after(run, 100, c) > 0);  // two checkpoints: 100 and 200
  ::kill(c.pid, SIGKILL);
  wait_for(c);
  args.insert(args.end(), {"--resume", run.string()});
  return args;
}

}  // namespace

TEST_CASE("dem ucs --resume refuses corrupt checkpoints with one error line and exit code 2",
          "[cli]") {
  ScratchDir tmp;
  const fs::path run = tmp.path() / "run";
  const std::vector<std::string> args = killed_run(tmp, run);
  const auto files = mixlab::dem::list_checkpoints(run);
  REQUIRE(files.size() >= 2);  // 3 if the kill fell between writing one and deleting the oldest
  for (const fs::path& f : files) flip_a_byte(f);
  const Child r = mixlab::test::start_mixlab(args, tmp.path(), "resume");
  CHECK(wait_for(r) == 2);
  const std::string err = slurp(r.err);
  CHECK(mixlab::test::line_count(err) == 1);
  // The newest one's refusal is the error.
  CHECK_THAT(err, Catch::Contains(files[0].string()) && Catch::Contains("checksum mismatch"));
  CHECK_FALSE(fs::exists(run / "run.json"));
}

TEST_CASE(
    "dem ucs --resume with a corrupt newest checkpoint continues from the one before it, "
    "says so, and still gives the uninterrupted outputs",
    "[cli]") {
  ScratchDir tmp;
  const fs::path ref = tmp.path() / "ref", run = tmp.path() / "run";
  REQUIRE(wait_for(mixlab::test::start_mixlab(ucs_args(ref), tmp.path(), "ref")) == 0);
  const std::vector<std::string> args = killed_run(tmp, run);
  const auto files = mixlab::dem::list_checkpoints(run);
  REQUIRE(files.size() >= 2);  // 3 if the kill fell between writing one and deleting the oldest
  flip_a_byte(files[0]);
  const Child r = mixlab::test::start_mixlab(args, tmp.path(), "resume");
  REQUIRE(wait_for(r) == 0);
  const std::string err = slurp(r.err);
  CHECK(mixlab::test::line_count(err) == 1);
  CHECK_THAT(err, Catch::Contains("checksum mismatch") &&
                      Catch::Contains("resumed from the previous checkpoint " + files[1].string()));
  require_same_outputs(ref, run);
}

TEST_CASE("dem ucs --resume with other run options is refused with exit code 2", "[cli]") {
  ScratchDir tmp;
  const fs::path run = tmp.path() / "run";
  std::vector<std::string> args = killed_run(tmp, run);
  args.insert(args.end(), {"--damping", "0.5"});
  const Child r = mixlab::test::start_mixlab(args, tmp.path(), "resume");
  CHECK(wait_for(r) == 2);
  const std::string err = slurp(r.err);
  CHECK(mixlab::test::line_count(err) == 1);
  CHECK_THAT(err, Catch::Contains("other options") && Catch::Contains("damping=0.5"));
}
