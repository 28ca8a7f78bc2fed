// The calibration searches (calibration.h): first on closed-form responses, where the answer is
// known exactly, then on small DEM cores (2 mm pixels: 625-disk UCS, 489-disk Brazilian), then the
// CLI's exit codes; last the crack-shares grid (crack_shares.h, `calibrate shares`).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "mixlab/dem/lab/calibration.h"
#include "mixlab/dem/lab/crack_shares.h"
#include "mixlab/dem/lab/specimen_model.h"

namespace lab = mixlab::dem::lab;
namespace sp = mixlab::dem::specimen;
using mixlab::dem::ContactType;
using mixlab::dem::Phase;

namespace {

// Hard limestone, seed table 3.2 (data/seed-tables/table_3_2_aggregate_lab.csv).
const lab::AggregateTargets hard_limestone{71209e6, 71892e3, 9735e3};

lab::AggregateCalibrationOptions cheap_options() {
  lab::AggregateCalibrationOptions o;
  o.pixel_m = 2e-3;
  o.vacancy_fraction = 0.05;
  o.ucs.velocity = 30.5e-3;
  o.brazilian.velocity = 51e-3;
  return o;
}

}  // namespace

TEST_CASE("search_scale on a proportional response converges at the second evaluation", "[dem]") {
  // y = 3.7 p: the first secant assumes y proportional to p, so it lands on p = y*/3.7 exactly.
  const auto r = lab::search_scale(
      [](double p) {
        return lab::Response{3.7 * p, true};
      },
      10.0, 1.0);
  REQUIRE(r.status == lab::SearchStatus::converged);
  CHECK(r.steps.size() == 2);
  CHECK(r.parameter == Approx(10.0 / 3.7).epsilon(1e-12));  // rounding only
}

TEST_CASE("search_scale meets its tolerance on a curved monotone response", "[dem]") {
  // y = p^0.4 + 0.3 p: no power law, so the unit-slope start is off and the secants must work.
  const auto f = [](double p) { return lab::Response{std::pow(p, 0.4) + 0.3 * p, true}; };
  lab::ScaleSearchOptions o;
  o.tolerance = 1e-3;
  const auto r = lab::search_scale(f, 50.0, 1.0, o);
  REQUIRE(r.status == lab::SearchStatus::converged);
  CHECK(std::abs(r.response / 50.0 - 1.0) <= 1e-3);
  CHECK(r.steps.size() <= 8);
}

TEST_CASE("search_scale reports a target beyond a saturating response as unreachable", "[dem]") {
  // y = 2 p / (1 + p) < 2 for every p: a target of 3 cannot be met within p <= 1e3.
  lab::ScaleSearchOptions o;
  o.parameter_max = 1e3;
  o.max_iterations = 20;
  const auto r = lab::search_scale(
      [](double p) {
        return lab::Response{2.0 * p / (1.0 + p), true};
      },
      3.0, 1.0, o);
  CHECK(r.status == lab::SearchStatus::unreachable);
  CHECK(r.reason.find("out of reach") != std::string::npos);
  CHECK(r.response < 2.0);  // the best achieved is reported, not the target
}

TEST_CASE("search_scale stops with no_failure when the test gives no response", "[dem]") {
  const auto r = lab::search_scale([](double) { return lab::Response{0.0, false}; }, 1.0, 1.0);
  CHECK(r.status == lab::SearchStatus::no_failure);
}

TEST_CASE("search_scale refuses a target that is not positive", "[dem]") {
  const auto f = [](double p) { return lab::Response{p, true}; };
  CHECK_THROWS_AS(lab::search_scale(f, 0.0, 1.0), lab::CalibrationInputError);
  CHECK_THROWS_WITH(lab::search_scale(f, -2.0, 1.0), Catch::Contains("target is -2"));
}

TEST_CASE("search_strengths finds level and shear/normal ratio of a closed-form model", "[dem]") {
  // UCS = 30 n rho^0.5, tensile = 4 n (units of stress per N of bond strength): both linear in
  // the level n, the ratio 7.5 rho^0.5 grows with rho. Targets UCS 60, tensile 6 give
  // rho = (10 / 7.5)^2 = 1.778 and n = 1.5 exactly.
  const auto model = [](double n, double s) {
    return lab::StrengthResponse{30.0 * n * std::sqrt(s / n), 4.0 * n, true, true};
  };
  lab::StrengthSearchOptions o;
  o.tolerance = 0.005;
  const auto r = lab::search_strengths(model, {60.0, 6.0}, 1.0, o);
  REQUIRE(r.status == lab::SearchStatus::converged);
  CHECK(std::abs(r.best.compressive_error) <= 0.005);
  CHECK(std::abs(r.best.tensile_error) <= 0.005);
  // Tolerance 0.5 % on each strength bounds n to ~0.5 % and rho to ~2 % (UCS ~ rho^0.5).
  CHECK(r.best.bond_normal == Approx(1.5).epsilon(0.01));
  CHECK(r.best.bond_shear / r.best.bond_normal == Approx(16.0 / 9.0).epsilon(0.03));
}

TEST_CASE("search_strengths reports a strength ratio outside its ratio range as unreachable",
          "[dem]") {
  // Same model: rho <= 16 gives UCS/tensile <= 7.5 * 4 = 30; a ratio of 50 is out of reach.
  const auto model = [](double n, double s) {
    return lab::StrengthResponse{30.0 * n * std::sqrt(s / n), 4.0 * n, true, true};
  };
  const auto r = lab::search_strengths(model, {50.0, 1.0}, 1.0);
  CHECK(r.status == lab::SearchStatus::unreachable);
  CHECK(r.reason.find("out of reach") != std::string::npos);
}

TEST_CASE(
    "search_strengths does not call a ratio unreachable that it has met on both sides at one s/n",
    "[dem]") {
  // A replay of a real noisy search: the first nine strength evaluations of `mixlab calibrate
  // aggregate --lab-row soft_limestone --pixel-mm 1 --materials SOFT-G3.toml
  // --strength-seeds 6`, SOFT-G3.toml being the soft limestone best point with 3 mm unbreakable
  // mineral grains (its calibration.json, values as written there). Evaluations 6-9 are at
  // s/n 11.376 with UCS/tensile 10.13, 10.38, 10.11, 9.27 around the target 48.056 / 4.702 =
  // 10.22, evaluation 5 at s/n 16 gave 11.90. Before the fix of 5c63054, evaluation 9 ended the
  // search as `unreachable` (the sign change at one s/n was skipped). Now the search must go on to
  // an s/n between 11.376 and 16; the replay then answers with the targets themselves.
  // The replay answers at the logged s/n with the logged strengths scaled by n / n_logged
  // (strengths proportional to the level at one s/n, the search's own model): the level of
  // evaluations 8-9 is now the mean over the evaluations at 11.376, not the logged one.
  struct Logged {
    double n, s, ucs, tensile;
  };
  const std::vector<Logged> log{
      {235.10000000000002, 470.20000000000005, 21713467.813171998, 3270923.9025820014},
      {419.3415886143659, 1291.2316928774496, 42145212.365971684, 5878967.232828612},
      {400.45932861167205, 2466.1793194442143, 62592729.421685345, 6939622.447682131},
      {288.8309111447471, 2593.7274696045542, 58212144.36148647, 6327980.317595288},
      {226.21397618918672, 3619.423619026987, 62813861.94369728, 5280376.508179315},
      {186.7129163156741, 2124.083722436564, 45948270.12256282, 4536179.416105433},
      {194.40605601508554, 2211.6024283322126, 51490780.73974874, 4959417.796619366},
      {182.8709937768808, 2080.377238233211, 49065551.607061714, 4853239.899795639},
      {178.13765227313928, 2026.5297924366248, 44426571.3217265, 4791759.094485398}};
  const lab::StrengthTargets targets{48056e3, 4702e3};
  std::size_t call = 0;
  const auto replay = [&](double n, double s) {
    const std::size_t k = call++;
    if (k >= log.size())
      return lab::StrengthResponse{targets.compressive, targets.tensile, true, true};
    // The search must take the logged s/n path (1e-12 allows for the 17 digits of the JSON);
    // the level of the first seven evaluations is the logged one too.
    CHECK(s / n == Approx(log[k].s / log[k].n).epsilon(1e-12));
    if (k < 7) CHECK(n == Approx(log[k].n).epsilon(1e-12));
    const double scale = n / log[k].n;
    return lab::StrengthResponse{log[k].ucs * scale, log[k].tensile * scale, true, true};
  };
  const auto r = lab::search_strengths(replay, targets, 4702e3 * 1e-3 * 0.05, {});
  REQUIRE(r.steps.size() == 10);
  CHECK(r.status == lab::SearchStatus::converged);
  const double rho = r.steps.back().bond_shear / r.steps.back().bond_normal;
  CHECK(rho > 11.376);
  CHECK(rho < 16.0);
}

