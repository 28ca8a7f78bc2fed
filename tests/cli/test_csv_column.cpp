// read_csv_column: the CSV edge of every subcommand. Each bad input is one std::invalid_argument
// whose message names the file and, where there is one, the line and the column.
#include <catch2/catch.hpp>

#include "appkit/csv_column.h"
#include "cli_runner.h"

using Catch::Matchers::Contains;
using mixlab::apps::CsvColumnOptions;
using mixlab::apps::read_csv_column;
using mixlab::test::ScratchDir;

TEST_CASE("a named column is read past comments, blank lines and other columns", "[cli][csv]") {
  ScratchDir dir;
  const auto f = dir.write(
      "d.csv", "# lab sheet\nid,strength_N,source\n\n1, 12.5 ,A\n# note\n2,7,B\n3,1e2,A\n");
  const auto col = read_csv_column(f, "strength_N");
  REQUIRE(col.values == std::vector<double>{12.5, 7.0, 100.0});
}

TEST_CASE("a group column is read beside the values", "[cli][csv]") {
  ScratchDir dir;
  const auto f = dir.write("d.csv", "strength_N,source\n1,A\n2,B\n3,A\n");
  CsvColumnOptions o;
  o.group_column = "source";
  const auto col = read_csv_column(f, "strength_N", o);
  REQUIRE(col.groups == std::vector<std::string>{"A", "B", "A"});
}

TEST_CASE("bad CSV input is one error naming the file, line and column", "[cli][csv]") {
  ScratchDir dir;
  struct Case {
    const char* what;
    const char* content;
    const char* message;
  };
  const auto c = GENERATE(values<Case>({
      {"empty file", "", "empty"},
      {"header only", "x\n", "no values"},
      {"unknown column", "a,b\n1,2\n", "the columns are: a, b"},
      {"non-numeric cell", "x\n1\nabc\n", ":3: column 'x': 'abc' is not a finite number"},
      {"trailing garbage", "x\n1\n2.5kN\n", "'2.5kN' is not a finite number"},
      {"NaN", "x\n1\nnan\n", "'nan' is not a finite number"},
      {"infinity", "x\n1\ninf\n", "'inf' is not a finite number"},
      {"decimal comma", "x\n1\n\"1,5\"\n", "'1,5' is not a finite number"},
      {"empty cell", "x,y\n1,2\n,3\n", ":3: column 'x' has an empty cell"},
  }));
  CAPTURE(c.what);
  const auto f = dir.write("bad.csv", c.content);
  REQUIRE_THROWS_AS(read_csv_column(f, "x"), std::invalid_argument);
  REQUIRE_THROWS_WITH(read_csv_column(f, "x"), Contains(f.string()) && Contains(c.message));
}

TEST_CASE("a missing file is an error naming it", "[cli][csv]") {
  REQUIRE_THROWS_WITH(read_csv_column("/nonexistent/x.csv", "x"),
                      Contains("/nonexistent/x.csv: no such file"));
}

TEST_CASE("empty cells are dropped and counted with skip_missing", "[cli][csv]") {
  ScratchDir dir;
  const auto f = dir.write("d.csv", "x,y\n1,2\n,3\n4,5\n");
  CsvColumnOptions o;
  o.skip_missing = true;
  const auto col = read_csv_column(f, "x", o);
  REQUIRE(col.values == std::vector<double>{1.0, 4.0});
  REQUIRE(col.skipped_missing == 1);
}
