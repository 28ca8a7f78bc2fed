// Hostile CSV input to `fit` and `forcefit` (both read their column through
// apps/appkit/csv_column.h). Each bad file gets one clear error line and exit code 2 with nothing
// written; the inputs a spreadsheet produces legitimately (CRLF line ends, a UTF-8 byte-order mark,
// quoted numbers) are read as numbers.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "refusal.h"

using mixlab::test::require_clean_refusal;
using mixlab::test::run_mixlab;
using mixlab::test::ScratchDir;

namespace {

struct BadCsv {
  const char* name;     // what the row of the table in docs/reliability.md calls it
  std::string text;     // the file
  const char* mention;  // a piece of the expected error line
};

// Twelve values, enough for forcefit (which needs 10) and fit (3).
const char* const kValues = "1.5\n2.25\n3.0\n0.75\n1.25\n2.0\n2.5\n1.75\n0.5\n3.25\n1.0\n2.75\n";

std::string column_x(const std::string& rows) {
  return "x\n" + rows;
}

std::vector<BadCsv> bad_csv_table() {
  std::string binary;
  for (int i = 0; i < 4096; ++i) binary += static_cast<char>((i * 7919 + 13) % 256);  // all bytes
  return {
      {"semicolon delimiter", "x;y\n1;2\n3;4\n5;6\n7;8\n9;10\n11;12\n13;14\n15;16\n17;18\n19;20\n",
       "seems to use ';' or tabs"},
      {"thousands separator in a quoted cell", column_x(std::string(kValues) + "\"1,234\"\n"),
       "'1,234' is not a finite number"},
      {"NaN cell", column_x(std::string(kValues) + "NaN\n"), "'NaN' is not a finite number"},
      {"Inf cell", column_x(std::string(kValues) + "Inf\n"), "'Inf' is not a finite number"},
      {"-inf cell", column_x(std::string(kValues) + "-inf\n"), "'-inf' is not a finite number"},
      {"10 MB line", column_x(std::string(kValues) + std::string(10'000'000, '7') + "\n"),
       "(10000000 bytes)"},
      {"binary file", binary, "is not text"},
      {"UTF-16 file (Excel 'Unicode text')", std::string("\xFF\xFEx\0\n\0001\0\n\0", 10),
       "is not text"},
      {"duplicated column name", "x,y,x\n1,2,3\n4,5,6\n7,8,9\n", "names column 'x' twice"},
      {"empty file", "", "empty"},
      {"header only", "x\n", "has no values"},
      {"empty cell", "x,y\n1.5,a\n2.5,b\n,c\n3.5,d\n", "empty cell"},
      {"text in a number column", column_x(std::string(kValues) + "12a\n"),
       "'12a' is not a finite number"},
  };
}

}  // namespace

TEST_CASE("fit refuses every bad CSV of the table with one error line, exit 2 and no files",
          "[cli][reliability]") {
  const auto table = bad_csv_table();
  const auto& row = table[static_cast<std::size_t>(GENERATE(range(0, 13)))];
  CAPTURE(row.name);
  ScratchDir dir;
  const auto file = dir.write("data.csv", row.text);
  const auto r = run_mixlab("fit data.csv --column x --out out", dir.path());
  require_clean_refusal(r, dir.path() / "out", row.mention);
}

TEST_CASE("forcefit refuses every bad CSV of the table with one error line, exit 2 and no files",
          "[cli][reliability]") {
  const auto table = bad_csv_table();
  const auto& row = table[static_cast<std::size_t>(GENERATE(range(0, 13)))];
  CAPTURE(row.name);
  ScratchDir dir;
  dir.write("forces.csv", row.text);
  const auto r = run_mixlab("forcefit forces.csv --column x --out out", dir.path());
  require_clean_refusal(r, dir.path() / "out", row.mention);
}

TEST_CASE("the error for a 10 MB cell names its line and shows only the cell's start",
          "[cli][reliability]") {
  ScratchDir dir;
  dir.write("data.csv", column_x(std::string(kValues) + std::string(10'000'000, '7') + "\n"));
  const auto r = run_mixlab("fit data.csv --column x", dir.path());
  // Line 14: the header, twelve values, then the long cell.
  REQUIRE_THAT(r.err, Catch::Matchers::Contains("data.csv:14: column 'x': '777777"));
  REQUIRE(r.err.size() < 300);
}

namespace {

// fit --json --dist normal: the normal MLE of the values is the reference (mean = sum/n,
// sd = sqrt(sum (x - mean)^2 / n)); a file read correctly gives exactly those.
void require_normal_fit_of_values(const std::string& file_text, const std::vector<double>& values) {
  ScratchDir dir;
  dir.write("data.csv", file_text);
  const auto r = run_mixlab("fit data.csv --column x --dist normal --json", dir.path());
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  const auto fit = nlohmann::json::parse(r.out)["fits"][0]["parameters"];
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= static_cast<double>(values.size());
  double ss = 0.0;
  for (double v : values) ss += (v - mean) * (v - mean);
  // 1e-12: the closed form against the library's summation, a few ulps apart.
  REQUIRE_THAT(fit["mean"].get<double>(), Catch::Matchers::WithinRel(mean, 1e-12));
  REQUIRE_THAT(
      fit["sd"].get<double>(),
      Catch::Matchers::WithinRel(std::sqrt(ss / static_cast<double>(values.size())), 1e-12));
}

const std::vector<double> kFour{1.5, 2.5, 3.75, 4.0};

}  // namespace

TEST_CASE("fit reads a CSV with CRLF line ends (Windows spreadsheets)", "[cli][reliability]") {
  require_normal_fit_of_values("x,y\r\n1.5,a\r\n2.5,b\r\n3.75,c\r\n4,d\r\n", kFour);
}

TEST_CASE("fit reads a CSV that starts with a UTF-8 byte-order mark (Excel 'CSV UTF-8')",
          "[cli][reliability]") {
  require_normal_fit_of_values("\xEF\xBB\xBFx,y\n1.5,a\n2.5,b\n3.75,c\n4,d\n", kFour);
}

TEST_CASE("fit reads quoted numbers as numbers (the quotes are CSV syntax, not data)",
          "[cli][reliability]") {
  require_normal_fit_of_values("\"x\",\"y\"\n\"1.5\",a\n\"2.5\",b\n\"3.75\",\"c, d\"\n4,d\n",
                               kFour);
}

TEST_CASE("forcefit gives the same fit for a CSV with CRLF line ends as with LF",
          "[cli][reliability]") {
  // The glass-fibre strengths (63 positive values) as stand-in forces; --method mle converges on
  // them (the NLS histogram fit needs data shaped like g). The same values must give the same
  // coefficients to the last bit whatever the line ends.
  std::ifstream in(mixlab::test::data_file("reference-datasets/glass_fibre_1p5cm_smith_naylor.csv"),
                   std::ios::binary);
  const std::string lf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string crlf;
  for (const char c : lf) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  ScratchDir dir;
  dir.write("lf.csv", lf);
  dir.write("crlf.csv", crlf);
  const auto a = run_mixlab("forcefit lf.csv --column strength --method mle --json", dir.path());
  const auto b = run_mixlab("forcefit crlf.csv --column strength --method mle --json", dir.path());
  INFO("stderr: " << b.err);
  REQUIRE(a.exit_code == 0);
  REQUIRE(b.exit_code == 0);
  CHECK(nlohmann::json::parse(a.out)["force_pdf"] == nlohmann::json::parse(b.out)["force_pdf"]);
}