TEST_CASE(
    "search_strengths steps into the bracket that residuals of both signs at one s/n make with "
    "a neighbour",
    "[dem]") {
  // The granite 1 mm search at half rates (docs/calibration.md "Mineral grains"): two evaluations
  // at s/n 13.166 gave UCS/tensile 13.48 and 12.39 against the target 96.761 / 7.322 = 13.215, so
  // their mean residual is below it, and the one at 13.825 gave 13.75 here (above it; log 13.75 /
  // 13.215 = 0.040 > the 2 % tolerance). The merged points bracket the target in (13.166, 13.825).
  // On the raw points the sign change at 13.166 hid that bracket, and the search stepped outward
  // by its 5 % minimum to 13.825 x 1.05 = 14.52 (the real search walked out that way, to 14.52,
  // 15.24 and 16.0).
  const lab::StrengthTargets targets{96.761, 7.322};
  const std::vector<double> ratios{13.48, 12.39, 13.75};
  std::vector<double> asked;
  const auto scripted = [&](double n, double s) {
    asked.push_back(s / n);
    const std::size_t k = asked.size() - 1;
    // Tensile on target at every level (n = 1 gives 7.322), so only the ratio moves the search.
    const double tensile = targets.tensile * n;
    const double ratio = k < ratios.size() ? ratios[k] : targets.compressive / targets.tensile;
    return lab::StrengthResponse{ratio * tensile, tensile, true, true};
  };
  lab::StrengthSearchOptions o;
  o.ratio_start = 13.166;
  o.max_iterations = 4;
  lab::search_strengths(scripted, targets, 1.0, o);
  REQUIRE(asked.size() == 4);
  CHECK(asked[1] == Approx(13.166).epsilon(1e-12));        // |log 13.48/13.215| = 0.0198: same s/n
  CHECK(asked[2] == Approx(13.166 * 1.05).epsilon(1e-9));  // merged residual -0.022: 5 % up
  CHECK(asked[3] > 13.166);
  CHECK(asked[3] < 13.166 * 1.05);
}

TEST_CASE(
    "search_strengths takes the level at a repeated s/n as the mean of its evaluations' "
    "estimates",
    "[dem]") {
  // Strengths proportional to n with a ratio on target and a level noise of +10 %, -10 %, +10 %
  // ...: each evaluation estimates n* = n * 60 / UCS = 1 / (1 + e), whatever its n. The third
  // evaluation's level must be the geometric mean of the first two estimates,
  // sqrt(1 / 1.1 * 1 / 0.9) = 1.00504 (the last correction alone would give 1 / 0.9 = 1.111);
  // the errors stay at 10 %, so it never converges.
  const lab::StrengthTargets targets{60.0, 6.0};
  std::vector<double> levels;
  const auto noisy = [&](double n, double) {
    levels.push_back(n);
    const double e = levels.size() % 2 == 1 ? 0.1 : -0.1;
    return lab::StrengthResponse{60.0 * n * (1.0 + e), 6.0 * n * (1.0 + e), true, true};
  };
  lab::StrengthSearchOptions o;
  o.max_iterations = 3;
  const auto r = lab::search_strengths(noisy, targets, 1.0, o);
  CHECK(r.status == lab::SearchStatus::max_iterations);
  REQUIRE(levels.size() == 3);
  CHECK(levels[1] == Approx(1.0 / 1.1).epsilon(1e-12));
  CHECK(levels[2] == Approx(std::sqrt(1.0 / 1.1 * (1.0 / 0.9))).epsilon(1e-12));
  CHECK(levels[2] == Approx(1.00504).epsilon(1e-5));
  // All at the start s/n: the ratio was right from the first evaluation.
  CHECK(r.steps.back().bond_shear / r.steps.back().bond_normal == Approx(2.0).epsilon(1e-12));
}

TEST_CASE("rock_core_raster leaves the requested fraction vacant, the same for the same seed",
          "[dem]") {
  const sp::Raster a = lab::rock_core_raster(lab::LabTest::ucs, 1e-3, 0.1, 3);
  const sp::Raster b = lab::rock_core_raster(lab::LabTest::ucs, 1e-3, 0.1, 3);
  CHECK(a.phases() == b.phases());
  const sp::PhaseCounts c = sp::count_phases(a);
  REQUIRE(c.inside() == 2500);
  // Binomial(2500, 0.1): sd = 15 pixels; isolated disks add a few (p^4 = 1e-4 each). 5 sd.
  CHECK(std::abs(static_cast<double>(c.air_void) - 250.0) < 75.0);
  const sp::Raster perfect = lab::rock_core_raster(lab::LabTest::brazilian, 2e-3, 0.0, 3);
  CHECK(sp::count_phases(perfect).air_void == 0);
  CHECK_THROWS_AS(lab::rock_core_raster(lab::LabTest::ucs, 1e-3, 0.7, 3),
                  lab::CalibrationInputError);
}

TEST_CASE("with_aggregate converts the aggregate to the mixture resolution and re-forms AM",
          "[dem]") {
  mixlab::dem::Materials agg = lab::seed_aggregate_start();
  agg.pixel_mm = 2.0, agg.thickness_mm = 50.0;
  agg.contacts[ContactType::aggregate_aggregate].bond_normal = 400.0;
  mixlab::dem::Materials mix = mixlab::dem::load_materials(
      std::string(MIXLAB_SOURCE_DIR) + "/data/materials/presets/mixture-hard_limestone.toml");
  REQUIRE(mix.pixel_mm);
  REQUIRE(*mix.pixel_mm == 0.5);
  const auto out = lab::with_aggregate(mix, agg);
  // Strength x (d/d0)(t/t0) = 0.5/2 (specimen_model.h); stiffness x t/t0 = 1.
  CHECK(out.contacts[ContactType::aggregate_aggregate].bond_normal == Approx(100.0).epsilon(1e-12));
  CHECK(out.phase[0].kn == 1.0e9);
  // AM series stiffness of 1e9 (aggregate) and 2e8 (matrix): 1e9*2e8/1.2e9.
  CHECK(out.contacts[ContactType::aggregate_matrix].kn ==
        Approx(1.0e9 * 2.0e8 / 1.2e9).epsilon(1e-12));
}

