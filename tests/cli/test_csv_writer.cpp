// CsvWriter and csv_text (appkit/csv_text.h): the one way commands write their tables. Expected
// texts follow RFC 4180 (a cell with a comma, quote or line break is quoted, quotes doubled) and
// printf's %.Ng for csv_number.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "appkit/csv_text.h"

using mixlab::apps::csv_exact;
using mixlab::apps::csv_number;
using mixlab::apps::csv_text;
using mixlab::apps::CsvWriter;

TEST_CASE("a table is its header line and one line per row, each ending in a line feed",
          "[cli][csv]") {
  CsvWriter w({"run", "step", "load_N"});
  w.cells("unbreakable", 40, csv_number(1234.56789012, 9));
  w.cells("breakable", std::size_t{80}, csv_number(0.5, 9));
  CHECK(w.rows() == 2);
  CHECK(w.text() == "run,step,load_N\nunbreakable,40,1234.56789\nbreakable,80,0.5\n");
}

TEST_CASE("a cell with a comma, a quote or a line break is quoted with its quotes doubled",
          "[cli][csv]") {
  CHECK(csv_text({"a", "b"}, {{"x,y", "say \"hi\""}, {"two\nlines", "plain"}}) ==
        "a,b\n\"x,y\",\"say \"\"hi\"\"\"\n\"two\nlines\",plain\n");
}

TEST_CASE("numbers are written with the stated digits or as the shortest exact text",
          "[cli][csv]") {
  // %.9g and %.17g of 0.1 (the double nearest 0.1 is 0.1000000000000000055511151231257827).
  CHECK(csv_number(0.1, 9) == "0.1");
  CHECK(csv_number(0.1, 17) == "0.10000000000000001");
  CHECK(csv_exact(0.1) == "0.1");
  CHECK(csv_exact(1.0 / 3.0) == "0.3333333333333333");
  CHECK(csv_number(-std::numeric_limits<double>::infinity(), 17) == "-inf");
}

TEST_CASE("a row of another width than the header is refused", "[cli][csv]") {
  CsvWriter w({"a", "b"});
  CHECK_THROWS_AS(w.cells("1"), std::logic_error);
  CHECK_THROWS_AS(w.row({"1", "2", "3"}), std::logic_error);
  CHECK(w.rows() == 0);
  CHECK_THROWS_AS(CsvWriter({}), std::invalid_argument);
}
