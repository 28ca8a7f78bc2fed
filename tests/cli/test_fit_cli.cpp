// `mixlab fit` end to end: the JSON contract (apps/fit_output.h), the --out folder, and one error
// line with exit code 2 for every kind of bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <numeric>

#include <nlohmann/json.hpp>

#include "appkit/csv_column.h"
#include "cli_runner.h"

using Catch::Matchers::Contains;
using mixlab::test::data_file;
using mixlab::test::line_count;
using mixlab::test::run_mixlab;
using mixlab::test::ScratchDir;

namespace {
// Built with append rather than "'" + ...: GCC 12 warns falsely (-Wrestrict, GCC bug 105329) on
// a literal + std::string&& in a static initialiser.
std::string quoted_path(const std::string& path) {
  std::string q = "'";
  q.append(path).append("'");
  return q;
}
const std::string kGlass =
    quoted_path(data_file("reference-datasets/glass_fibre_1p5cm_smith_naylor.csv").string());
}  // namespace

TEST_CASE("fit --json prints one document with the fit schema", "[cli][fit]") {
  ScratchDir dir;
  const auto r = run_mixlab(
      "fit " + kGlass + " --column strength --dist normal,weibull,gamma,lognormal --json",
      dir.path());
  REQUIRE(r.exit_code == 0);
  const auto doc =
      nlohmann::json::parse(r.out);  // throws if stdout is not exactly one JSON document
  REQUIRE(doc["n"] == 63);
  REQUIRE(doc["column"] == "strength");
  REQUIRE(doc["fits"].size() == 4);
  REQUIRE(doc["ranking"].size() == 4);
  REQUIRE(doc["ranked_by"] == "aic");
  for (const auto& f : doc["fits"]) {
    for (const char* key : {"distribution", "parameters", "std_errors", "loglik", "aic", "bic",
                            "chi_square", "ks", "cvm", "ad"})
      REQUIRE(f.contains(key));
    for (const char* key :
         {"binning", "cells", "statistic", "df", "p_value", "critical_value", "rejected"})
      REQUIRE(f["chi_square"].contains(key));
    double observed = 0.0;
    for (const auto& c : f["chi_square"]["cells"]) observed += c["observed"].get<double>();
    REQUIRE(observed == 63.0);  // every value falls in exactly one cell
  }
}

TEST_CASE("fit reports the normal MLE with the sd divided by n", "[cli][fit]") {
  // Closed form: mean = sum x / n, sd = sqrt(sum (x - mean)^2 / n) (the MLE, not the n - 1 sample
  // sd).
  const auto data =
      mixlab::apps::read_csv_column(
          data_file("reference-datasets/glass_fibre_1p5cm_smith_naylor.csv"), "strength")
          .values;
  const double n = static_cast<double>(data.size());
  const double mean = std::accumulate(data.begin(), data.end(), 0.0) / n;
  double ss = 0.0;
  for (double x : data) ss += (x - mean) * (x - mean);
  ScratchDir dir;
  const auto r =
      run_mixlab("fit " + kGlass + " --column strength --dist normal --json", dir.path());
  REQUIRE(r.exit_code == 0);
  const auto p = nlohmann::json::parse(r.out)["fits"][0]["parameters"];
  REQUIRE_THAT(p["mean"].get<double>(), Catch::Matchers::WithinRel(mean, 1e-12));
  REQUIRE_THAT(p["sd"].get<double>(), Catch::Matchers::WithinRel(std::sqrt(ss / n), 1e-12));
}

TEST_CASE("fit skips positive-support families on data with values <= 0 and says why",
          "[cli][fit]") {
  ScratchDir dir;
  const auto f = dir.write("d.csv", "x\n-1.5\n0.3\n2.2\n1.1\n0.7\n3.9\n2.5\n1.8\n");
  const auto r = run_mixlab("fit d.csv --column x --json", dir.path());
  REQUIRE(r.exit_code == 0);
  const auto doc = nlohmann::json::parse(r.out);
  bool lognormal_skipped = false;
  for (const auto& s : doc["skipped"])
    if (s["distribution"] == "lognormal")
      lognormal_skipped = !s["reason"].get<std::string>().empty();
  REQUIRE(lognormal_skipped);
  for (const auto& fit : doc["fits"]) REQUIRE(fit["distribution"] != "weibull");
}