TEST_CASE("The stiffness step starts at kn = 2 E t and ends within 0.5 % of the modulus", "[dem]") {
  // Square lattice of equal disks: E = Kn / t with Kn = kn / 2 (docs/design.md "Analytic checks"),
  // so the first evaluation is at kn = 2 E t and must already be close. With platens a column of 25
  // disks has 24 ball-ball contacts (1/Kn each) and two ball-platen contacts (1/kn + 1/1e12 N/m,
  // about 1/(2 Kn) each): 25/Kn over H = 25 d, so E = Kn/t still holds; what remains is the
  // dynamic start of the loading and the fit (measured 0.4-0.6 %); 2 % allows for it.
  auto o = cheap_options();
  o.strengths.max_iterations = 1;  // the strength stage is not under test here
  const auto start = lab::seed_aggregate_start();
  const auto c = lab::calibrate_aggregate(start, hard_limestone, o);
  REQUIRE(!c.stiffness.steps.empty());
  CHECK(c.stiffness.steps.front().parameter == Approx(2.0 * 71209e6 * 0.05).epsilon(1e-12));
  CHECK(std::abs(c.stiffness.steps.front().relative_error) < 0.02);
  REQUIRE(c.stiffness.status == lab::SearchStatus::converged);
  CHECK(std::abs(c.modulus / 71209e6 - 1.0) <= 0.005);
}

TEST_CASE("The aggregate calibration meets modulus, UCS and tensile strength to 2 % at 2 mm",
          "[dem][long]") {
  const auto start = lab::seed_aggregate_start();
  const auto c = lab::calibrate_aggregate(start, hard_limestone, cheap_options());
  INFO(c.reason);
  REQUIRE(c.status == lab::SearchStatus::converged);
  CHECK(std::abs(c.modulus / hard_limestone.modulus - 1.0) <= 0.02);
  CHECK(std::abs(c.compressive / hard_limestone.compressive - 1.0) <= 0.02);
  CHECK(std::abs(c.tensile / hard_limestone.tensile - 1.0) <= 0.02);
  // The preset carries the resolution it belongs to.
  REQUIRE(c.materials.pixel_mm);
  CHECK(*c.materials.pixel_mm == 2.0);
  // The returned materials carry the bond strengths of the point whose strengths are reported.
  const auto& best = c.strengths.best;
  CHECK(c.materials.contacts[ContactType::aggregate_aggregate].bond_normal == best.bond_normal);
}

TEST_CASE("An unreachable strength ratio on the DEM cores is refused with the best values",
          "[dem]") {
  // UCS/tensile = 40: far above what the vacancy cores give for s/n in [1, 16] (about 5 to 9 at
  // 2 mm, docs/calibration.md).
  auto targets = hard_limestone;
  targets.tensile = targets.compressive / 40.0;
  const auto start = lab::seed_aggregate_start();
  const auto c = lab::calibrate_aggregate(start, targets, cheap_options());
  CHECK(c.status == lab::SearchStatus::unreachable);
  CHECK(c.reason.find("out of reach") != std::string::npos);
  CHECK(c.compressive > 0.0);
}

// ---- the strength cores on their own (core_strengths, summarize_cores, pores) -----------------

namespace {

// The seed-1 strength cores of a shipped aggregate preset at pixel_m, loaded at the UCS and
// Brazilian platen velocities (m/s) it was calibrated at; both cores must have failed.
lab::CoreStrengths preset_cores(const std::string& preset, double pixel_m, double ucs_velocity,
                                double brazilian_velocity) {
  const auto m = mixlab::dem::load_materials(std::string(MIXLAB_SOURCE_DIR) +
                                             "/data/materials/presets/" + preset);
  lab::CoreOptions o;
  o.pixel_m = pixel_m;
  o.ucs.velocity = ucs_velocity;
  o.brazilian.velocity = brazilian_velocity;
  o.ucs.stage_snapshots = o.brazilian.stage_snapshots = false;
  const lab::CoreStrengths c = lab::core_strengths(m, o, 1);
  REQUIRE(c.compressive_failed);
  REQUIRE(c.tensile_failed);
  return c;
}

}  // namespace

TEST_CASE("The hard limestone preset's cores give the strengths its calibration recorded",
          "[dem]") {
  // core_strengths builds the cores calibrate_aggregate evaluates (seed 1 UCS, seed 2 Brazilian,
  // vacancy 0.05, 2 mm, 30.5 and 51 mm/s), so the preset's bond strengths must give the values
  // its [calibration] comments record: UCS 73157.2 kPa, tensile 9725.8 kPa (six digits printed,
  // hence 1e-5), data/materials/presets/aggregate-hard_limestone.toml. Same engine, same bits.
  const lab::CoreStrengths c = preset_cores("aggregate-hard_limestone.toml", 2e-3, 30.5e-3, 51e-3);
  CHECK(c.compressive == Approx(73157.2e3).epsilon(1e-5));
  CHECK(c.tensile == Approx(9725.8e3).epsilon(1e-5));
}

TEST_CASE("The 0.5 mm hard limestone preset's cores give the strengths its calibration recorded",
          "[dem][slow]") {
  // As above at 0.5 mm (100 x 100 disks), with the rates the preset was calibrated at, 15.25 and
  // 25.5 mm/s (half the seed's: docs/calibration.md "Presets and pixel size"): its comments record
  // UCS 71188.6 kPa and tensile 9837.89 kPa (six digits, hence 1e-5), within 2 % of table 3.2's
  // 71892 and 9735 kPa. data/materials/presets/aggregate-hard_limestone-0.5mm.toml.
  const lab::CoreStrengths c =
      preset_cores("aggregate-hard_limestone-0.5mm.toml", 0.5e-3, 15.25e-3, 25.5e-3);
  CHECK(c.compressive == Approx(71188.6e3).epsilon(1e-5));
  CHECK(c.tensile == Approx(9837.89e3).epsilon(1e-5));
  CHECK(std::abs(c.compressive / 71892e3 - 1.0) < 0.02);
  CHECK(std::abs(c.tensile / 9735e3 - 1.0) < 0.02);
}

namespace {

// The twelve core pairs (seeds 1-12, 1 mm) a `--strength-seeds 12` calibration of `preset`
// evaluated at the given platen velocities (m/s), summarized as the search averaged them.
// `mineral_grains` says whether the preset must carry a [mineral_grains] table.
lab::CoreEnsemble preset_ensemble_1mm(const std::string& preset, double ucs_velocity,
                                      double brazilian_velocity, std::size_t max_steps,
                                      bool mineral_grains = true) {
  const auto m = mixlab::dem::load_materials(std::string(MIXLAB_SOURCE_DIR) +
                                             "/data/materials/presets/" + preset);
  REQUIRE(m.mineral_grains.has_value() == mineral_grains);
  lab::CoreOptions o;
  o.pixel_m = 1e-3;
  o.ucs.velocity = ucs_velocity;
  o.brazilian.velocity = brazilian_velocity;
  o.ucs.max_steps = o.brazilian.max_steps = max_steps;
  o.ucs.stage_snapshots = o.brazilian.stage_snapshots = false;
  std::vector<lab::CoreStrengths> cores;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) cores.push_back(lab::core_strengths(m, o, seed));
  return lab::summarize_cores(cores);
}

// Every pair failed, the mean strengths (Pa) equal the preset's record lines (six digits, hence
// 1e-5), and they lie within the calibration's 2 % of table 3.2's row.
void check_recorded_means(const lab::CoreEnsemble& e, const lab::StrengthTargets& recorded,
                          const lab::StrengthTargets& table) {
  CHECK(e.unfailed == 0);
  CHECK(e.mean_compressive == Approx(recorded.compressive).epsilon(1e-5));
  CHECK(e.mean_tensile == Approx(recorded.tensile).epsilon(1e-5));
  CHECK(std::abs(e.mean_compressive / table.compressive - 1.0) < 0.02);
  CHECK(std::abs(e.mean_tensile / table.tensile - 1.0) < 0.02);
}

}  // namespace

