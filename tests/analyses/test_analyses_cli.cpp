// The analysis subcommands end to end through the built program (tests/cli/cli_runner.h): a small
// blend sweep on a coarse specimen (2 mm pixels: ~2000 disks, a fraction of a second per IDT),
// its resume and thread-count invariance, the same sweep under mpirun -np 2, crack percentages,
// and bad input. The full 4 x 11 x 9 blend sweep at 1 mm is the [slow] case at the end.
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "mixlab/sweep/database.h"

namespace fs = std::filesystem;
using mixlab::test::run_mixlab;
using mixlab::test::ScratchDir;
using nlohmann::json;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// These tests check the sweep runner and the bookkeeping, which do not depend on the rate; they run
// at 50 mm/s, several times fewer steps than the default of 3.125 mm/s (docs/analyses.md "Loading
// rate"), to stay quick.
const std::string fast_rate = " --velocity-mm-s 50";

std::string pfc_2mm() {
  return "pfc=synthetic:gradation=" + mixlab::test::data_file("gradations/pfc.csv").string() +
         ",pixel_mm=2,seed=3";
}

std::string small_blend(const fs::path& out, const std::string& extra) {
  return "blend --mixture " + pfc_2mm() + " --percents 0,50,100 --repeats 2 --ratios 2.13" +
         fast_rate + " --quiet --json --out '" + out.string() + "' " + extra;
}

std::string mpirun() {
  const std::string configured = MIXLAB_MPIEXEC_PATH;
  return configured;
}

// `mixlab ARGS` (ARGS writes to x/) must be refused: exit 2, one error line naming `needle`, no
// x/run.json left behind.
void require_refused(const std::string& args, const std::string& needle, const fs::path& dir) {
  CAPTURE(args);
  const auto r = run_mixlab(args, dir);
  CHECK(r.exit_code == 2);
  CHECK(mixlab::test::line_count(r.err) == 1);
  CHECK(r.err.find(needle) != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "x" / "run.json"));
}

}  // namespace

TEST_CASE("a small blend sweep runs once per distinct blend and resumes without rerunning",
          "[cli]") {
  ScratchDir dir;
  const auto r = run_mixlab(small_blend(dir.path() / "a", "--threads 2"), dir.path());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  // 0 % and 100 % have one possible blend each; 50 % has 2 repeats: 4 runs
  CHECK(j["runs"] == 4);
  const auto rows = j["mixtures"]["pfc"];
  REQUIRE(rows.size() == 3);
  CHECK(rows[0]["reduction_pct"] == 0.0);
  CHECK(rows[1]["n"] == 2);
  // the soft aggregate is the hard one / 2.13: a blend with soft grains is not stronger
  CHECK(rows[2]["mean_kPa"].get<double>() <= rows[0]["mean_kPa"].get<double>());
  for (const char* f : {"blend_summary.csv", "blend_runs.csv", "strength_reduction_table_4_1.csv",
                        "segregation.csv", "blend_strength.svg", "blend_strength.png", "run.json",
                        "blend_pfc_50pct.svg", "sweep.db"})
    CHECK(fs::exists(dir.path() / "a" / f));

  const std::string first = read_text(dir.path() / "a" / "blend_summary.csv");
  const auto again = run_mixlab(small_blend(dir.path() / "a", "--threads 2 --resume"), dir.path());
  REQUIRE(again.exit_code == 0);
  CHECK(json::parse(again.out)["earlier_runs"] == 4);  // nothing ran again
  CHECK(read_text(dir.path() / "a" / "blend_summary.csv") == first);

  // a fresh start on a used database is refused as bad input
  const auto refused = run_mixlab(small_blend(dir.path() / "a", "--threads 2"), dir.path());
  CHECK(refused.exit_code == 2);
  CHECK(refused.err.find("--resume") != std::string::npos);
}

