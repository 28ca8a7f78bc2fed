// mixlab bench fit: time to fit every family with goodness of fit (no bootstrap), in process for
// n = 112 (the seed's particles per aggregate source) and n = 100,000, and for the whole `mixlab
// fit` process on a 112-value file (goal: under 50 ms). Prints figures; asserts nothing.
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include <fmt/core.h>

#include "appkit/atomic_file.h"
#include "appkit/csv_text.h"
#include "appkit/run_info.h"
#include "commands.h"
#include "mixlab/stats/fit_report.h"

namespace mixlab::apps {
namespace {

struct BenchFitOptions {
  int repeats = 5;
  std::uint64_t seed = 1;
  bool json = false;
};

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Positive data so that every family applies: Weibull(shape 2.5, scale 160 N), the size of the
// seed's particle strengths (Table 5.4 means 130-413 N).
std::vector<double> sample(std::size_t n, std::uint64_t seed) {
  stats::Engine engine(seed);
  return stats::Distribution(stats::Family::weibull, {2.5, 160.0}).sample(engine, n);
}

nlohmann::json time_in_process(std::size_t n, int repeats, std::uint64_t seed) {
  const auto data = sample(n, seed);
  double best = 1e300;
  std::size_t fitted = 0;
  std::size_t skipped = 0;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    const auto report = stats::fit_report(data);
    best = std::min(best, seconds_since(t0));
    fitted = report.fits.size();
    skipped = report.skipped.size();
  }
  return {{"n", n},
          {"families_fitted", fitted},
          {"families_skipped", skipped},
          {"best_of", repeats},
          {"wall_s", best}};
}

nlohmann::json time_process(int repeats, std::uint64_t seed) {
  const auto data = sample(112, seed);
  CsvWriter table({"strength_N"});
  for (double v : data) table.cells(csv_number(v, 17));
  const std::string csv = table.text();
  const auto dir =
      std::filesystem::temp_directory_path() / fmt::format("mixlab-bench-fit-{}", ::getpid());
  const auto file = dir / "strength.csv";
  write_file_atomic(file, csv);
  char exe[4096];
  const ssize_t len = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (len <= 0) throw std::runtime_error("cannot find the mixlab executable (/proc/self/exe)");
  exe[len] = '\0';
  const std::string command =
      fmt::format("'{}' fit '{}' --column strength_N --json > /dev/null", exe, file.string());
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = Clock::now();
    const int status = std::system(command.c_str());
    const double t = seconds_since(t0);
    if (status != 0) throw std::runtime_error("bench fit: '" + command + "' failed");
    best = std::min(best, t);
  }
  std::filesystem::remove_all(dir);
  return {{"n", 112}, {"best_of", repeats}, {"wall_s", best}, {"goal_s", 0.05}};
}

void run_bench_fit(const BenchFitOptions& o) {
  nlohmann::json result = {
      {"benchmark", "fit: all families, MLE + chi-square (equiprobable) + KS/CvM/AD, no bootstrap"},
      {"in_process",
       {time_in_process(112, o.repeats, o.seed),
        time_in_process(100000, std::max(1, o.repeats / 2), o.seed)}},
      {"whole_process", time_process(o.repeats, o.seed)}};
  if (o.json) {
    fmt::print("{}", to_json_text(result));
    return;
  }
  fmt::print("{}\n", result["benchmark"].get<std::string>());
  for (const auto& r : result["in_process"])
    fmt::print(
        "  in process, n = {:>6}: {:>9.3f} ms  ({} families fitted, {} skipped; best of {})\n",
        r["n"].get<std::size_t>(), 1e3 * r["wall_s"].get<double>(),
        r["families_fitted"].get<std::size_t>(), r["families_skipped"].get<std::size_t>(),
        r["best_of"].get<int>());
  const auto& p = result["whole_process"];
  fmt::print("  whole `mixlab fit --json` process, n = 112: {:.3f} ms (goal < 50 ms; best of {})\n",
             1e3 * p["wall_s"].get<double>(), p["best_of"].get<int>());
}

}  // namespace

void add_bench_fit_command(CLI::App& bench) {
  auto o = std::make_shared<BenchFitOptions>();
  CLI::App* cmd = bench.add_subcommand("fit", "time distribution fitting with goodness of fit");
  cmd->add_option("--repeats", o->repeats, "repetitions; the best time is reported (default 5)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--seed", o->seed, "seed of the synthetic sample");
  cmd->add_flag("--json", o->json, "print one JSON document");
  cmd->callback([o]() { run_bench_fit(*o); });
}

}  // namespace mixlab::apps
