// Kill and resume of `mixlab lab` (docs/reliability.md "Checkpoint and resume"): an IDT
// on a small uniform matrix disk (4 mm pixels, 489 disks, about 10,000 steps, well under a second
// uninterrupted) is started with checkpoints as a child process, SIGKILLed at several points just
// after a fresh checkpoint appeared, resumed each time, and its force_displacement.csv, the
// stage snapshots and result.json (less its wall times) must be the same bytes as an
// uninterrupted run's: the checkpoint must carry the curve, the peak tracking and the stop count
// of the loading run, and the stage re-run after a resume must find the same steps.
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
#include "mixlab/dem/lab/protocol.h"
#include "mixlab/dem/lab/specimen_model.h"
#include "mixlab/dem/materials.h"
#include "mixlab/dem/specimen/geometry.h"

namespace fs = std::filesystem;
using mixlab::test::Child;
using mixlab::test::ScratchDir;
using mixlab::test::slurp;
using mixlab::test::start_mixlab;
using mixlab::test::wait_for;
using mixlab::test::wait_for_checkpoint_after;

namespace {

std::vector<std::string> idt_args(const fs::path& out) {
  return {"lab",         "idt",
          "--specimen",  "uniform:pixel_mm=4,phase=matrix",
          "--materials", mixlab::test::data_file("materials/presets/matrix.toml").string(),
          "--quiet",     "--out",
          out.string()};
}

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// result.json without what differs between any two runs: the wall-clock seconds.
nlohmann::json stable_result(const fs::path& dir) {
  nlohmann::json j = nlohmann::json::parse(slurp(dir / "result.json"));
  for (const char* key : {"wall_s", "loading_wall_s", "stage_rerun_wall_s"}) {
    REQUIRE(j.contains(key));
    j.erase(key);
  }
  return j;
}

void require_same_outputs(const fs::path& a, const fs::path& b) {
  mixlab::test::require_same_files(
      a, b,
      {"force_displacement.csv", "force_displacement.svg", "contacts_case_I_peak.csv",
       "contacts_case_II_half_peak.csv", "stage_case_I_peak.vtp", "final.vtp"});
  CHECK(stable_result(a) == stable_result(b));
}

const std::vector<std::string> every_200 = {"--checkpoint-every", "200"};

}  // namespace

TEST_CASE(
    "lab idt killed with SIGKILL at several points and resumed gives the outputs of an "
    "uninterrupted run byte for byte",
    "[cli]") {
  ScratchDir tmp;
  const fs::path ref = tmp.path() / "ref", run = tmp.path() / "run";
  REQUIRE(wait_for(start_mixlab(idt_args(ref), tmp.path(), "ref")) == 0);

  const std::vector<std::string> args = with(idt_args(run), every_200);
  const std::vector<std::string> resume_args = with(args, {"--resume", run.string()});
  // Three kills, at once and 3 and 6 ms after a checkpoint, each after a later checkpoint.
  const int kills =
      mixlab::test::kill_after_checkpoints(args, resume_args, run, tmp.path(), {3, 3, 1000});
  CHECK(kills >= 2);  // 3 unless a loaded machine let a run pass 1,000 steps between two polls
  REQUIRE(wait_for(start_mixlab(resume_args, tmp.path(), "last")) == 0);
  require_same_outputs(ref, run);
}

TEST_CASE(
    "lab idt stopped by SIGTERM writes a final checkpoint and no result, and its resume "
    "gives the uninterrupted outputs",
    "[cli]") {
  ScratchDir tmp;
  const fs::path ref = tmp.path() / "ref", run = tmp.path() / "run";
  REQUIRE(wait_for(start_mixlab(idt_args(ref), tmp.path(), "ref")) == 0);
  const std::vector<std::string> args = with(idt_args(run), every_200);
  const Child c = start_mixlab(args, tmp.path(), "run");
  REQUIRE(wait_for_checkpoint_after(run, 0, c) > 0);
  ::kill(c.pid, SIGTERM);
  const int code = wait_for(c);
  CHECK(code == 1);
  const std::string err = slurp(c.err);
  CHECK(mixlab::test::line_count(err) == 1);
  CHECK_THAT(err, Catch::Contains("stopped by signal 15") && Catch::Contains("--resume"));
  CHECK_FALSE(fs::exists(run / "result.json"));  // no output that looks complete
  REQUIRE_FALSE(mixlab::dem::list_checkpoints(run).empty());
  REQUIRE(wait_for(start_mixlab(with(args, {"--resume", run.string()}), tmp.path(), "resume")) ==
          0);
  require_same_outputs(ref, run);
}