TEST_CASE(
    "a blend of only 0 and 100 % soft writes its tables and leaves out the empty segregation "
    "figure",
    "[cli]") {
  // The segregation measure uses the blended runs (0 < p < 100); with none, gnuplot used to fail
  // on the empty figure and the command exited 1 after its sweep had run.
  ScratchDir dir;
  const auto r =
      run_mixlab("blend --mixture " + pfc_2mm() + " --percents 0,100 --repeats 1 --ratios 2.13" +
                     fast_rate + " --quiet --json --out '" + (dir.path() / "b").string() + "'",
                 dir.path());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  CHECK(j["runs"] == 2);
  CHECK(fs::exists(dir.path() / "b" / "segregation.csv"));
  CHECK_FALSE(fs::exists(dir.path() / "b" / "segregation.svg"));
  for (const auto& f : j["files"]) CHECK(fs::exists(dir.path() / "b" / f.get<std::string>()));
}

TEST_CASE("the blend sweep gives the same table on 1 and 2 threads", "[cli][long]") {
  ScratchDir dir;
  const auto one = run_mixlab(small_blend(dir.path() / "one", "--threads 1"), dir.path());
  const auto two = run_mixlab(small_blend(dir.path() / "two", "--threads 2"), dir.path());
  REQUIRE(one.exit_code == 0);
  REQUIRE(two.exit_code == 0);
  CHECK(read_text(dir.path() / "one" / "blend_runs.csv") ==
        read_text(dir.path() / "two" / "blend_runs.csv"));
  CHECK(mixlab::sweep::read_runs(dir.path() / "one" / "sweep.db") ==
        mixlab::sweep::read_runs(dir.path() / "two" / "sweep.db"));
}

TEST_CASE("the blend sweep under mpirun -np 2 gives the thread pool's table", "[cli][mpi]") {
  const std::string mpi = mpirun();
  if (mpi.empty()) {
    WARN("built without MPI or mpirun not found; skipped");
    return;
  }
  ScratchDir dir;
  const auto threads = run_mixlab(small_blend(dir.path() / "t", "--threads 2"), dir.path());
  REQUIRE(threads.exit_code == 0);
  const std::string cmd = "cd '" + dir.path().string() + "' && '" + mpi +
                          "' --allow-run-as-root --oversubscribe -np 2 '" + MIXLAB_EXE + "' " +
                          small_blend(dir.path() / "m", "") + " > mpi.out 2> mpi.err";
  const int rc = std::system(cmd.c_str());
  INFO(read_text(dir.path() / "mpi.err"));
  REQUIRE(rc == 0);
  CHECK(mixlab::sweep::read_runs(dir.path() / "t" / "sweep.db") ==
        mixlab::sweep::read_runs(dir.path() / "m" / "sweep.db"));
  CHECK(read_text(dir.path() / "t" / "blend_summary.csv") ==
        read_text(dir.path() / "m" / "blend_summary.csv"));
}

TEST_CASE("forces strengthens the bonds further when a weak mixture breaks before the equal load",
          "[cli][long]") {
  // The PFC with its design voids at 2 mm (seed 7) and the calibrated preset peaks at 377 N; its
  // x10 model breaks before Case III (2 kN), so that stage must be run on x100 bonds (measured:
  // docs/analyses.md, the 2 mm table).
  ScratchDir dir;
  const std::string pfc =
      "pfc=synthetic:gradation=" + mixlab::test::data_file("gradations/pfc.csv").string() +
      ",pixel_mm=2,seed=7,area_fraction=0.575,void_fraction=0.2";
  const std::string preset =
      mixlab::test::data_file("materials/presets/mixture-hard_limestone-Superpave-C.toml").string();
  const auto r =
      run_mixlab("forces --mixture " + pfc + " --materials '" + preset + "'" + fast_rate +
                     " --quiet --json --out '" + (dir.path() / "f").string() + "'",
                 dir.path());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  const json& m = j["mixtures"].at(0);
  REQUIRE(m.contains("case_III_2kN"));
  CHECK(m["case_III_2kN"]["strength_scale"] == 100.0);
  CHECK(m["case_III_2kN"]["load_N"].get<double>() >= 2000.0);
  CHECK(m["case_I_peak"]["strength_scale"] == 10.0);
  CHECK(m["case_II_half_peak"]["strength_scale"] == 10.0);
  CHECK(j["finding"]["hard_limestone"]["without_case_III"].empty());
  CHECK(j["finding"]["hard_limestone"]["highest_max_internal_force_case_III"] == "pfc");
  CHECK(r.err.find("again with x100 bonds") == std::string::npos);  // --quiet: no progress notes
}