TEST_CASE(
    "The 1 mm soft limestone preset with mineral grains gives the mean strengths its calibration "
    "recorded",
    "[dem][slow]") {
  // data/materials/presets/aggregate-soft_limestone-1mm.toml was calibrated on the mean of twelve
  // core pairs (seeds 1-12, 1 mm, 30.5 / 51 mm/s, 3 mm mineral grains x 1e6); its comments
  // record UCS 48869.4 kPa and tensile 4757.61 kPa (six digits, hence 1e-5), within 2 % of table
  // 3.2's 48056 and 4702 kPa. core_strengths builds exactly the cores the search evaluated, so the
  // same engine gives the same bits (docs/calibration.md "Mineral grains"). About 2 min.
  const lab::CoreEnsemble e =
      preset_ensemble_1mm("aggregate-soft_limestone-1mm.toml", 30.5e-3, 51e-3, 1000000);
  check_recorded_means(e, {48869.4e3, 4757.61e3}, {48056e3, 4702e3});
}

TEST_CASE(
    "The 1 mm granite preset with mineral grains gives the mean strengths its calibration recorded",
    "[dem][slow]") {
  // data/materials/presets/aggregate-granite-1mm.toml: twelve core pairs (seeds 1-12), 1 mm, 3 mm
  // mineral grains x 1e6, at half the seed's rates (15.25 / 25.5 mm/s; at 30.5 / 51 mm/s the
  // ratio stayed at 12.1-12.4 of the 13.2 needed: docs/calibration.md "Mineral grains"). Its
  // comments record UCS 95642.5 kPa and tensile 7394.75 kPa (six digits, hence 1e-5), within 2 %
  // of table 3.2's 96761 and 7322 kPa. About 3 min.
  const lab::CoreEnsemble e =
      preset_ensemble_1mm("aggregate-granite-1mm.toml", 15.25e-3, 25.5e-3, 2000000);
  check_recorded_means(e, {95642.5e3, 7394.75e3}, {96761e3, 7322e3});
}

TEST_CASE("The 1 mm hard limestone preset gives the mean strengths its calibration recorded",
          "[dem][slow]") {
  // data/materials/presets/aggregate-hard_limestone-1mm.toml: the plain lattice (no
  // mineral grains), calibrated on the mean of twelve core pairs (seeds 1-12, 1 mm) at half the
  // seed's rates, 15.25 / 25.5 mm/s, where the next halving moves the means by -1.4 % and -0.6 %
  // (docs/calibration.md "Presets and pixel size"). Its comments record UCS 71650.8 kPa and
  // tensile 9698.44 kPa (six digits, hence 1e-5), within 2 % of table 3.2's 71892 and 9735 kPa.
  // About 2 min.
  const lab::CoreEnsemble e =
      preset_ensemble_1mm("aggregate-hard_limestone-1mm.toml", 15.25e-3, 25.5e-3, 1000000, false);
  check_recorded_means(e, {71650.8e3, 9698.44e3}, {71892e3, 9735e3});
}

TEST_CASE("summarize_cores gives the ratio of the mean strengths and the per-seed range", "[dem]") {
  // Hand values: means (80 + 40)/2 = 60 and (10 + 2)/2 = 6, ratio of means 10, not the mean
  // ratio (8 + 20)/2 = 14; the second core's UCS did not fail.
  lab::CoreStrengths a, b;
  a.seed = 1, a.compressive = 80.0, a.tensile = 10.0,
  a.compressive_failed = a.tensile_failed = true;
  b.seed = 2, b.compressive = 40.0, b.tensile = 2.0, b.compressive_failed = false,
  b.tensile_failed = true;
  const lab::CoreEnsemble e = lab::summarize_cores({a, b});
  CHECK(e.mean_compressive == 60.0);
  CHECK(e.mean_tensile == 6.0);
  CHECK(e.ratio_of_means == 10.0);
  CHECK(e.ratio_min == 8.0);
  CHECK(e.ratio_max == 20.0);
  CHECK(e.unfailed == 1);
  CHECK_THROWS_AS(lab::summarize_cores({}), lab::CalibrationInputError);
}

TEST_CASE("rock_core_raster with 2 x 2 pores leaves its vacancies in whole pores", "[dem]") {
  const sp::Raster r = lab::rock_core_raster(lab::LabTest::ucs, 1e-3, 0.1, 5, 2);
  const int n = r.width();
  const auto vacant = [&](int c, int row) {
    return c < 0 || row < 0 || c >= n || row >= n ||
           r.phases()[static_cast<std::size_t>(row) * static_cast<std::size_t>(n) +
                      static_cast<std::size_t>(c)] != sp::Phase::aggregate;
  };
  std::size_t count = 0;
  for (int row = 0; row < n; ++row)
    for (int c = 0; c < n; ++c) {
      if (!vacant(c, row)) continue;
      ++count;
      // In some fully vacant 2 x 2 block (a pore, clipped at the edges), or a disk removed
      // because all its 4-neighbours were vacant.
      bool in_pore = false;
      for (int dr = -1; dr <= 0; ++dr)
        for (int dc = -1; dc <= 0; ++dc)
          in_pore = in_pore || (vacant(c + dc, row + dr) && vacant(c + dc + 1, row + dr) &&
                                vacant(c + dc, row + dr + 1) && vacant(c + dc + 1, row + dr + 1));
      const bool isolated =
          vacant(c - 1, row) && vacant(c + 1, row) && vacant(c, row - 1) && vacant(c, row + 1);
      CHECK((in_pore || isolated));
    }
  // About 65 pores of 4 pixels (q = 1 - 0.9^(1/4) = 0.026 per pixel) with overlaps: 10 % of 2500
  // expected, a little less at the top and left edges; the count of pores is Poisson-like,
  // sd about 4 sqrt(65) = 32 pixels, so 5 sd = 160.
  CHECK(std::abs(static_cast<double>(count) - 250.0) < 160.0);
  CHECK_THROWS_AS(lab::rock_core_raster(lab::LabTest::ucs, 1e-3, 0.1, 5, 0),
                  lab::CalibrationInputError);
}

TEST_CASE("With two strength seeds the search fits the mean strengths of the two core pairs",
          "[dem]") {
  // AggregateCalibrationOptions::strength_seeds = 2: the first strength evaluation must be the
  // mean of core_strengths at seeds 1 and 2 with the same bond strengths (the same runs, so the
  // same bits; the mean is (a + b) / 2 in both).
  auto o = cheap_options();
  o.strengths.max_iterations = 1;
  o.strength_seeds = 2;
  const auto c = lab::calibrate_aggregate(lab::seed_aggregate_start(), hard_limestone, o);
  REQUIRE(c.strengths.steps.size() == 1);
  lab::CoreOptions co;
  co.vacancy_fraction = o.vacancy_fraction;
  co.ucs = o.ucs, co.brazilian = o.brazilian;
  // c.materials carries the bond strengths of that (only, hence best) step.
  const lab::CoreStrengths a = lab::core_strengths(c.materials, co, 1);
  const lab::CoreStrengths b = lab::core_strengths(c.materials, co, 2);
  const auto& r = c.strengths.steps.front().response;
  CHECK(r.compressive == (a.compressive + b.compressive) / 2.0);
  CHECK(r.tensile == (a.tensile + b.tensile) / 2.0);
  CHECK(a.compressive != b.compressive);  // two different specimens, not one counted twice
}