namespace {

// A checkpointed run into `run`, killed after its second checkpoint; returns its arguments.
std::vector<std::string> killed_run(const ScratchDir& tmp, const fs::path& run) {
  const std::vector<std::string> args = with(idt_args(run), every_200);
  const Child c = start_mixlab(args, tmp.path(), "run");
  REQUIRE(wait_for_checkpoint_after(run, 200, c) > 0);  // two checkpoints: 200 and 400
  ::kill(c.pid, SIGKILL);
  wait_for(c);
  return args;
}

}  // namespace

TEST_CASE("lab idt --resume refuses corrupt checkpoints with one error line and exit code 2",
          "[cli]") {
  ScratchDir tmp;
  const fs::path run = tmp.path() / "run";
  const std::vector<std::string> args = killed_run(tmp, run);
  const auto files = mixlab::dem::list_checkpoints(run);
  REQUIRE(files.size() >= 2);
  for (const fs::path& f : files) mixlab::test::flip_a_byte(f);
  const Child r = start_mixlab(with(args, {"--resume", run.string()}), tmp.path(), "resume");
  CHECK(wait_for(r) == 2);
  const std::string err = slurp(r.err);
  CHECK(mixlab::test::line_count(err) == 1);
  CHECK_THAT(err, Catch::Contains(files[0].string()) && Catch::Contains("checksum mismatch"));
  CHECK_FALSE(fs::exists(run / "result.json"));
}

TEST_CASE(
    "lab idt --resume with a corrupt newest checkpoint continues from the one before it "
    "and still gives the uninterrupted outputs",
    "[cli]") {
  ScratchDir tmp;
  const fs::path ref = tmp.path() / "ref", run = tmp.path() / "run";
  REQUIRE(wait_for(start_mixlab(idt_args(ref), tmp.path(), "ref")) == 0);
  const std::vector<std::string> args = killed_run(tmp, run);
  const auto files = mixlab::dem::list_checkpoints(run);
  REQUIRE(files.size() >= 2);
  mixlab::test::flip_a_byte(files[0]);
  const Child r = start_mixlab(with(args, {"--resume", run.string()}), tmp.path(), "resume");
  REQUIRE(wait_for(r) == 0);
  const std::string err = slurp(r.err);
  CHECK(mixlab::test::line_count(err) == 1);
  CHECK_THAT(err, Catch::Contains("checksum mismatch") &&
                      Catch::Contains("resumed from the previous checkpoint " + files[1].string()));
  require_same_outputs(ref, run);
}

TEST_CASE("lab idt --resume with another platen velocity is refused with exit code 2", "[cli]") {
  // The velocity is not in the model (the platen is set moving after construction) but is in the
  // saved wall state, so without the options check a resume would silently keep the old one.
  ScratchDir tmp;
  const fs::path run = tmp.path() / "run";
  const std::vector<std::string> args = killed_run(tmp, run);
  const Child r = start_mixlab(with(args, {"--resume", run.string(), "--velocity-mm-s", "40"}),
                               tmp.path(), "resume");
  CHECK(wait_for(r) == 2);
  const std::string err = slurp(r.err);
  CHECK(mixlab::test::line_count(err) == 1);
  CHECK_THAT(err, Catch::Contains("other options") && Catch::Contains("velocity_m_s=0.04 "));
}

namespace {

namespace lab = mixlab::dem::lab;
namespace sp = mixlab::dem::specimen;

// The model of `lab idt --specimen uniform:pixel_mm=4,phase=matrix --materials matrix.toml`:
// the matrix preset at 4 mm and 50 mm thickness on the 100 mm disk, with its arc strips.
mixlab::dem::Model idt_model() {
  const double p = 4e-3;
  const std::string preset = mixlab::test::data_file("materials/presets/matrix.toml").string();
  const auto m = lab::at_resolution(mixlab::dem::load_materials(preset), p, 0.05);
  const int n = sp::geometry_box_pixels(sp::Geometry::disk100, p);
  const auto mask = sp::geometry_mask(sp::Geometry::disk100, n, n);
  std::vector<sp::Phase> phases;
  for (bool in : mask) phases.push_back(in ? sp::Phase::matrix : sp::Phase::outside);
  mixlab::dem::Model model = lab::specimen_model(sp::Raster(n, n, p, phases), m, {});
  lab::add_loading_walls(model, lab::LabTest::idt, m);
  return model;
}

void require_same_curve(const std::vector<lab::LoadPoint>& a,
                        const std::vector<lab::LoadPoint>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO("LoadPoint " << k);
    CHECK(a[k].step == b[k].step);
    CHECK(a[k].time == b[k].time);  // bit for bit: the same steps in the same order
    CHECK(a[k].displacement == b[k].displacement);
    CHECK(a[k].load == b[k].load);
    CHECK(a[k].load_top == b[k].load_top);
    CHECK(a[k].load_bottom == b[k].load_bottom);
    CHECK(a[k].broken == b[k].broken);
    CHECK(a[k].velocity == b[k].velocity);
  }
}

}  // namespace

