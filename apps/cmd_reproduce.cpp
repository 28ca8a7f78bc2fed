// mixlab reproduce: the seed's studies on the shipped presets and specimens, table by table, in
// one report with a computed verdict per section (docs/reproduce.md).
//
//   mixlab reproduce --pixel-mm 2 --out out/r            # the quick run
//   mixlab reproduce --pixel-mm 2 --out out/r --resume   # continue an interrupted one
//   mpirun -np 2 mixlab reproduce --out out/r            # the steps over MPI ranks
//
// The runs are ordinary mixlab commands (apps/reproduce/plan.h) in child processes; the sections
// and their verdicts are computed from their output folders (apps/reproduce/items.h).
#include <chrono>
#include <fstream>
#include <memory>
#include <thread>

#include <fmt/core.h>

#include "appkit/atomic_file.h"
#include "appkit/output_folder.h"
#include "appkit/run_info.h"
#include "appkit/text.h"
#include "commands.h"
#include "mixlab/reproduce/jobs.h"
#include "mixlab/reproduce/plan.h"
#include "mixlab/reproduce/report.h"
#include "mixlab/sweep/mpi.h"

namespace mixlab::apps {
namespace fs = std::filesystem;

namespace {

struct ReproduceArgs {
  double pixel_mm = 2.0;
  std::string out;
  bool resume = false, json = false, quiet = false;
  unsigned threads = 0;
  std::string steps;  // comma list of step-id prefixes; empty = every step
};

// The jobs whose id starts with one of --steps' prefixes (all without --steps); none is an error.
std::vector<reproduce::Job> selected(std::vector<reproduce::Job> jobs, const std::string& steps) {
  if (steps.empty()) return jobs;
  const auto prefixes = split_commas(steps);
  std::vector<reproduce::Job> out;
  for (auto& j : jobs)
    for (const auto& p : prefixes)
      if (!p.empty() && j.id.rfind(p, 0) == 0) {
        out.push_back(std::move(j));
        break;
      }
  if (out.empty())
    throw std::invalid_argument(
        fmt::format("--steps {}: no step id starts with these (see report.json's steps)", steps));
  return out;
}

void check(const ReproduceArgs& a, const fs::path& out) {
  if (a.pixel_mm != 2.0 && a.pixel_mm != 1.0 && a.pixel_mm != 0.5)
    throw std::invalid_argument(
        fmt::format("--pixel-mm {}: give 2 (quick), 1 (full) or 0.5", a.pixel_mm));
  if (a.resume && !fs::exists(out / "steps"))
    throw std::invalid_argument(
        fmt::format("--resume: {} holds no reproduce run (no steps/ folder)", out.string()));
  if (!a.resume && fs::exists(out / "steps"))
    throw std::invalid_argument(fmt::format(
        "--out {} already holds a reproduce run: pass --resume to continue it, or choose another "
        "folder",
        out.string()));
}

// OUT/plan.json records the pixel size of a run; a run is continued only at the same size.
void check_same_plan(const ReproduceArgs& a, const fs::path& out) {
  const fs::path file = out / "plan.json";
  if (!a.resume || !fs::exists(file)) return;
  std::ifstream in(file);
  const auto doc = nlohmann::json::parse(in, nullptr, false);
  const double pixel = doc.is_object() ? doc.value("pixel_mm", 0.0) : 0.0;
  if (pixel != a.pixel_mm)
    throw std::invalid_argument(fmt::format(
        "--resume: {} was run at --pixel-mm {}; continue it with that size", out.string(), pixel));
}

reproduce::RunnerOptions runner_options(const ReproduceArgs& a, const fs::path& out, int rank) {
  reproduce::RunnerOptions runner;
  runner.program = own_file();
  runner.steps_dir = out / "steps";
  runner.mpi = sweep::launched_under_mpi();
  runner.rank = rank;
  // Under mpirun each rank runs one step at a time unless told otherwise (one rank per core).
  const unsigned all = runner.mpi ? 1u : std::max(1u, std::thread::hardware_concurrency());
  runner.workers = a.threads > 0 ? a.threads : all;
  runner.resume = a.resume;
  if (!a.quiet)
    runner.note = [rank](const std::string& text) {
      fmt::print(stderr, "reproduce{}: {}\n", rank > 0 ? fmt::format(" (rank {})", rank) : "",
                 text);
    };
  return runner;
}

// Under mpirun: MPI is started after rank 0's checks and set-up (sweep::launched_rank), so bad
// input ends every rank before any of them waits in MPI.
std::vector<reproduce::JobOutcome> run_steps(const std::vector<reproduce::Job>& jobs,
                                             const reproduce::RunnerOptions& runner) {
  if (!runner.mpi) return reproduce::run_jobs(jobs, runner);
  int argc = 0;
  char** argv = nullptr;
  sweep::MpiSession session(argc, argv);
  return reproduce::run_jobs(jobs, runner);
}

void run_reproduce(const ReproduceArgs& a) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const bool mpi = sweep::launched_under_mpi();
  if (mpi && !sweep::mpi_built())
    throw std::invalid_argument(
        "reproduce: started by mpirun, but this mixlab was built without MPI (libopenmpi-dev)");
  if (mpi && a.out.empty())
    throw std::invalid_argument("reproduce: under mpirun give --out (every rank needs the folder)");
  const int rank = sweep::launched_rank();  // 0 without a launcher
  const fs::path out_path = a.out.empty() ? default_out_dir("reproduce") : fs::path(a.out);
  reproduce::PlanOptions plan;
  plan.pixel_mm = a.pixel_mm;
  plan.data_dir = data_dir();
  plan.inputs_dir = out_path / "inputs";
  if (rank != 0) {
    run_steps(selected(reproduce::reproduce_plan(plan), a.steps),
              runner_options(a, out_path, rank));
    return;
  }
  check(a, out_path);
  check_same_plan(a, out_path);
  const auto jobs = selected(reproduce::reproduce_plan(plan), a.steps);
  // Checked before any run; a failed run keeps its steps for --resume (appkit/output_folder.h).
  OutputFolder folder(out_path);
  folder.keep_on_failure({"steps", "inputs", "plan.json"});
  const fs::path& out = folder.path();
  write_file_atomic(out / "plan.json", to_json_text({{"pixel_mm", a.pixel_mm}}));
  reproduce::prepare_inputs(plan);
  const auto outcomes = run_steps(jobs, runner_options(a, out, rank));
  reproduce::ReportInput input{plan, jobs, outcomes, out,
                               std::chrono::duration<double>(Clock::now() - start).count()};
  const reproduce::Report report = reproduce::build_report(input);
  {
    const WritingFiles writing;
    reproduce::write_report(report, out);
  }
  if (a.json)
    fmt::print("{}", to_json_text(reproduce::report_json(report)));
  else
    fmt::print("{}report: {}\n", reproduce::summary_text(report), (out / "report.html").string());
}

}  // namespace

void add_reproduce_command(CLI::App& app) {
  auto a = std::make_shared<ReproduceArgs>();
  CLI::App* c = app.add_subcommand(
      "reproduce", "the seed's tables and figures beside mixlab's, with a verdict each");
  c->add_option("--pixel-mm", a->pixel_mm, "pixel size of the specimens: 2 (quick), 1 (full), 0.5")
      ->capture_default_str();
  c->add_option("--out", a->out, "output folder (default out/reproduce-<timestamp>)");
  c->add_flag("--resume", a->resume, "continue the run in --out (finished steps are kept)");
  c->add_option("--threads", a->threads,
                "steps run at once (0 = hardware threads; under mpirun: per rank, 0 = 1)")
      ->capture_default_str();
  c->add_option("--steps", a->steps,
                "only the steps whose id starts with one of these (comma list, e.g. "
                "cracks-,verify-); the other sections are not_run");
  c->add_flag("--json", a->json, "print report.json on stdout");
  c->add_flag("--quiet", a->quiet, "no progress on stderr");
  c->callback([a] { run_reproduce(*a); });
}

}  // namespace mixlab::apps