TEST_CASE("AA friction from 0.2 to 1.0 leaves the granite cores' UCS/tensile ratio below 10",
          "[dem][slow]") {
  // The reason granite (13.2) and soft limestone (10.2) are not calibrated (docs/calibration.md,
  // "Levers"): measured by `mixlab calibrate cores --materials
  // data/materials/presets/aggregate-granite.NOT-CALIBRATED.toml [--friction MU]`, seeds 1-6,
  // ratio of the mean strengths 8.74 (mu 0.2), 8.04 (0.7), 8.42 (1.0). The bonds fail in tension
  // before the contacts slip, so friction has little to carry. Below 10 leaves room for the
  // seed-to-seed scatter of a mean of six (per-seed ratios 4.4 to 14.4).
  const auto m0 =
      mixlab::dem::load_materials(std::string(MIXLAB_SOURCE_DIR) +
                                  "/data/materials/presets/aggregate-granite.NOT-CALIBRATED.toml");
  lab::CoreOptions o;
  o.ucs.velocity = 30.5e-3;
  o.brazilian.velocity = 51e-3;
  o.ucs.stage_snapshots = o.brazilian.stage_snapshots = false;
  for (const double mu : {0.2, 0.7, 1.0}) {
    auto m = m0;
    m.contacts[ContactType::aggregate_aggregate].friction = mu;
    std::vector<lab::CoreStrengths> cores;
    for (std::uint64_t seed = 1; seed <= 6; ++seed)
      cores.push_back(lab::core_strengths(m, o, seed));
    const lab::CoreEnsemble e = lab::summarize_cores(cores);
    INFO("friction " << mu << ": ratio of means " << e.ratio_of_means);
    CHECK(e.unfailed == 0);
    CHECK(e.ratio_of_means < 10.0);
  }
}

TEST_CASE(
    "Unbreakable 3 mm mineral grains lift the granite cores' UCS/tensile ratio above 12 at 1 mm",
    "[dem][slow]") {
  // docs/calibration.md "Mineral grains": the granite best point of the plain lattice
  // (aggregate-granite.NOT-CALIBRATED.toml, converted to 1 mm) gives a ratio of means of 7.97
  // over seeds 1-6; with [mineral_grains] size 3 mm, bond factor 1e6 it gives 13.60 over seeds
  // 1-12 (`mixlab calibrate cores --materials GRANITE-G3.toml --pixel-mm 1 --seeds 1,...,12`, that
  // file being this best point plus the [mineral_grains] table; seeds 1-6: 13.36, 7-12: 13.85). The
  // run is deterministic, so these are exact for this engine; the bounds (above 12 with grains,
  // below 10 without, the same margins as the friction test above) are what the finding needs, and
  // leave room for engine changes that move single cores (per-seed ratios 7.5-23).
  auto m = lab::at_resolution(
      mixlab::dem::load_materials(std::string(MIXLAB_SOURCE_DIR) +
                                  "/data/materials/presets/aggregate-granite.NOT-CALIBRATED.toml"),
      1e-3, 0.05);
  lab::CoreOptions o;
  o.pixel_m = 1e-3;
  o.ucs.velocity = 30.5e-3;
  o.brazilian.velocity = 51e-3;
  o.ucs.max_steps = o.brazilian.max_steps = 1000000;
  o.ucs.stage_snapshots = o.brazilian.stage_snapshots = false;
  const auto ensemble = [&](const mixlab::dem::Materials& mat, std::uint64_t seeds) {
    std::vector<lab::CoreStrengths> cores;
    for (std::uint64_t seed = 1; seed <= seeds; ++seed)
      cores.push_back(lab::core_strengths(mat, o, seed));
    return lab::summarize_cores(cores);
  };
  const lab::CoreEnsemble plain = ensemble(m, 6);
  INFO("no grains, seeds 1-6: ratio of means " << plain.ratio_of_means);
  CHECK(plain.ratio_of_means < 10.0);
  m.mineral_grains = mixlab::dem::MineralGrains{3.0, 1e6};
  const lab::CoreEnsemble grained = ensemble(m, 12);
  INFO("3 mm grains, seeds 1-12: ratio of means " << grained.ratio_of_means);
  CHECK(grained.unfailed == 0);
  CHECK(grained.ratio_of_means > 12.0);
  CHECK(grained.ratio_of_means < 15.5);
}

// ---- CLI ---------------------------------------------------------------------------------------

namespace {
mixlab::test::CliResult cli(const std::string& args) {
  const mixlab::test::ScratchDir scratch;
  return mixlab::test::run_mixlab(args + " --quiet --out out", scratch.path());
}
}  // namespace

TEST_CASE("calibrate aggregate for gravel (no bulk-rock row) is exit 2 naming the table's note",
          "[cli]") {
  const auto r = cli("calibrate aggregate --lab-row gravel");
  CHECK(r.exit_code == 2);
  CHECK(mixlab::test::line_count(r.err) == 1);
  CHECK(r.err.find("bulk rock tests not feasible") != std::string::npos);
}

TEST_CASE("calibrate aggregate with an unknown row is exit 2 listing the rows", "[cli]") {
  const auto r = cli("calibrate aggregate --lab-row basalt");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("hard_limestone") != std::string::npos);
}

TEST_CASE("calibrate aggregate with a zero vacancy fraction is exit 2", "[cli]") {
  const auto r = cli("calibrate aggregate --lab-row granite --vacancy-fraction 0");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("--vacancy-fraction") != std::string::npos);
}

TEST_CASE("calibrate matrix with a mixture the table lacks is exit 2 listing its mixtures",
          "[cli]") {
  const std::string preset =
      std::string(MIXLAB_SOURCE_DIR) + "/data/materials/presets/mixture-hard_limestone.toml";
  const auto r = cli(
      "calibrate matrix --mixture Type-D --aggregate hard_limestone --aggregate-preset " + preset);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("Superpave-C") != std::string::npos);
}

TEST_CASE("calibrate aggregate with zero strength seeds is exit 2", "[cli]") {
  const auto r = cli("calibrate aggregate --lab-row granite --strength-seeds 0");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("--strength-seeds is 0") != std::string::npos);
}

TEST_CASE(
    "calibrate aggregate with a start shear ratio outside [1, 16] is exit 2 naming the option",
    "[cli]") {
  const auto r = cli("calibrate aggregate --lab-row granite --start-shear-ratio 20");
  CHECK(r.exit_code == 2);
  CHECK(mixlab::test::line_count(r.err) == 1);
  CHECK(r.err.find("--start-shear-ratio is 20") != std::string::npos);
}

TEST_CASE("calibrate cores with a grain bond factor below 1 or a grain size alone is exit 2",
          "[cli]") {
  const mixlab::test::ScratchDir scratch;
  const std::string preset = std::string(MIXLAB_SOURCE_DIR) +
                             "/data/materials/presets/aggregate-granite.NOT-CALIBRATED.toml";
  const auto factor = mixlab::test::run_mixlab(
      "calibrate cores --grain-size-mm 3 --grain-bond-factor 0.5 --materials " + preset,
      scratch.path());
  CHECK(factor.exit_code == 2);
  CHECK(mixlab::test::line_count(factor.err) == 1);
  CHECK(factor.err.find("--grain-bond-factor is 0.5") != std::string::npos);
  // A grain smaller than the cores' disks (2 mm by default) is refused naming the option.
  const auto fine = mixlab::test::run_mixlab(
      "calibrate cores --grain-size-mm 1 --grain-bond-factor 10 --materials " + preset,
      scratch.path());
  CHECK(fine.exit_code == 2);
  CHECK(mixlab::test::line_count(fine.err) == 1);
  CHECK(fine.err.find("--grain-size-mm is 1") != std::string::npos);
  // That file has no [mineral_grains]: a size without a factor has nothing to complete it.
  const auto size = mixlab::test::run_mixlab(
      "calibrate cores --grain-size-mm 3 --materials " + preset, scratch.path());
  CHECK(size.exit_code == 2);
  CHECK(mixlab::test::line_count(size.err) == 1);
  CHECK(size.err.find("--grain-bond-factor") != std::string::npos);
}

TEST_CASE("calibrate cores with a negative friction is exit 2 naming the option", "[cli]") {
  const mixlab::test::ScratchDir scratch;
  const std::string preset = std::string(MIXLAB_SOURCE_DIR) +
                             "/data/materials/presets/aggregate-granite.NOT-CALIBRATED.toml";
  const auto r = mixlab::test::run_mixlab("calibrate cores --friction -0.5 --materials " + preset,
                                          scratch.path());
  CHECK(r.exit_code == 2);
  CHECK(mixlab::test::line_count(r.err) == 1);
  CHECK(r.err.find("--friction is -0.5") != std::string::npos);
}