TEST_CASE(
    "run_lab_test paused before the peak, after it and inside the stop confirmation and "
    "resumed each time from its checkpoint gives the uninterrupted result",
    "[dem]") {
  // The pause points come from the uninterrupted run (so they stay right when the engine
  // changes): halfway to the peak checks the curve; halfway from the peak to the first record
  // below the stop fraction checks the peak tracking (a lost peak would move peak_index); three
  // records after that first one, inside the 10-record confirmation, checks the count of records
  // below the stop fraction (a lost count would end the run three records late).
  const mixlab::dem::Model model = idt_model();
  const lab::LabOptions plain;
  const lab::LabResult whole = lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, plain);
  REQUIRE(whole.outcome == lab::Outcome::post_peak_drop);
  const std::size_t every = plain.record_every;
  const std::size_t peak_step = whole.curve[whole.peak_index].step;
  std::size_t first_below = 0;
  for (std::size_t k = whole.peak_index; k < whole.curve.size() && first_below == 0; ++k)
    if (whole.curve[k].load < plain.stop_fraction * whole.peak_load)
      first_below = whole.curve[k].step;
  REQUIRE(first_below > peak_step + 2 * every);
  REQUIRE(first_below + 3 * every < whole.steps);
  const std::vector<std::size_t> pauses = {peak_step / 2 / every * every,
                                           (peak_step + first_below) / 2 / every * every,
                                           first_below + 3 * every};
  REQUIRE(pauses[0] > 0);

  ScratchDir tmp;
  std::size_t step = 0, target = 0;
  lab::LabOptions o;
  o.progress = [&](const lab::Progress& p) { step = p.step; };
  o.checkpoints.dir = tmp.path();
  o.checkpoints.every_steps = 100000;  // only the final checkpoint of each pause
  o.checkpoints.stop = [&] { return step >= target; };
  o.checkpoints.context = "test";
  for (const std::size_t pause : pauses) {
    target = pause;
    const lab::LabResult part = lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, o);
    REQUIRE(part.paused);
    CHECK(part.steps == pause);
    CHECK(part.last_checkpoint == mixlab::dem::checkpoint_path(tmp.path(), pause));
    o.checkpoints.resume = tmp.path();
  }
  target = 1u << 30;
  const lab::LabResult resumed = lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, o);
  REQUIRE_FALSE(resumed.paused);
  CHECK(resumed.resumed_from == mixlab::dem::checkpoint_path(tmp.path(), pauses[2]));
  CHECK(resumed.resume_note.empty());
  require_same_curve(resumed.curve, whole.curve);
  CHECK(resumed.steps == whole.steps);
  CHECK(resumed.peak_index == whole.peak_index);
  CHECK(resumed.peak_load == whole.peak_load);
  CHECK(resumed.stiffness == whole.stiffness);
  REQUIRE(resumed.stages.size() == whole.stages.size());
  for (std::size_t k = 0; k < whole.stages.size(); ++k) {
    CHECK(resumed.stages[k].step == whole.stages[k].step);
    CHECK(resumed.stages[k].load == whole.stages[k].load);
  }
  CHECK(resumed.failure_at_end.all.total() == whole.failure_at_end.all.total());
}

