// The report's sections (apps/reproduce/items.h) on hand-made step outputs and the shipped seed
// tables: each verdict rule decides as it states, and the report holds every section.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "mixlab/reproduce/items.h"
#include "mixlab/reproduce/report.h"

namespace fs = std::filesystem;
namespace rp = mixlab::reproduce;
using nlohmann::json;

namespace {

struct Steps {
  fs::path dir =
      fs::temp_directory_path() / ("mixlab-reproduce-items-" + std::to_string(::getpid()));
  std::map<std::string, bool> finished;
  Steps() {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Steps() { fs::remove_all(dir); }
  void add(const std::string& id, const json& doc) {
    std::ofstream(dir / (id + ".json")) << doc.dump();
    fs::create_directories(dir / id);
    finished[id] = true;
  }
  rp::Item build(const std::string& item_id) const {
    const rp::StepOutputs outputs(dir, MIXLAB_DATA, finished);
    for (const auto& s : rp::item_specs())
      if (s.id == item_id) {
        rp::Item item = s.build(outputs);
        INFO("reason: " << item.reason);
        return item;
      }
    FAIL("no item " << item_id);
    return {};
  }
};

json cracks_row(const std::string& gradation, double strength_kpa) {
  return {{"mixture", gradation}, {"strength_kPa", strength_kpa}};
}

}  // namespace

TEST_CASE("table 3.3: within 2 % with other rows lacking a preset is partly, beyond is not",
          "[reproduce]") {
  Steps s;
  // Table 3.3: hard limestone Superpave-C 827 kPa, CMHB-C 731 kPa.
  s.add("cracks-hard_limestone",
        {{"mixtures", {cracks_row("superpave-c", 827 * 1.015), cracks_row("cmhb-c", 731)}}});
  rp::Item item = s.build("table_3_3");
  CHECK(item.verdict == rp::Verdict::partly);
  CHECK(item.reason.find("15 of 17 mixtures have no preset") != std::string::npos);
  CHECK(item.data["largest_difference_pct"].get<double>() == Approx(1.5));
  s.add("cracks-hard_limestone", {{"mixtures", {cracks_row("superpave-c", 827 * 1.03)}}});
  item = s.build("table_3_3");
  CHECK(item.verdict == rp::Verdict::not_reproduced);
  CHECK(item.reason.find("hard_limestone Superpave-C") != std::string::npos);
}

TEST_CASE("table 3.3 predicted: the share of the lab's differences explained follows its formula",
          "[reproduce]") {
  Steps s;
  s.add("cracks-hard_limestone", {{"mixtures", {cracks_row("superpave-c", 827)}}});
  s.add("predicted-granite", {{"strength_Pa", 960e3}});
  const rp::Item item = s.build("table_3_3_predicted");
  // lab 827 and 800 (mean 813.5), predicted 827 and 960:
  // explained = 1 - (0^2 + 160^2) / (13.5^2 + 13.5^2) = 1 - 25600 / 364.5.
  CHECK(item.data["explained"].get<double>() == Approx(1.0 - 25600.0 / 364.5));
  CHECK(item.data["largest_difference_pct"].get<double>() == Approx(20.0));
  CHECK(item.verdict == rp::Verdict::not_reproduced);  // granite predicted stronger: order flips
}

TEST_CASE("table 4.2: within 5 points is reproduced, the seed's signs partly, else not",
          "[reproduce]") {
  Steps s;
  auto doc = [](double model_at_50, double model_at_100) {
    return json{
        {"lab_comparison",
         {{"superpave-c",
           {{{"soft_pct", 0}, {"lab_change_pct", 0.0}, {"model_change_pct", 0.0}},
            {{"soft_pct", 50}, {"lab_change_pct", -10.0}, {"model_change_pct", model_at_50}},
            {{"soft_pct", 100}, {"lab_change_pct", -40.0}, {"model_change_pct", model_at_100}}}}}}};
  };
  s.add("blend-4.2", doc(-8.0, -37.0));
  CHECK(s.build("table_4_2").verdict == rp::Verdict::reproduced);
  s.add("blend-4.2", doc(-1.0, -5.0));
  CHECK(s.build("table_4_2").verdict == rp::Verdict::partly);
  s.add("blend-4.2", doc(2.0, -5.0));  // one of two cells with the seed's sign: below 75 %
  const rp::Item item = s.build("table_4_2");
  CHECK(item.verdict == rp::Verdict::not_reproduced);
  CHECK(item.data["cells_with_seed_sign"].get<int>() == 1);
  CHECK(item.data["mean_absolute_difference_points"].get<double>() == Approx((12.0 + 35.0) / 2));
}

TEST_CASE("table 5.3: the seed's critical values are checked against chi-square quantiles",
          "[reproduce]") {
  Steps s;
  const rp::Item item = s.build("table_5_3");
  CHECK(item.verdict == rp::Verdict::not_run);
  // Upper 5 % points of chi-square (NIST/SEMATECH e-Handbook, table 1.3.6.7.4): df 15 gives
  // 24.996, within 0.5 % of gravel's 25.06; the others (2.00, 4.57, 12.38, 5.65) are more than
  // 1.5 % from every df's (3.841, 5.991, 11.070, 12.592, ...).
  CHECK(item.data["critical_values_matching_0_95_quantile"].get<int>() == 1);
  CHECK(item.data["decisions_consistent"].get<int>() == 5);
  REQUIRE(item.table.rows.size() == 5);
  CHECK(item.table.rows[3][5] == "25.00 (15)");
}

TEST_CASE("table 6.2: equal ranks are reproduced, fewer agreements than chance are not",
          "[reproduce]") {
  Steps s;
  auto row = [](const std::string& g, int m, int i, int st, int sm, int si, int sst) {
    return json{
        {"mixture", g},
        {"strength_kPa", 800.0},
        {"stages", {{"case_I_peak", {{"total", 20}}}}},
        {"ranks", {{"matrix_cracking", m}, {"interface_cracking", i}, {"strength", st}}},
        {"seed_ranks", {{"matrix_cracking", sm}, {"interface_cracking", si}, {"strength", sst}}}};
  };
  s.add("cracks-granite",
        {{"mixtures", {row("superpave-c", 1, 2, 1, 1, 2, 1), row("cmhb-c", 2, 1, 2, 2, 1, 2)}}});
  CHECK(s.build("table_6_2").verdict == rp::Verdict::reproduced);
  s.add("cracks-granite",
        {{"mixtures", {row("superpave-c", 2, 1, 2, 1, 2, 1), row("cmhb-c", 1, 2, 1, 2, 1, 2)}}});
  const rp::Item item = s.build("table_6_2");
  CHECK(item.verdict == rp::Verdict::not_reproduced);  // 0 of 6 against 3 by chance
  CHECK(item.data["chance_expectation"].get<double>() == Approx(3.0));
}

TEST_CASE("a report of steps that never ran holds every section, each not_run with a reason",
          "[reproduce]") {
  const fs::path out =
      fs::temp_directory_path() / ("mixlab-reproduce-report-" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out / "steps");
  rp::ReportInput in;
  in.plan.data_dir = MIXLAB_DATA;
  in.out_dir = out;
  in.jobs = {{"cracks-granite", {"cracks"}, false, 1.0}};
  in.outcomes = {{"cracks-granite", false, false, 2, 1.0, 1.0, "", "error: bad"}};
  const rp::Report report = rp::build_report(in);
  rp::write_report(report, out);
  const json j = json::parse(std::ifstream(out / "report.json"));
  REQUIRE(j["items"].size() == rp::item_specs().size());
  for (const auto& item : j["items"]) {
    CHECK(item["verdict"] == "not_run");
    CHECK_FALSE(item["reason"].get<std::string>().empty());
  }
  CHECK(j["items"][0]["reason"] == "step cracks-granite failed (exit 2): error: bad");
  std::ifstream html(out / "report.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  for (const auto& s : rp::item_specs())
    CHECK(page.find("id=\"" + s.id + "\"") != std::string::npos);
  fs::remove_all(out);
}
