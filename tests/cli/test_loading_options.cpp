// The loading option group of apps/appkit (loading_options.h): its defaults are LabOptions',
// converted to the command line's units, it maps back onto the same LabOptions bit for bit, a
// command's own default is what its help shows, and a bad value is one std::invalid_argument that
// starts with the option.
#include <catch2/catch.hpp>

#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "appkit/loading_options.h"
#include "mixlab/dem/lab/protocol.h"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using mixlab::apps::LoadingArgs;
namespace apps = mixlab::apps;
namespace lab = mixlab::dem::lab;

namespace {

// Same bits: a default that went through mm/s and back must be LabOptions' own double.
bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Parses `args` into a LoadingArgs with every option of the group.
LoadingArgs parsed(const std::vector<std::string>& args) {
  LoadingArgs a;
  CLI::App app{"test"};
  apps::add_loading_options(app, a);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  app.parse(reversed);
  return a;
}

// The message of check_loading_args on `args` ("" when accepted).
std::string refusal(const std::vector<std::string>& args) {
  try {
    apps::check_loading_args(parsed(args));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("A default LoadingArgs holds LabOptions' defaults in the command line's units",
          "[cli][loading]") {
  const lab::LabOptions o;
  const LoadingArgs a;
  CHECK(a.velocity_mm_s == o.velocity * 1e3);
  CHECK(a.fast_velocity_mm_s == o.fast_velocity * 1e3);
  CHECK(a.quiet_steps == o.quiet_steps);
  CHECK(a.stop_fraction == o.stop_fraction);
  CHECK(a.max_steps == o.max_steps);
  CHECK(a.record_every == o.record_every);
  CHECK(a.time_step_s == o.time_step);
  CHECK(a.no_density_scaling == !o.density_scaling);
  CHECK(a.damping == o.damping);
  CHECK(a.safety == o.safety);
  CHECK(a.threads == o.threads);
}

TEST_CASE("The LabOptions of a default LoadingArgs are LabOptions' defaults bit for bit",
          "[cli][loading]") {
  const lab::LabOptions o;
  const lab::LabOptions m = apps::to_lab_options(LoadingArgs{});
  CHECK(same_bits(m.velocity, o.velocity));
  CHECK(same_bits(m.fast_velocity, o.fast_velocity));
  CHECK(m.quiet_steps == o.quiet_steps);
  CHECK(same_bits(m.stop_fraction, o.stop_fraction));
  CHECK(m.max_steps == o.max_steps);
  CHECK(m.record_every == o.record_every);
  CHECK(same_bits(m.time_step, o.time_step));
  CHECK(m.density_scaling == o.density_scaling);
  CHECK(same_bits(m.damping, o.damping));
  CHECK(same_bits(m.safety, o.safety));
  CHECK(m.threads == o.threads);
}

TEST_CASE("Given loading options reach LabOptions in SI units", "[cli][loading]") {
  const lab::LabOptions m = apps::to_lab_options(parsed({"--velocity-mm-s",
                                                         "3.125",
                                                         "--fast-velocity-mm-s",
                                                         "25",
                                                         "--quiet-steps",
                                                         "500",
                                                         "--stop-fraction",
                                                         "0.5",
                                                         "--max-steps",
                                                         "1234",
                                                         "--record-every",
                                                         "10",
                                                         "--time-step-s",
                                                         "1e-7",
                                                         "--no-density-scaling",
                                                         "--damping",
                                                         "0.6",
                                                         "--safety",
                                                         "0.5",
                                                         "--threads",
                                                         "2"}));
  CHECK(m.velocity == 3.125 * 1e-3);
  CHECK(m.fast_velocity == 25 * 1e-3);
  CHECK(m.quiet_steps == 500);
  CHECK(m.stop_fraction == 0.5);
  CHECK(m.max_steps == 1234);
  CHECK(m.record_every == 10);
  CHECK(m.time_step == 1e-7);
  CHECK_FALSE(m.density_scaling);
  CHECK(m.damping == 0.6);
  CHECK(m.safety == 0.5);
  CHECK(m.threads == 2);
}

TEST_CASE("A command's own default is the one its help shows, and it offers only what it asks for",
          "[cli][loading]") {
  LoadingArgs a;
  a.velocity_mm_s = 0.78125;
  CLI::App app{"test"};
  apps::add_loading_options(app, a, apps::loading_velocity | apps::loading_max_steps);
  const std::string help = app.help();
  CHECK_THAT(help, Contains("--velocity-mm-s FLOAT=0.78125"));
  CHECK_THAT(help, Contains("--max-steps UINT=400000"));
  CHECK(help.find("--damping") == std::string::npos);
  CHECK(help.find("--threads") == std::string::npos);
  std::vector<std::string> damping{"0.6", "--damping"};  // reversed, as CLI11 takes them
  CHECK_THROWS_AS(app.parse(damping), CLI::ExtrasError);
}

TEST_CASE("Good loading values are accepted", "[cli][loading]") {
  CHECK(refusal({}).empty());
  CHECK(refusal({"--velocity-mm-s", "0.1", "--fast-velocity-mm-s", "25", "--max-steps", "1"})
            .empty());
  CHECK(refusal({"--damping", "0", "--safety", "1"}).empty());
}

TEST_CASE("A bad loading value is one line that starts with the option and its value",
          "[cli][loading]") {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--velocity-mm-s", "0"}, "--velocity-mm-s 0: "},
      {{"--velocity-mm-s", "-2"}, "--velocity-mm-s -2: "},
      {{"--velocity-mm-s", "inf"}, "--velocity-mm-s inf: "},
      {{"--max-steps", "0"}, "--max-steps 0: "},
      {{"--stop-fraction", "1"}, "--stop-fraction 1: "},
      {{"--record-every", "0"}, "--record-every 0: "},
      {{"--time-step-s", "-1"}, "--time-step-s -1: "},
      {{"--fast-velocity-mm-s", "10"}, "--fast-velocity-mm-s 10: "},
      {{"--fast-velocity-mm-s", "100", "--quiet-steps", "0"}, "--quiet-steps 0: "},
      {{"--damping", "1"}, "--damping 1: "},
      {{"--damping", "-0.1"}, "--damping -0.1: "},
      {{"--safety", "0"}, "--safety 0: "}};
  for (const auto& [args, start] : cases) {
    CAPTURE(args);
    const std::string message = refusal(args);
    CHECK_THAT(message, StartsWith(start));
    CHECK(message.find('\n') == std::string::npos);
  }
  // The reason is the library's, in its units.
  CHECK_THAT(refusal({"--velocity-mm-s", "0"}), Contains("velocity is 0 m/s, but must be"));
  CHECK_THAT(refusal({"--max-steps", "0"}), Contains("max_steps is 0, but must be >= 1"));
}
