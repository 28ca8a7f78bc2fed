// The verification end to end on a coarse specimen (2 mm pixels on the 100 mm IDT, ~2,000 disks,
// ~15 s: the plumbing is under test here, not the physics), the report rebuild, and the CLI's
// exit codes for bad configs. (2.5 mm and 1.5 mm pixels currently stop with the engine's
// energy-growth check in the first steps; reported to the dem/lab owners.)
#include <catch2/catch.hpp>

#include "cli_runner.h"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "mixlab/workflows/config.h"
#include "mixlab/workflows/report.h"
#include "mixlab/workflows/run.h"

namespace fs = std::filesystem;
using namespace mixlab::workflows;

namespace {
const fs::path kData = fs::path(MIXLAB_SOURCE_DIR) / "data";
const std::string kCoarse = R"([specimen]
gradation = "gradations/superpave-c.csv"
pixel_mm = 2.0
seed = 7
[materials]
file = "materials/presets/mixture-hard_limestone.toml"
[strength]
mean_N = 149.0
sd_N = 60.0
min_N = 0.0
max_N = 349.0
)";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mixlab-workflows-" + name);
  fs::remove_all(d);
  return d;
}

struct Run {
  int code;
  std::string out, err;
};
// Each run captures its output in its own scratch folder (cases run in parallel under ctest).
Run run(const std::string& args) {
  const mixlab::test::ScratchDir scratch;
  const auto r = mixlab::test::run_mixlab(args, scratch.path());
  return {r.exit_code, r.out, r.err};
}
}  // namespace

TEST_CASE("the verification runs end to end and report.json has every section",
          "[workflows][dem][long]") {
  const fs::path dir = fresh_dir("pipeline");
  const VerifyConfig config = parse_verify_config(kCoarse, "coarse", kData);
  const fs::path html = verify_to_folder(config, dir, {});
  REQUIRE(fs::exists(html));
  const auto doc = nlohmann::json::parse(slurp(dir / "report.json"));
  for (const char* key :
       {"inputs", "specimen", "materials", "unbreakable_run", "force_fit", "strength",
        "breakable_run", "analytic", "comparison", "breakage_limits", "provenance"})
    CHECK(doc.contains(key));
  // Three stages of the unbreakable run (Case I, II, III) and a broken-bond curve that rises.
  CHECK(doc["unbreakable_run"]["stages"].size() == 3);
  CHECK(doc["breakable_run"]["final_broken_fraction"].get<double>() > 0.0);
  CHECK(doc["comparison"].contains("empirical"));
  // The seed's NLS fit of g converges on this DEM's forces: before the histogram was limited to
  // the 0.99 quantile and a >= 0 treated as an active bound, it failed on exactly this specimen
  // (demo seeds). Measured R^2 0.9985; the bound is the seed's lowest Table 5.2 R^2 (0.934).
  const auto& nls = doc["force_fit"]["nls"];
  REQUIRE_FALSE(nls.contains("failed"));
  CHECK(nls["converged"].get<bool>());
  CHECK(nls["r_squared"].get<double>() > 0.934);
  CHECK(doc["comparison"].contains("as_given"));
  CHECK(doc["comparison"]["as_given"].contains("low_force_largest_difference_signed"));
  for (const char* fig : {"force_displacement", "force_histogram", "strength", "probability"}) {
    CHECK(fs::exists(dir / "figures" / (std::string(fig) + ".svg")));
    CHECK(fs::exists(dir / "figures" / (std::string(fig) + ".png")));
  }
  // Self-contained: no external resource in the page (SVG namespaces are names, not fetches).
  const std::string page = slurp(html);
  CHECK(page.find("src=\"http") == std::string::npos);
  CHECK(page.find("<link") == std::string::npos);
  CHECK(page.find("<script src") == std::string::npos);
  CHECK(page.find("src=\"data:image/png;base64,") != std::string::npos);

  SECTION("mixlab report rebuilds the same report.html from the saved results") {
    const std::string before = slurp(html);
    fs::remove(html);
    const Run r = run("report " + dir.string());
    CHECK(r.code == 0);
    CHECK(slurp(html) == before);
  }
}

TEST_CASE("a bad verify config gives one error line and exit code 2", "[workflows][cli]") {
  const fs::path dir = fresh_dir("badconfig");
  fs::create_directories(dir);
  const std::string bad[] = {
      "[specimen]\npixel = 2.0\n",                                          // missing unit
      "[specimen]\ngradation = \"nosuch.csv\"\n[materials]\n[strength]\n",  // bad path
      "[specimen]\ngradation = \"a.csv\"\ncolour = 3\n",                    // unknown key
  };
  for (const auto& text : bad) {
    CAPTURE(text);
    std::ofstream(dir / "c.toml") << text;
    const Run r =
        run("verify --config " + (dir / "c.toml").string() + " --out " + (dir / "out").string());
    CHECK(r.code == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.find("c.toml") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "out" / "report.json"));
  }
}

TEST_CASE("mixlab report on a folder without report.json exits with code 2", "[workflows][cli]") {
  const fs::path dir = fresh_dir("empty");
  fs::create_directories(dir);
  const Run r = run("report " + dir.string());
  CHECK(r.code == 2);
  CHECK(r.err.find("report.json") != std::string::npos);
}