TEST_CASE(
    "run_lab_test with the quiet-interval rate, paused inside a slow interval after a break "
    "and resumed, gives the uninterrupted result",
    "[dem]") {
  // The schedule's state (the step of the last break) is not in the checkpoint: the resumed run
  // rebuilds it from the curve. Paused 2 records after the first break, inside the quiet_steps
  // window: a resumed run that forgot the break would move the platen fast and change the bits.
  const mixlab::dem::Model model = idt_model();
  lab::LabOptions plain;
  plain.fast_velocity = 0.2;
  plain.quiet_steps = 200;
  const lab::LabResult whole = lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, plain);
  REQUIRE(whole.outcome == lab::Outcome::post_peak_drop);
  std::size_t first_break = 0;
  for (const auto& p : whole.curve)
    if (first_break == 0 && p.broken[0] + p.broken[1] + p.broken[2] > 0) first_break = p.step;
  REQUIRE(first_break > 0);
  const std::size_t pause = first_break + 2 * plain.record_every;
  REQUIRE(pause < whole.steps);

  ScratchDir tmp;
  std::size_t step = 0;
  lab::LabOptions o = plain;
  o.progress = [&](const lab::Progress& p) {
    if (!p.rerun) step = p.step;  // the stage re-run passes the pause step again
  };
  o.checkpoints.dir = tmp.path();
  o.checkpoints.every_steps = 100000;
  o.checkpoints.stop = [&] { return step >= pause && step < pause + plain.record_every; };
  o.checkpoints.context = "test";
  const lab::LabResult part = lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, o);
  REQUIRE(part.paused);
  REQUIRE(part.steps == pause);
  o.checkpoints.resume = tmp.path();
  const lab::LabResult resumed = lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, o);
  REQUIRE_FALSE(resumed.paused);
  require_same_curve(resumed.curve, whole.curve);
  CHECK(resumed.peak_load == whole.peak_load);
  REQUIRE(resumed.stages.size() == whole.stages.size());
  for (std::size_t k = 0; k < whole.stages.size(); ++k)
    CHECK(resumed.stages[k].load == whole.stages[k].load);
  // A checkpoint of this run is refused by a constant-rate run (the options text names the rate).
  lab::LabOptions constant = o;
  constant.fast_velocity = 0.0;
  CHECK_THROWS_WITH(lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, constant),
                    Catch::Contains("fast_velocity_m_s=0.2"));
}

TEST_CASE("run_lab_test refuses to resume a checkpoint written with another stop fraction",
          "[dem]") {
  const mixlab::dem::Model model = idt_model();
  ScratchDir tmp;
  bool stop = false;
  lab::LabOptions o;
  o.checkpoints.dir = tmp.path();
  o.checkpoints.stop = [&] { return stop; };
  o.progress = [&](const lab::Progress& p) { stop = p.step >= 400; };
  REQUIRE(lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, o).paused);
  o.checkpoints.resume = tmp.path();
  o.stop_fraction = 0.5;
  CHECK_THROWS_AS(lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, o),
                  mixlab::dem::DemInputError);
  CHECK_THROWS_WITH(lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, o),
                    Catch::Contains("stop_fraction=0.7") && Catch::Contains("stop_fraction=0.5"));
}

TEST_CASE(
    "run_lab_test stopped during the stage re-run resumes from the checkpoint of the ended "
    "loading run and gives the uninterrupted stages",
    "[dem]") {
  const mixlab::dem::Model model = idt_model();
  const lab::LabResult whole = lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, {});
  REQUIRE(whole.stages.size() == 3);
  ScratchDir tmp;
  bool in_rerun = false;
  lab::LabOptions o;
  o.progress = [&](const lab::Progress& p) { in_rerun = p.rerun; };
  o.checkpoints.dir = tmp.path();
  o.checkpoints.stop = [&] { return in_rerun; };
  const lab::LabResult part = lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, o);
  REQUIRE(part.paused);
  CHECK(part.stages.empty());
  CHECK(part.steps == whole.steps);
  // The checkpoint written when the loading run ended, not one before it.
  CHECK(part.last_checkpoint == mixlab::dem::checkpoint_path(tmp.path(), whole.steps));

  o.checkpoints.stop = [] { return false; };
  o.checkpoints.resume = tmp.path();
  const lab::LabResult rest = lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, o);
  REQUIRE_FALSE(rest.paused);
  CHECK(rest.resumed_from == part.last_checkpoint);
  require_same_curve(rest.curve, whole.curve);
  CHECK(rest.outcome == whole.outcome);
  CHECK(rest.peak_load == whole.peak_load);
  REQUIRE(rest.stages.size() == whole.stages.size());
  for (std::size_t k = 0; k < whole.stages.size(); ++k) {
    CHECK(rest.stages[k].step == whole.stages[k].step);
    CHECK(rest.stages[k].load == whole.stages[k].load);
    CHECK(rest.stages[k].snapshot.contacts.size() == whole.stages[k].snapshot.contacts.size());
  }
  CHECK(rest.failure_at_peak->all.total() == whole.failure_at_peak->all.total());
}