TEST_CASE("cracks reports shares that add to 100 % and the engine's broken-bond count", "[cli]") {
  ScratchDir dir;
  const auto r = run_mixlab("cracks --mixture " + pfc_2mm() + fast_rate +
                                " --quiet --json --out '" + (dir.path() / "c").string() + "'",
                            dir.path());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json m = json::parse(r.out)["mixtures"][0];
  const json end = m["stages"]["end"];
  REQUIRE(end["total"].get<int>() > 0);
  CHECK(end["percent"]["AA"].get<double>() + end["percent"]["MM"].get<double>() +
            end["percent"]["AM"].get<double>() ==
        Approx(100.0).epsilon(1e-12));
  for (const char* t : {"AA", "MM", "AM"}) CHECK(end["broken"][t] == m["engine_broken_at_end"][t]);
  CHECK(m["energy_to_peak_kJ_per_m3"].get<double>() > 0.0);
  CHECK(m["ranks"]["strength"] == 1);  // the only mixture
  CHECK(fs::exists(dir.path() / "c" / "cracks_pfc.svg"));
  CHECK(fs::exists(dir.path() / "c" / "crack_rankings.csv"));
  // A --mixture without --materials takes the hard-limestone Superpave-C preset of the default
  // --convention (shares) at the default --pixel-mm 2 (docs/analyses.md, common options).
  const json run = json::parse(read_text(dir.path() / "c" / "run.json"));
  CHECK(run["config"]["mixtures"][0]["materials"].get<std::string>().ends_with(
      "/mixture-hard_limestone-Superpave-C-shares.toml"));
}

TEST_CASE("variability draws per repeat and sets the model against the lab mean of table 3.3",
          "[cli]") {
  ScratchDir dir;
  const auto r = run_mixlab("variability --mixture " + pfc_2mm() + fast_rate +
                                " --repeats 2 --threads 2 --quiet --json --out '" +
                                (dir.path() / "v").string() + "'",
                            dir.path());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json m = json::parse(r.out)["mixtures"][0];
  CHECK(m["n"] == 2);
  CHECK(m["lab_mean_kPa"] == 455.0);  // seed table 3.3, hard limestone PFC
  CHECK(m["lab_sd_kPa"].is_null());   // not tabulated in the seed (figure 3.10 only)
  CHECK(fs::exists(dir.path() / "v" / "variability_summary.csv"));
}

TEST_CASE("bad analysis options are refused with one line and exit code 2", "[cli]") {
  ScratchDir dir;
  struct Case {
    std::string args, needle;
  };
  for (const Case& c :
       {Case{"blend --percents 0,120 --out x", "--percents"},
        Case{"blend --repeats 0 --out x", "--repeats"},
        Case{"forces --aggregate nocolon --out x", "--aggregate"},
        Case{"variability --distribution normal:mu=1 --out x", "--distribution"},
        Case{"cracks --mixture =x --out x", "--mixture"},
        Case{"cracks --pixel-mm -1 --out x", "--pixel-mm"},
        Case{"cracks --aggregates basalt --out x", "basalt"},
        Case{"cracks --convention rock --out x", "--convention"},
        Case{"cracks --pixel-mm 3 --out x", "no default mixture has a shares preset"},
        Case{"blend --seed-table 4.3 --out x", "--seed-table"},
        Case{"blend --ratios 2 --soft-materials aggregate-soft_limestone-shares "
             "--out x",
             "--ratios"},
        Case{"blend --ratios 0 --out x", "--ratios"},
        Case{"blend --ratios 2,2 --out x", "given twice"},
        Case{"blend --chart-ratios 0 --out x", "--chart-ratios"},
        Case{"blend --seed-table 4.2 --chart-ratios 2 --out x", "--seed-table 4.2"},
        Case{"cracks --mixture " + pfc_2mm() + " --convention rock --out x", "--convention"}}) {
    require_refused(c.args, c.needle, dir.path());
  }
}