TEST_CASE("fit --group fits each group in one call", "[cli][fit]") {
  ScratchDir dir;
  dir.write("g.csv", "source,s\nA,10\nA,12\nA,9\nA,14\nB,30\nB,28\nB,35\nB,31\n");
  const auto r = run_mixlab("fit g.csv --column s --group source --dist normal --json", dir.path());
  REQUIRE(r.exit_code == 0);
  const auto doc = nlohmann::json::parse(r.out);
  REQUIRE(doc["groups"].size() == 2);
  REQUIRE(doc["groups"][0]["group"] == "A");
  REQUIRE(doc["groups"][1]["n"] == 4);
  // normal MLE mean of group B = (30 + 28 + 35 + 31) / 4
  REQUIRE_THAT(doc["groups"][1]["fits"][0]["parameters"]["mean"].get<double>(),
               Catch::Matchers::WithinRel(31.0, 1e-12));
}

TEST_CASE("fit --out writes fit.json, cells.csv, run.json and four figures as SVG and PNG",
          "[cli][fit]") {
  ScratchDir dir;
  const auto r = run_mixlab("fit " + kGlass + " --column strength --dist normal,weibull --out res",
                            dir.path());
  REQUIRE(r.exit_code == 0);
  for (const char* f : {"fit.json", "cells.csv", "run.json", "histogram.svg", "histogram.png",
                        "cdf.svg", "cdf.png", "pp.svg", "pp.png", "qq.svg", "qq.png"}) {
    CAPTURE(f);
    REQUIRE(std::filesystem::file_size(dir.path() / "res" / f) > 0);
  }
  for (const auto& e : std::filesystem::directory_iterator(dir.path() / "res"))
    REQUIRE(e.path().filename().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("bad fit input is one error line and exit code 2", "[cli][fit]") {
  ScratchDir dir;
  dir.write("empty.csv", "");
  dir.write("header.csv", "x\n");
  dir.write("text.csv", "x\n1\n2\nabc\n");
  dir.write("two.csv", "x\n1\n2\n");
  dir.write("flat.csv", "x\n5\n5\n5\n5\n");
  dir.write("hole.csv", "x,y\n1,1\n,2\n3,3\n4,4\n");
  struct Case {
    const char* args;
    const char* message;
  };
  const auto c = GENERATE(values<Case>({
      {"fit missing.csv --column x", "missing.csv: no such file"},
      {"fit empty.csv --column x", "empty"},
      {"fit header.csv --column x", "no values"},
      {"fit two.csv --column y", "no column 'y'; the columns are: x"},
      {"fit text.csv --column x", "text.csv:4: column 'x': 'abc'"},
      {"fit two.csv --column x", "at least 3"},
      {"fit flat.csv --column x", "zero variance"},
      {"fit hole.csv --column x", "hole.csv:3: column 'x' has an empty cell"},
      {"fit two.csv --column x --dist nomal", "nomal"},
      {"fit two.csv --column x --binning fancy", "fancy"},
      {"fit two.csv --column x --rank-by best", "best"},
      {"fit two.csv --column x --alpha 2", "alpha"},
      {"fit two.csv", "--column"},
  }));
  CAPTURE(c.args);
  const auto r = run_mixlab(c.args, dir.path());
  CAPTURE(r.err);
  REQUIRE(r.exit_code == 2);
  REQUIRE(r.out.empty());
  REQUIRE(line_count(r.err) == 1);
  REQUIRE_THAT(r.err, Contains(c.message));
}

TEST_CASE("fit --skip-missing drops empty cells and says how many", "[cli][fit]") {
  ScratchDir dir;
  dir.write("hole.csv", "x,y\n1,1\n,2\n3,3\n4,4\n7,1\n");
  const auto r =
      run_mixlab("fit hole.csv --column x --dist normal --skip-missing --json", dir.path());
  REQUIRE(r.exit_code == 0);
  const auto doc = nlohmann::json::parse(r.out);
  REQUIRE(doc["n"] == 4);
  REQUIRE(doc["skipped_missing_rows"] == 1);
}

TEST_CASE("fit --group --out writes one folder per group, never outside --out", "[cli][fit]") {
  ScratchDir dir;
  dir.write("g.csv",
            "source,s\n../up,10\n../up,12\n../up,9\n../up,14\nB/C,30\nB/C,28\nB/C,35\nB/C,31\n");
  const auto r =
      run_mixlab("fit g.csv --column s --group source --dist normal --out res", dir.path());
  REQUIRE(r.exit_code == 0);
  REQUIRE(std::filesystem::exists(dir.path() / "res" / ".._up" / "fit.json"));
  REQUIRE(std::filesystem::exists(dir.path() / "res" / "B_C" / "fit.json"));
  REQUIRE_FALSE(std::filesystem::exists(dir.path() / "up"));
}