TEST_CASE("calibrate cores with pores larger than 8 pixels is exit 2", "[cli]") {
  const mixlab::test::ScratchDir scratch;
  const std::string preset = std::string(MIXLAB_SOURCE_DIR) +
                             "/data/materials/presets/aggregate-granite.NOT-CALIBRATED.toml";
  const auto r = mixlab::test::run_mixlab("calibrate cores --pore-pixels 9 --materials " + preset,
                                          scratch.path());
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("--pore-pixels") != std::string::npos);
}

TEST_CASE("calibrate aggregate converges at 2 mm, exit 0, and writes a preset that loads",
          "[cli][slow]") {
  const mixlab::test::ScratchDir scratch;
  const auto r = mixlab::test::run_mixlab(
      "calibrate aggregate --lab-row hard_limestone --pixel-mm 2 --out out", scratch.path());
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("strength   1:") != std::string::npos);  // one line per iteration
  const auto preset = scratch.path() / "out" / "aggregate-hard_limestone.toml";
  const auto m = mixlab::dem::load_materials(preset);
  CHECK(m.pixel_mm.value_or(0.0) == 2.0);
}

TEST_CASE("calibrate aggregate with an unreachable lab row is exit 1 and writes no preset",
          "[cli][slow]") {
  const mixlab::test::ScratchDir scratch;
  const auto table = scratch.write("lab.csv",
                                   "aggregate,compressive_strength_kPa,tensile_strength_kPa,"
                                   "modulus_MPa\nodd,80000,2000,70000\n");
  const auto r = mixlab::test::run_mixlab(
      "calibrate aggregate --lab-row odd --pixel-mm 2 --quiet --out out --lab-table " +
          table.string(),
      scratch.path());
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("not calibrated (unreachable)") != std::string::npos);
  CHECK(r.err.find("best achieved") != std::string::npos);
  CHECK(!std::filesystem::exists(scratch.path() / "out" / "aggregate-odd.toml"));
  CHECK(std::filesystem::exists(scratch.path() / "out" / "calibration.json"));
}

TEST_CASE("The command in a calibrated mixture preset's header reproduces the preset byte for byte",
          "[cli][long]") {
  // The header is the record of how a shipped preset was made (data/materials/presets/): every
  // option that changes the result must be in it. A coarse 4 mm Superpave-C with a non-default
  // seed, area and void fraction (each changes the specimen, hence the achieved strength in the
  // record lines) is calibrated, then the header's command is run again. ~1 s each. Once more
  // with quiet-interval loading, which changes the IDT runs' steps and so the achieved strength,
  // and once over two specimens (their mean).
  const std::string loading =
      GENERATE(std::string(), std::string(" --fast-velocity-mm-s 100 --quiet-steps 500"),
               std::string(" --specimen-seeds 2"));
  CAPTURE(loading);
  const mixlab::test::ScratchDir scratch;
  const std::string data = std::string(MIXLAB_SOURCE_DIR) + "/data/";
  const auto first = mixlab::test::run_mixlab(
      "calibrate matrix --mixture Superpave-C --aggregate hard_limestone --aggregate-preset " +
          data +
          "materials/presets/aggregate-hard_limestone.toml --pixel-mm 4 --velocity-mm-s 25 "
          "--specimen-seed 3 --area-fraction 0.5 --void-fraction 0.03 --tolerance 0.05 --quiet "
          "--out a" +
          loading,
      scratch.path());
  REQUIRE(first.exit_code == 0);
  const std::string preset =
      mixlab::test::read_file(scratch.path() / "a" / "mixture-hard_limestone-Superpave-C.toml");
  // The command runs from "`mixlab " to the next backtick, over "# "-prefixed header lines.
  const auto open = preset.find("`mixlab ");
  REQUIRE(open != std::string::npos);
  const auto close = preset.find('`', open + 1);
  REQUIRE(close != std::string::npos);
  const std::string body = preset.substr(open + 8, close - open - 8);
  std::string command;
  for (std::size_t k = 0; k < body.size(); ++k) {
    if (body[k] != '\n') {
      command += body[k];
      continue;
    }
    command += ' ';
    if (body.compare(k + 1, 2, "# ") == 0) k += 2;
  }
  const auto again = mixlab::test::run_mixlab(command + " --quiet --out b", scratch.path());
  REQUIRE(again.exit_code == 0);
  CHECK(mixlab::test::read_file(scratch.path() / "b" / "mixture-hard_limestone-Superpave-C.toml") ==
        preset);
}

TEST_CASE(
    "calibrate matrix --specimen-seeds matches the mean strength of its specimens, each of "
    "which lab idt reproduces with the preset",
    "[cli]") {
  // Two coarse 4 mm Superpave-C specimens (seeds 3 and 4). The preset's record lines give the
  // achieved mean and each specimen's strength at the factor found ({:.6g}, so compared within
  // 1e-5 relative: two roundings of 5e-6). `lab idt` on seed 4's specimen with the preset is a
  // separate path through the CLI; it must give that specimen's strength.
  const mixlab::test::ScratchDir scratch;
  const std::string data = std::string(MIXLAB_SOURCE_DIR) + "/data/";
  const auto r = mixlab::test::run_mixlab(
      "calibrate matrix --mixture Superpave-C --aggregate hard_limestone --aggregate-preset " +
          data +
          "materials/presets/aggregate-hard_limestone.toml --pixel-mm 4 --velocity-mm-s 25 "
          "--specimen-seed 3 --specimen-seeds 2 --tolerance 0.05 --quiet --out a",
      scratch.path());
  REQUIRE(r.exit_code == 0);
  const auto preset_path = scratch.path() / "a" / "mixture-hard_limestone-Superpave-C.toml";
  const std::string preset = mixlab::test::read_file(preset_path);
  CHECK(preset.find("--specimen-seeds 2") != std::string::npos);
  const auto number_after = [](const std::string& text, const std::string& key) {
    const auto at = text.find(key);
    REQUIRE(at != std::string::npos);
    return std::stod(text.substr(at + key.size()));
  };
  const double achieved = number_after(preset, "achieved ");
  const auto each_at = preset.find("idt_strength_kPa of each specimen = ");
  REQUIRE(each_at != std::string::npos);
  const double first = number_after(preset, "idt_strength_kPa of each specimen = ");
  const double second = std::stod(preset.substr(preset.find(", ", each_at) + 2));
  CAPTURE(achieved, first, second);
  CHECK(first != second);  // two different specimens
  CHECK(std::abs(0.5 * (first + second) / achieved - 1.0) < 1e-5);
  const std::string gradation = data + "gradations/superpave-c.csv";
  const auto idt = mixlab::test::run_mixlab(
      "lab idt --specimen synthetic:gradation=" + gradation + ",pixel_mm=4,seed=4 --materials " +
          preset_path.string() + " --velocity-mm-s 25 --no-stages --no-vtk --quiet --json --out b",
      scratch.path());
  REQUIRE(idt.exit_code == 0);
  const double lab_kpa = number_after(idt.out, "\"strength_Pa\": ") * 1e-3;
  CHECK(std::abs(lab_kpa / second - 1.0) < 1e-5);
}

TEST_CASE("The particle convention's tensile strength is the crushing load over the size squared",
          "[dem]") {
  // McDowell & Bolton (1998): sigma = F / d^2. Hard limestone, seed table 5.4: F = 171 N; the
  // particles lie between the 9.5 and 12.5 mm sieves, d = sqrt(9.5 x 12.5) mm.
  const double d = std::sqrt(9.5e-3 * 12.5e-3);
  CHECK(lab::particle_tensile_strength(171.0, d) ==
        Approx(171.0 / (9.5e-3 * 12.5e-3)).epsilon(1e-15));
  CHECK(lab::particle_tensile_strength(171.0, d) == Approx(1.44e6).epsilon(1e-3));
  CHECK_THROWS_AS(lab::particle_tensile_strength(0.0, d), lab::CalibrationInputError);
  CHECK_THROWS_AS(lab::particle_tensile_strength(171.0, -1.0), lab::CalibrationInputError);
}

