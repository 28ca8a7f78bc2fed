// End-to-end checks of `mixlab forcefit` and `mixlab crush` through the built binary
// (tests/cli/cli_runner.h, MIXLAB_EXE from $<TARGET_FILE:mixlab>): exit codes and one-line
// errors for bad input. Every run gets its own scratch folder, so cases can run in parallel.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.h"

namespace {

struct Run {
  int code;
  std::string out, err;
};

Run run(const std::string& args) {
  const mixlab::test::ScratchDir scratch;
  const auto r = mixlab::test::run_mixlab(args, scratch.path());
  return {r.exit_code, r.out, r.err};
}

std::string lines(const std::string& s) {
  return std::to_string(std::count(s.begin(), s.end(), '\n'));
}

const std::string kCrush =
    "crush --force-pdf a=2.03,b=64,c=24,d=49 --strength normal:mean=149,sd=60 ";

}  // namespace

TEST_CASE("crush --json prints its documented schema and exits 0", "[cli]") {
  const Run r = run(kCrush + "--strength-range 0,349 --fbar 20,40 --json");
  REQUIRE(r.code == 0);
  for (const char* key : {"\"force_pdf\"", "\"area\"", "\"normalized\"", "\"strength\"", "\"mass\"",
                          "\"renormalized\"", "\"curve\"", "\"error_estimate\"",
                          "\"limit_probability\"", "\"breakage_limits\""})
    CHECK(r.out.find(key) != std::string::npos);
  // P(20) from tests/reference/prob/crush_mpmath.txt (0.0011029509087821354661), printed in
  // full precision by nlohmann::json.
  CHECK(r.out.find("0.00110295090878") != std::string::npos);
}

TEST_CASE("crush rejects bad input with one error line and exit code 2", "[cli]") {
  const std::string bad = GENERATE(
      std::string("crush --force-pdf a=2.03,b=-1,c=24,d=49 --strength normal:mean=149,sd=60"),
      std::string("crush --force-pdf a=2.03,b=64,c=0,d=49 --strength normal:mean=149,sd=60"),
      std::string("crush --force-pdf a=2.03,b=64,c=24 --strength normal:mean=149,sd=60"),
      kCrush + "--fbar 0,20", kCrush + "--fbar -5", kCrush + "--strength-range 349,0",
      std::string("crush --force-pdf a=2.03,b=64,c=24,d=49 --strength normul:mean=149,sd=60"));
  CAPTURE(bad);
  const Run r = run(bad);
  CHECK(r.code == 2);
  CHECK(lines(r.err) == "1");
  CHECK(r.out.empty());
}

TEST_CASE("forcefit rejects an empty or non-numeric force file with exit code 2", "[cli]") {
  const mixlab::test::ScratchDir files;
  const auto dir = files.path();
  { std::ofstream(dir / "empty.csv") << "force\n"; }
  { std::ofstream(dir / "text.csv") << "force\n1.0\nabc\n"; }
  for (const char* f : {"empty.csv", "text.csv"}) {
    CAPTURE(f);
    const Run r = run("forcefit " + (dir / f).string() + " --column force");
    CHECK(r.code == 2);
    CHECK(lines(r.err) == "1");
  }
}

TEST_CASE("forcefit fits the synthetic forces and reports area and mean", "[cli]") {
  const Run r = run(std::string("forcefit ") + MIXLAB_SOURCE_DIR +
                    "/tests/reference/prob/synthetic_forces.csv --column f --method mle --json");
  REQUIRE(r.code == 0);
  CHECK(r.out.find("\"area\"") != std::string::npos);
  CHECK(r.out.find("\"std_errors\"") != std::string::npos);
  CHECK(r.out.find("\"converged\": true") != std::string::npos);
}

TEST_CASE("forcefit --fit-quantile bins the NLS histogram up to that quantile of the forces",
          "[cli]") {
  const std::string file =
      std::string(MIXLAB_SOURCE_DIR) + "/tests/reference/prob/synthetic_forces.csv";
  const Run full = run("forcefit " + file + " --column f --bins 20 --json");
  const Run body = run("forcefit " + file + " --column f --bins 20 --fit-quantile 0.9 --json");
  REQUIRE(full.code == 0);
  REQUIRE(body.code == 0);
  CHECK(body.out.find("\"fit_quantile\": 0.9") != std::string::npos);
  // Same bin count over [0, q90] instead of [0, max]: the bins must be narrower (the 90 %
  // quantile of a sample with a tail is below its maximum). The widths come from the JSON.
  const auto width = [](const std::string& out) {
    const auto at = out.find("\"bin_width\": ");
    REQUIRE(at != std::string::npos);
    return std::stod(out.substr(at + 13));
  };
  CHECK(width(body.out) < 0.95 * width(full.out));
}

TEST_CASE("forcefit refuses a --fit-quantile outside [0.5, 1] with exit code 2", "[cli]") {
  const Run r = run(std::string("forcefit ") + MIXLAB_SOURCE_DIR +
                    "/tests/reference/prob/synthetic_forces.csv --column f --fit-quantile 1.5");
  CHECK(r.code == 2);
  CHECK(lines(r.err) == "1");
  CHECK(r.err.find("--fit-quantile") != std::string::npos);
}