TEST_CASE(
    "the default mixtures are the aggregate's table 3.3 rows with a preset calibrated at the pixel "
    "size, each on its own preset",
    "[cli]") {
  // Seed table 3.3 has hard limestone in CMHB-C, Superpave-C and PFC; data/materials/presets has
  // the shares-convention CMHB-C and Superpave-C at 2 mm and no PFC (docs/mixture-model.md). 200
  // steps at 50 mm/s check the set-up only.
  ScratchDir dir;
  const auto r = run_mixlab(
      "cracks --max-steps 200 --velocity-mm-s 50 --out '" + (dir.path() / "c").string() + "'",
      dir.path());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("note: left out hard_limestone PFC: no preset hard_limestone-PFC-shares "
                   "calibrated at 2 mm") != std::string::npos);
  const json run = json::parse(read_text(dir.path() / "c" / "run.json"));
  const json& m = run["config"]["mixtures"];
  REQUIRE(m.size() == 2);
  CHECK(m[0]["label"] == "cmhb-c");
  CHECK(
      m[0]["materials"].get<std::string>().ends_with("/mixture-hard_limestone-CMHB-C-shares.toml"));
  CHECK(m[1]["label"] == "superpave-c");
  CHECK(m[1]["materials"].get<std::string>().ends_with(
      "/mixture-hard_limestone-Superpave-C-shares.toml"));
  // The design volumetrics of data/gradations/volumetrics.csv, stone contacts included.
  CHECK(m[1]["specimen"].get<std::string>().ends_with(
      ",pixel_mm=2,seed=1,area_fraction=0.45,void_fraction=0.04,touch=0.5"));
  // The cores convention names its presets without a tag.
  const auto cores =
      run_mixlab("cracks --convention cores --max-steps 200 --velocity-mm-s 50 --out '" +
                     (dir.path() / "k").string() + "'",
                 dir.path());
  REQUIRE(cores.exit_code == 0);
  const json kr = json::parse(read_text(dir.path() / "k" / "run.json"));
  CHECK(kr["config"]["mixtures"][1]["materials"].get<std::string>().ends_with(
      "/mixture-hard_limestone-Superpave-C.toml"));
}

TEST_CASE("variability draws each aggregate's AA bonds with its single-particle CoV by default",
          "[cli]") {
  // Seed table 5.4: hard limestone sd 76 N over mean 171 N; sandstone 68 / 145. 100 steps per
  // run check the set-up only.
  ScratchDir dir;
  const auto r = run_mixlab(
      "variability --aggregates hard_limestone,sandstone --repeats 1 --max-steps 100 "
      "--velocity-mm-s 50 --quiet --json --out '" +
          (dir.path() / "v").string() + "'",
      dir.path());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  CHECK(j["multiplier"]["hard_limestone-superpave-c"]["parameters"]["sd"].get<double>() ==
        Approx(76.0 / 171.0).epsilon(1e-15));
  CHECK(j["multiplier"]["sandstone-type-d"]["parameters"]["sd"].get<double>() ==
        Approx(68.0 / 145.0).epsilon(1e-15));
  // Each default mixture is set beside its own table 3.3 strength.
  for (const auto& m : j["mixtures"])
    if (m["mixture"] == "sandstone-type-d") CHECK(m["lab_mean_kPa"] == 1427.0);
}

TEST_CASE(
    "a volumetrics table that is incomplete, out of range or combined with --mixture is refused",
    "[cli]") {
  ScratchDir dir;
  const fs::path missing = dir.path() / "missing.csv";
  const fs::path range = dir.path() / "range.csv";
  {
    std::ofstream(missing) << "mixture,air_voids_percent,aggregate_area_fraction\n"
                              "superpave-c,4,0.45\ncmhb-c,4,0.6\ntype-d,4,0.47\n";
    std::ofstream(range) << "mixture,air_voids_percent,aggregate_area_fraction\n"
                            "superpave-c,4,0.45\ncmhb-c,4,0.6\npfc,60,0.57\ntype-d,4,0.47\n";
  }
  struct Case {
    std::string args, needle;
  };
  for (const Case& c :
       {Case{"cracks --volumetrics '" + missing.string() + "' --out x", "no row for mixture 'pfc'"},
        Case{"cracks --volumetrics '" + range.string() + "' --out x", "air_voids_percent 60"},
        Case{"cracks --volumetrics none --mixture " + pfc_2mm() + " --out x", "--volumetrics"}}) {
    require_refused(c.args, c.needle, dir.path());
  }
}