TEST_CASE("The particle convention scales the AA bonds alone by the ratio of the strengths",
          "[dem]") {
  mixlab::dem::Materials m;
  m.contacts[ContactType::aggregate_aggregate].bond_normal = 1000.0;
  m.contacts[ContactType::aggregate_aggregate].bond_shear = 2000.0;
  m.contacts[ContactType::matrix_matrix].bond_normal = 100.0;
  m.contacts[ContactType::aggregate_aggregate].kn = 5e9;
  double factor = 0.0;
  const auto p = lab::with_particle_strength(m, 10e6, 1.5e6, &factor);
  CHECK(factor == Approx(0.15));
  CHECK(p.contacts[ContactType::aggregate_aggregate].bond_normal == Approx(150.0));
  CHECK(p.contacts[ContactType::aggregate_aggregate].bond_shear == Approx(300.0));
  CHECK(p.contacts[ContactType::aggregate_aggregate].kn == 5e9);
  CHECK(p.contacts[ContactType::matrix_matrix].bond_normal == 100.0);
  CHECK_THROWS_AS(lab::with_particle_strength(m, 0.0, 1.5e6), lab::CalibrationInputError);
}

TEST_CASE("calibrate particle writes the shipped particle and shares presets' AA bonds", "[cli]") {
  // The shipped hard-limestone presets were written by these commands (their headers): the 2 mm
  // core preset's AA bonds (1859.85 / 3903.31 N) x (171 N / d^2) / 9.735 MPa with d = sqrt(9.5 x
  // 12.5) mm (McDowell & Bolton 1998; tables 5.4 and 3.2), and x 2 for the shares convention.
  const mixlab::test::ScratchDir scratch;
  const double d2 = 9.5e-3 * 12.5e-3;
  const double factor = (171.0 / d2) / 9.735e6;
  for (const auto& [extra, tag, multiple] :
       {std::tuple{std::string(), std::string("particle"), 1.0},
        std::tuple{std::string(" --multiple 2 --tag shares"), std::string("shares"), 2.0}}) {
    CAPTURE(tag);
    const auto r = mixlab::test::run_mixlab(
        "calibrate particle --lab-row hard_limestone --pixel-mm 2 --json --out out" + extra,
        scratch.path());
    REQUIRE(r.exit_code == 0);
    const auto doc = nlohmann::json::parse(r.out);
    CHECK(doc.at("strength_factor").get<double>() == Approx(multiple * factor).epsilon(1e-12));
    CHECK(doc.at("bond_normal_N").get<double>() ==
          Approx(1859.8498348641078 * multiple * factor).epsilon(1e-12));
    const auto written = mixlab::dem::load_materials(scratch.path() / "out" /
                                                     ("aggregate-hard_limestone-" + tag + ".toml"));
    const auto shipped = mixlab::dem::load_materials(
        std::string(MIXLAB_SOURCE_DIR) + "/data/materials/presets/aggregate-hard_limestone-" + tag +
        ".toml");
    CHECK(written.contacts[ContactType::aggregate_aggregate].bond_normal ==
          shipped.contacts[ContactType::aggregate_aggregate].bond_normal);
    CHECK(written.contacts[ContactType::aggregate_aggregate].bond_shear ==
          shipped.contacts[ContactType::aggregate_aggregate].bond_shear);
  }
  // A multiple other than 1 needs its own tag, and gravel (no core row) is fine as the row.
  const auto untagged = mixlab::test::run_mixlab(
      "calibrate particle --lab-row hard_limestone --multiple 2 --out out2", scratch.path());
  CHECK(untagged.exit_code == 2);
  CHECK(mixlab::test::line_count(untagged.err) == 1);
  const auto gravel = mixlab::test::run_mixlab(
      "calibrate particle --lab-row gravel --pixel-mm 2 --out out3", scratch.path());
  CHECK(gravel.exit_code == 0);
}

TEST_CASE("At 1 mm calibrate particle scales the 1 mm core preset, not the 2 mm file of that name",
          "[cli]") {
  // "aggregate-hard_limestone" names the core presets at 0.5, 1 and 2 mm, and is also the file
  // name of the 2 mm one (aggregate-hard_limestone.toml); the pixel size must choose. The 1 mm
  // core preset's AA normal bond is 1403.2026631675103 N (its file); x 2 x (171 N / d^2) / 9.735
  // MPa as above, and the written preset is the shipped 1 mm shares preset.
  const mixlab::test::ScratchDir scratch;
  const double factor = 2.0 * (171.0 / (9.5e-3 * 12.5e-3)) / 9.735e6;
  const auto r = mixlab::test::run_mixlab(
      "calibrate particle --lab-row hard_limestone --pixel-mm 1 --multiple 2 --tag shares --json "
      "--out out",
      scratch.path());
  REQUIRE(r.exit_code == 0);
  const auto doc = nlohmann::json::parse(r.out);
  CHECK(doc.at("reference")
            .at("preset")
            .get<std::string>()
            .ends_with("/aggregate-hard_limestone-1mm.toml"));
  CHECK(doc.at("bond_normal_N").get<double>() ==
        Approx(1403.2026631675103 * factor).epsilon(1e-12));
  const auto written =
      mixlab::dem::load_materials(scratch.path() / "out" / "aggregate-hard_limestone-shares.toml");
  const auto shipped = mixlab::dem::load_materials(
      std::string(MIXLAB_SOURCE_DIR) +
      "/data/materials/presets/aggregate-hard_limestone-shares-1mm.toml");
  CHECK(written.contacts[ContactType::aggregate_aggregate].bond_normal ==
        shipped.contacts[ContactType::aggregate_aggregate].bond_normal);
}

// ---- the crack-shares grid (crack_shares.h, `mixlab calibrate shares`) -------------------------

TEST_CASE("crack_shares gives each contact type's percent of the bonds broken at the peak",
          "[dem]") {
  // The shipped hard-limestone Superpave-C shares preset breaks 24 MM, 16 AM and 1 AA bonds at its
  // IDT peak (docs/mixture-model.md "The shares convention"): 59 / 39 / 2 %.
  const lab::CrackShares s = lab::crack_shares({1, 24, 16});  // AA, MM, AM
  CHECK(s.total == 41);
  CHECK(s.matrix == Approx(100.0 * 24 / 41));
  CHECK(s.interface == Approx(100.0 * 16 / 41));
  CHECK(s.aggregate == Approx(100.0 * 1 / 41));
  const lab::CrackShares none = lab::crack_shares({0, 0, 0});
  CHECK(none.total == 0);
  CHECK(none.matrix == 0.0);
}

TEST_CASE("shares_rms is the root mean square difference over the stated shares only", "[dem]") {
  // The seed's hard-limestone Superpave-C split, 57 / 39 / 3 % (table 6); PFC states only
  // matrix 69 and interface 28.
  const lab::CrackShares s = lab::crack_shares({1, 24, 16});
  const double dm = s.matrix - 57.0, di = s.interface - 39.0, da = s.aggregate - 3.0;
  CHECK(lab::shares_rms(s, {57.0, 39.0, 3.0}) ==
        Approx(std::sqrt((dm * dm + di * di + da * da) / 3.0)));
  CHECK(lab::shares_rms(s, {69.0, 28.0, std::nullopt}) ==
        Approx(std::sqrt((std::pow(s.matrix - 69.0, 2) + std::pow(s.interface - 28.0, 2)) / 2.0)));
  CHECK(std::isinf(lab::shares_rms(lab::crack_shares({0, 0, 0}), {57.0, 39.0, 3.0})));
  CHECK_THROWS_AS(lab::shares_rms(s, {}), lab::CalibrationInputError);
}

