// The seed's aggregate effects at the analyses' defaults (docs/analyses.md, docs/mixture-model.md):
// each figure of those guides, run with the command the guide gives. All [slow]: minutes each.
//
// Two kinds of expected value, said at each check:
// - validations against the seed: table 3.3 strengths (data/seed-tables/table_3_3_mixture_idt.csv)
//   within the presets' calibration tolerance (2 %) plus a margin for the stop rule;
// - regression pins of this model's own measured figures (the guides' tables), so that a change
//   that moves them is seen. Where the figure is a count or a bit-exact strength the pin is exact
//   (same seed, same bits); where it is a direction (a share, a loss) the test checks the
//   direction and the pinned value within the margin the guide quotes.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace fs = std::filesystem;
using mixlab::test::run_mixlab;
using mixlab::test::ScratchDir;
using nlohmann::json;

namespace {

// Seed table 3.3 (kPa), the rows with a preset at 2 mm and 1 mm.
const std::map<std::string, double> table_3_3{
    {"hard_limestone-cmhb-c", 731},  {"hard_limestone-superpave-c", 827},
    {"granite-cmhb-c", 572},         {"granite-superpave-c", 800},
    {"soft_limestone-cmhb-c", 648},  {"soft_limestone-superpave-c", 862},
    {"sandstone-superpave-c", 1558}, {"sandstone-type-d", 1427},
    {"gravel-cmhb-c", 1407},         {"gravel-superpave-c", 1262},
    {"gravel-type-d", 1400}};

json run_json(const std::string& args, const ScratchDir& dir) {
  const auto r =
      run_mixlab(args + " --json --quiet --out '" + (dir.path() / "o").string() + "'", dir.path());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return json::parse(r.out);
}

double aa_share_at_peak(const json& mixture) {
  return mixture["stages"]["case_I_peak"]["percent"]["AA"].get<double>();
}

int broken_at_peak(const json& mixture, const char* type) {
  return mixture["stages"]["case_I_peak"]["broken"][type].get<int>();
}

// The checks both resolutions share: every table 3.3 row with a preset within the calibration
// tolerance (validation), and aggregate bonds broken before the peak in every hard- and
// soft-limestone mixture, more (as a share) in soft limestone (validation against the seed's
// chapter VI finding). Returns the mixtures by label.
std::map<std::string, json> check_defaults(const json& cracks) {
  std::map<std::string, json> by;
  for (const auto& m : cracks["mixtures"]) by[m["mixture"].get<std::string>()] = m;
  for (const auto& [label, lab] : table_3_3) {
    CAPTURE(label);
    REQUIRE(by.count(label));
    CHECK(std::abs(by[label]["strength_kPa"].get<double>() / lab - 1.0) < 0.025);
  }
  for (const char* g : {"cmhb-c", "superpave-c"}) {
    const json& hard = by["hard_limestone-" + std::string(g)];
    const json& soft = by["soft_limestone-" + std::string(g)];
    CHECK(broken_at_peak(hard, "AA") > 0);
    CHECK(broken_at_peak(soft, "AA") > 0);
    CHECK(aa_share_at_peak(soft) > aa_share_at_peak(hard));
  }
  return by;
}

}  // namespace

TEST_CASE(
    "At the 2 mm defaults every calibrated mixture gives its table 3.3 strength and the "
    "limestones' aggregates crack before the peak",
    "[cli][slow]") {
  ScratchDir dir;
  const json j = run_json("cracks --aggregates all", dir);
  REQUIRE(j["mixtures"].size() == table_3_3.size());
  std::map<std::string, json> by = check_defaults(j);
  // Little aggregate cracking with gravel (the seed's finding).
  for (const char* g : {"cmhb-c", "superpave-c", "type-d"})
    CHECK(broken_at_peak(by["gravel-" + std::string(g)], "AA") <= 2);
  // Regression pins (docs/analyses.md, cracks table): the hard-limestone Superpave-C split the
  // shares convention was fitted to (seed 57 / 39 / 3 % MM / AM / AA), and its strength.
  const json& sp = by["hard_limestone-superpave-c"];
  CHECK(broken_at_peak(sp, "AA") == 1);
  CHECK(broken_at_peak(sp, "MM") == 24);
  CHECK(broken_at_peak(sp, "AM") == 16);
  CHECK(sp["strength_kPa"].get<double>() == Approx(841.5).margin(0.05));
  // Regression pin: table 6.2 rank agreements summed over the five aggregates (matrix,
  // interface, strength: 3, 5 and 10 of 11).
  int agree[3] = {0, 0, 0};
  for (const auto& [aggregate, g] : j["table_6_2_agreement"].items()) {
    agree[0] += g["matrix_cracking"].get<int>();
    agree[1] += g["interface_cracking"].get<int>();
    agree[2] += g["strength"].get<int>();
  }
  CHECK(agree[0] == 3);
  CHECK(agree[1] == 5);
  CHECK(agree[2] == 10);
}