namespace {

// The full blending sweep: the four shipped gradations at 1 mm pixels, 11 soft percentages,
// 9 repeats (0 % and 100 % run once: 4 x (9 x 9 + 2) = 332 distinct runs). At 50 mm/s, like the
// other runner tests: the identity of the three tables does not depend on the rate, and the
// default 3.125 mm/s would make this case take about 4 x as long.
std::vector<std::string> full_blend_args(const fs::path& out, const std::string& extra) {
  std::vector<std::string> a{"blend",
                             "--pixel-mm",
                             "1",
                             "--velocity-mm-s",
                             "50",
                             "--materials",
                             "hard_limestone-Superpave-C",
                             "--ratios",
                             "2.13",
                             "--percents",
                             "0:100:10",
                             "--repeats",
                             "9",
                             "--quiet",
                             "--json",
                             "--out",
                             out.string()};
  std::istringstream words(extra);
  for (std::string w; words >> w;) a.push_back(w);
  return a;
}

std::string joined(const std::vector<std::string>& args) {
  std::string s;
  for (const auto& a : args) s += " '" + a + "'";
  return s;
}

}  // namespace

TEST_CASE(
    "the full 4 x 11 x 9 blend sweep gives one table on threads, after a kill and resume, and "
    "under mpirun",
    "[cli][slow]") {
  ScratchDir dir;
  const auto t0 = std::chrono::steady_clock::now();
  const auto full = run_mixlab(joined(full_blend_args(dir.path() / "full", "")), dir.path());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(full.err);
  REQUIRE(full.exit_code == 0);
  WARN("full blend sweep on the thread pool: " << seconds << " s");
  const auto reference = mixlab::sweep::read_runs(dir.path() / "full" / "sweep.db");
  CHECK(reference.size() == 332);

  // Killed (SIGKILL) once about half the runs are committed, then resumed.
  const fs::path killed = dir.path() / "killed";
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    auto args = full_blend_args(killed, "");
    std::vector<char*> argv{const_cast<char*>(MIXLAB_EXE)};
    for (auto& s : args) argv.push_back(s.data());
    argv.push_back(nullptr);
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1), ::dup2(devnull, 2);
    ::execv(MIXLAB_EXE, argv.data());
    ::_exit(127);
  }
  std::size_t committed = 0;
  while (committed < reference.size() / 2) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (fs::exists(killed / "sweep.db")) {
      try {
        committed = mixlab::sweep::count_rows(killed / "sweep.db").runs;
      } catch (const std::exception&) {
      }
    }
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const auto before = mixlab::sweep::count_rows(killed / "sweep.db").runs;
  CHECK(before < reference.size());
  const auto resumed = run_mixlab(joined(full_blend_args(killed, "--resume")), dir.path());
  REQUIRE(resumed.exit_code == 0);
  CHECK(json::parse(resumed.out)["earlier_runs"].get<std::size_t>() == before);
  CHECK(mixlab::sweep::read_runs(killed / "sweep.db") == reference);
  CHECK(read_text(killed / "blend_summary.csv") ==
        read_text(dir.path() / "full" / "blend_summary.csv"));

  const std::string mpi = mpirun();
  if (mpi.empty()) {
    WARN("built without MPI or mpirun not found; the MPI part is skipped");
    return;
  }
  const std::string cmd = "cd '" + dir.path().string() + "' && '" + mpi +
                          "' --allow-run-as-root --oversubscribe -np 2 '" + MIXLAB_EXE + "'" +
                          joined(full_blend_args(dir.path() / "mpi", "")) + " > mpi.out 2> mpi.err";
  REQUIRE(std::system(cmd.c_str()) == 0);
  CHECK(mixlab::sweep::read_runs(dir.path() / "mpi" / "sweep.db") == reference);
  CHECK(read_text(dir.path() / "mpi" / "blend_summary.csv") ==
        read_text(dir.path() / "full" / "blend_summary.csv"));
}