TEST_CASE("with_interface_ratio sets the AM bonds to r x the MM bonds and refuses r below 1",
          "[dem]") {
  // The start of the shares presets: data/materials/mixture-start-am-equal.toml (MM 25 / 50 N)
  // with r = 1.5 is mixture-start-am-1.5.toml's AM 37.5 / 75 N, exactly.
  const auto start = mixlab::dem::load_materials(std::string(MIXLAB_SOURCE_DIR) +
                                                 "/data/materials/mixture-start-am-equal.toml");
  const auto file = mixlab::dem::load_materials(std::string(MIXLAB_SOURCE_DIR) +
                                                "/data/materials/mixture-start-am-1.5.toml");
  const auto m = lab::with_interface_ratio(start, 1.5);
  CHECK(m.contacts[ContactType::aggregate_matrix].bond_normal ==
        file.contacts[ContactType::aggregate_matrix].bond_normal);
  CHECK(m.contacts[ContactType::aggregate_matrix].bond_shear ==
        file.contacts[ContactType::aggregate_matrix].bond_shear);
  CHECK(m.contacts[ContactType::matrix_matrix].bond_normal == 25.0);
  CHECK_THROWS_AS(lab::with_interface_ratio(start, 0.9), lab::CalibrationInputError);
}

namespace {
const std::string shares_command =
    "calibrate shares --mixture Superpave-C --aggregate hard_limestone ";
}  // namespace

TEST_CASE("calibrate shares refuses bad input with exit 2 and one line before any DEM run",
          "[cli]") {
  // Table 6 has no CMHB-C row for hard limestone; r < 1 contradicts the seed's interface
  // stronger than its matrix; an empty grid; a non-number in --k-values.
  const std::vector<std::pair<std::string, std::string>> cases{
      {"calibrate shares --mixture CMHB-C --aggregate hard_limestone", "no crack split"},
      {shares_command + "--r-values 1,0.8", "--r-values has 0.8"},
      {shares_command + "--k-values ''", "--k-values"},
      {shares_command + "--k-values 2,x", "--k-values"},
      {shares_command + "--k-values 0", "--k-values has 0"}};
  for (const auto& [args, says] : cases) {
    CAPTURE(args);
    const auto r = cli(args);
    CHECK(r.exit_code == 2);
    CHECK(mixlab::test::line_count(r.err) == 1);
    CHECK(r.err.find(says) != std::string::npos);
  }
}

TEST_CASE("calibrate shares on a 1 x 1 grid at 4 mm writes the preset, the CSV and the JSON",
          "[cli]") {
  // A coarse 4 mm specimen (seed 3, as the header test of calibrate matrix) at 25 mm/s: about a
  // second. The figures are not checked here (the [slow] test pins the 2 mm point), only that the
  // files are written and say the same.
  const mixlab::test::ScratchDir scratch;
  const auto r = mixlab::test::run_mixlab(
      shares_command +
          "--pixel-mm 4 --velocity-mm-s 25 --specimen-seed 3 --area-fraction 0.5 "
          "--void-fraction 0.03 --tolerance 0.05 --k-values 2 --r-values 1.5 --out out",
      scratch.path());
  REQUIRE(r.exit_code == 0);
  for (const char* column : {"k", "r", "MM_bond_N", "strength_kPa", "MM_%", "AM_%", "AA_%", "rms"})
    CHECK(r.out.find(column) != std::string::npos);
  CHECK(r.out.find("<- chosen") != std::string::npos);
  const auto out = scratch.path() / "out";
  const std::string csv = mixlab::test::read_file(out / "shares.csv");
  CHECK(csv.rfind("k,r,status,MM_bond_normal_N,idt_strength_kPa,MM_pct,AM_pct,AA_pct,MM_broken,"
                  "AM_broken,AA_broken,rms_points,chosen\n2,1.5,converged,",
                  0) == 0);
  std::ifstream in(out / "calibration.json");
  const auto doc = nlohmann::json::parse(in);
  REQUIRE(doc.at("points").size() == 1);
  const auto& p = doc.at("points")[0];
  CHECK(doc.at("chosen") == 0);
  CHECK(doc.at("targets").at("shares_pct").at("matrix") == 57.0);
  const auto& shares = p.at("shares_pct");
  CHECK(shares.at("matrix").get<double>() + shares.at("interface").get<double>() +
            shares.at("aggregate").get<double>() ==
        Approx(100.0));
  const auto preset =
      mixlab::dem::load_materials(out / "mixture-hard_limestone-Superpave-C-shares.toml");
  const auto& mm = preset.contacts[ContactType::matrix_matrix];
  const auto& am = preset.contacts[ContactType::aggregate_matrix];
  CHECK(mm.bond_normal == p.at("MM_bond_normal_N").get<double>());
  CHECK(am.bond_normal == Approx(1.5 * mm.bond_normal).epsilon(1e-12));
  const std::string text =
      mixlab::test::read_file(out / "mixture-hard_limestone-Superpave-C-shares.toml");
  CHECK(text.find("`mixlab calibrate shares --mixture Superpave-C") != std::string::npos);
  CHECK(text.find("k = 2 ") != std::string::npos);
  CHECK(text.find("r = 1.5 ") != std::string::npos);
  CHECK(text.find("the lab's 57 / 39 / 3 %") != std::string::npos);
}

TEST_CASE(
    "calibrate shares at k = 2, r = 1.5 reproduces the hand-made hard-limestone "
    "Superpave-C shares preset",
    "[cli][slow]") {
  // A regression pin against the hand-run grid of docs/mixture-model.md "The shares convention"
  // (calibrate particle --multiple 2 --tag shares, then calibrate matrix from
  // mixture-start-am-1.5.toml, then lab idt): IDT 841.5 kPa and 24 / 16 / 1 MM / AM / AA bonds
  // broken at the peak (59 / 39 / 2 %), the MM bond of the shipped
  // data/materials/presets/mixture-hard_limestone-Superpave-C-shares.toml. About 15 s.
  const mixlab::test::ScratchDir scratch;
  const auto r = mixlab::test::run_mixlab(
      shares_command +
          "--pixel-mm 2 --specimen-seed 1 --area-fraction 0.45 --void-fraction 0.04 --touch 0.5 "
          "--k-values 2 --r-values 1.5 --quiet --json --out out",
      scratch.path());
  REQUIRE(r.exit_code == 0);
  const auto doc = nlohmann::json::parse(r.out);
  const auto& p = doc.at("points").at(0);
  CHECK(p.at("status") == "converged");
  CHECK(p.at("idt_strength_Pa").get<double>() == Approx(841.5e3).epsilon(1e-4));
  CHECK(p.at("broken_at_peak").at("MM") == 24);
  CHECK(p.at("broken_at_peak").at("AM") == 16);
  CHECK(p.at("broken_at_peak").at("AA") == 1);
  const auto shipped = mixlab::dem::load_materials(
      std::string(MIXLAB_SOURCE_DIR) +
      "/data/materials/presets/mixture-hard_limestone-Superpave-C-shares.toml");
  const auto written = mixlab::dem::load_materials(
      scratch.path() / "out" / "mixture-hard_limestone-Superpave-C-shares.toml");
  const double shipped_mm = shipped.contacts[ContactType::matrix_matrix].bond_normal;
  CHECK(written.contacts[ContactType::matrix_matrix].bond_normal ==
        Approx(shipped_mm).epsilon(0.02));  // the calibration's tolerance
  CHECK(written.contacts[ContactType::aggregate_aggregate].bond_normal ==
        shipped.contacts[ContactType::aggregate_aggregate].bond_normal);
}