TEST_CASE(
    "At the 1 mm defaults every calibrated mixture gives its table 3.3 strength and the "
    "limestones' aggregates crack before the peak",
    "[cli][slow]") {
  // The 1 mm presets were calibrated on these specimens (their headers); sandstone CMHB-C has
  // none at 1 mm either (docs/mixture-model.md).
  ScratchDir dir;
  const json j = run_json("cracks --aggregates all --pixel-mm 1", dir);
  check_defaults(j);
}

TEST_CASE("At the 2 mm defaults every mixture's strength scatters with its aggregate's variability",
          "[cli][slow]") {
  ScratchDir dir;
  const json j = run_json("variability --aggregates all --threads 2", dir);
  REQUIRE(j["mixtures"].size() == table_3_3.size());
  for (const auto& m : j["mixtures"]) {
    CAPTURE(m["mixture"]);
    // The seed's figure 3.10 shows a visible scatter for every mixture; at least 1 %.
    CHECK(m["cov_pct"].get<double>() >= 1.0);
    CHECK(m["n"] == 7);
  }
  // Regression pins (docs/analyses.md, variability table).
  for (const auto& m : j["mixtures"])
    if (m["mixture"] == "hard_limestone-superpave-c") {
      CHECK(m["mean_kPa"].get<double>() == Approx(825.8).margin(0.05));
      CHECK(m["sd_kPa"].get<double>() == Approx(30.6).margin(0.05));
    }
}

namespace {

// The reduction (%) of a blend variant ("cmhb-c-r2.13") at soft percentage p.
double reduction(const json& blend, const std::string& variant, double p) {
  for (const auto& row : blend["mixtures"][variant])
    if (row["soft_pct"].get<double>() == p) return row["reduction_pct"].get<double>();
  FAIL("no soft percentage " << p << " for " << variant);
  return 0.0;
}

}  // namespace

TEST_CASE(
    "The table 4.1 blends lose strength as the soft share rises, more at ratio 2.13 than at 1.70",
    "[cli][slow]") {
  ScratchDir dir;
  const json j = run_json("blend --threads 2", dir);
  for (const char* m : {"cmhb-c", "superpave-c"}) {
    CAPTURE(m);
    const std::string r170 = std::string(m) + "-r1.7", r213 = std::string(m) + "-r2.13";
    double mean170 = 0.0, mean213 = 0.0;
    for (double p : {20.0, 40.0, 60.0, 80.0}) {
      mean170 += reduction(j, r170, p) / 4.0;
      mean213 += reduction(j, r213, p) / 4.0;
      CHECK(reduction(j, r213, p) > 0.0);  // table 4.1: a loss at every cell
    }
    CHECK(mean213 > mean170);  // table 4.1: the weaker soft aggregate costs more
    CHECK(reduction(j, r213, 100.0) > reduction(j, r213, 20.0));
  }
  // Regression pins (docs/analyses.md, table 4.1 figures).
  CHECK(reduction(j, "cmhb-c-r2.13", 80.0) == Approx(20.0).margin(0.05));
  CHECK(reduction(j, "superpave-c-r2.13", 100.0) == Approx(13.2).margin(0.05));
}

TEST_CASE("Soft limestone blended into the sandstone mixtures lowers their strength",
          "[cli][slow]") {
  ScratchDir dir;
  const json j = run_json("blend --seed-table 4.2 --threads 2", dir);
  // Table 4.2: the lab lost 44.7 % (Superpave-C) and 28.5 % (Type-D) at 100 % soft limestone;
  // the model loses less (docs/analyses.md says why), but loses.
  CHECK(reduction(j, "superpave-c", 100.0) > 0.0);
  CHECK(reduction(j, "type-d", 100.0) > 0.0);
  // Regression pins (docs/analyses.md, table 4.2 figures).
  CHECK(reduction(j, "superpave-c", 100.0) == Approx(7.7).margin(0.05));
  CHECK(reduction(j, "type-d", 100.0) == Approx(4.5).margin(0.05));
}

TEST_CASE("The demo verifies the calibrated hard-limestone Superpave-C against P", "[cli][slow]") {
  // The embedded default (docs/verify.md): the design specimen on its shares preset at the
  // calibration rate, table 5.5's h converted by AA bond / 171 N.
  ScratchDir dir;
  const auto r = run_mixlab("demo --quiet --out '" + (dir.path() / "d").string() + "'", dir.path());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(dir.path() / "d" / "report.json");
  const json rep = json::parse(in);
  CHECK(rep["strength"]["conversion_factor"].get<double>() ==
        Approx(550.21751663160046 / 171.0).epsilon(1e-12));  // the preset's AA bond / table 5.4
  const json& c = rep["comparison"]["as_given"];
  CHECK(c["largest_agreement_difference"].get<double>() <= 0.05);  // the parting tolerance
  // Regression pins (docs/verify.md, "What the demo shows").
  CHECK(c["parting_fbar_N"].get<double>() == Approx(94.87).margin(0.01));
  CHECK(rep["breakable_run"]["initial_AA_bonds"] == 1010);
}
