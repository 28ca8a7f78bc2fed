// The KEY=VALUE, number-list and lattice-spec parsers of apps/appkit that every command reads its
// option text through: each mistake is one std::invalid_argument that starts with the option.
#include <catch2/catch.hpp>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "appkit/key_values.h"
#include "appkit/lattice_spec.h"
#include "appkit/number_list.h"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using mixlab::apps::KeyValues;
using mixlab::apps::parse_key_value;
using mixlab::apps::parse_key_values;
using mixlab::apps::parse_lattice_spec;
using mixlab::apps::parse_number_list;
using mixlab::apps::parse_number_steps;

namespace {

const std::vector<std::string> kAbcd{"a", "b", "c", "d"};

}  // namespace

TEST_CASE("a KEY=VALUE list keeps its pairs in the order typed", "[cli][key_values]") {
  const KeyValues kv = parse_key_values("--force-pdf", "d=4,b=2,a=1", kAbcd);
  REQUIRE(kv.cells().size() == 3);
  CHECK(kv.cells()[0].key == "d");
  CHECK(kv.cells()[1].key == "b");
  CHECK(kv.cells()[2].key == "a");
  CHECK(kv.cells()[2].value == "1");
  CHECK(kv.number("b") == 2.0);
  CHECK(kv.has("a"));
  CHECK_FALSE(kv.has("c"));
  CHECK(kv.number_or("c", 7.5) == 7.5);
  CHECK(kv.text_or("c", "none") == "none");
}

TEST_CASE("a value may hold '=' and ':' after the first '='", "[cli][key_values]") {
  const KeyValues kv = parse_key_values("--specimen image", "file=a=b:c.png", {"file"});
  CHECK(kv.text("file") == "a=b:c.png");
}

TEST_CASE("a repeated key is refused naming the option and the key", "[cli][key_values]") {
  CHECK_THROWS_MATCHES(parse_key_values("--force-pdf", "a=1,b=2,a=3", kAbcd), std::invalid_argument,
                       Catch::Matchers::Message("--force-pdf: key 'a' is given twice in "
                                                "'a=1,b=2,a=3'"));
}

TEST_CASE("an unknown key is refused with the allowed names listed", "[cli][key_values]") {
  CHECK_THROWS_WITH(
      parse_key_values("--force-pdf", "a=1,e=2", kAbcd),
      StartsWith("--force-pdf: unknown key 'e'") && Contains("allowed keys: a, b, c, d"));
}

TEST_CASE("a cell without '=' or with an empty key is refused as not KEY=VALUE",
          "[cli][key_values]") {
  for (const std::string text : {"a=1,b", "=1", "a=1,", "", "a=1,,b=2"}) {
    CAPTURE(text);
    CHECK_THROWS_WITH(parse_key_values("--strength normal", text, kAbcd),
                      StartsWith("--strength normal: '") && Contains("is not KEY=VALUE"));
  }
}

TEST_CASE("a value that is not one finite number is refused when read as a number",
          "[cli][key_values]") {
  for (const std::string value : {"nan", "inf", "-inf", "1e999", "12a", "", "1,5"}) {
    CAPTURE(value);
    const KeyValues kv("--force-pdf", "a=" + value, {{"a", value}});
    CHECK_THROWS_WITH(kv.number("a"),
                      StartsWith("--force-pdf: a is '") && Contains("but must be a finite number"));
  }
}

TEST_CASE("a missing key is refused naming it when its value is asked for", "[cli][key_values]") {
  const KeyValues kv = parse_key_values("--force-pdf", "a=1", kAbcd);
  CHECK_THROWS_WITH(kv.number("b"), "--force-pdf: b is missing in 'a=1'");
}

TEST_CASE("one cell without '=' is taken as the positional value when one is allowed",
          "[cli][key_values]") {
  std::string file;
  const KeyValues kv =
      parse_key_values("--specimen image", "slice.png,pixel_mm=0.5", {"pixel_mm"}, &file);
  CHECK(file == "slice.png");
  CHECK(kv.number("pixel_mm") == 0.5);
  std::string second;
  CHECK_THROWS_WITH(parse_key_values("--specimen image", "a.png,b.png", {"pixel_mm"}, &second),
                    Contains("'b.png' is not KEY=VALUE"));
}

TEST_CASE("a single LABEL=VALUE pair is split at its first '='", "[cli][key_values]") {
  const auto pair = parse_key_value("--mixture", "pfc=synthetic:gradation=g.csv", "LABEL=SPECIMEN");
  CHECK(pair.key == "pfc");
  CHECK(pair.value == "synthetic:gradation=g.csv");
  CHECK_THROWS_WITH(parse_key_value("--mixture", "=x", "LABEL=SPECIMEN"),
                    "--mixture: '=x' is not LABEL=SPECIMEN");
}

TEST_CASE("a number list keeps its order and refuses any cell that is not a finite number",
          "[cli][number_list]") {
  CHECK(parse_number_list("--levels", "0.5,0.1,0.9") == std::vector<double>{0.5, 0.1, 0.9});
  for (const std::string text : {"10,abc", "10,", "", "nan", "1,inf", "2e999"}) {
    CAPTURE(text);
    CHECK_THROWS_WITH(parse_number_list("--rate-study", text),
                      StartsWith("--rate-study: '") && Contains("is not a finite number"));
  }
}

TEST_CASE("FROM:TO:STEP gives the values from FROM to TO, its last one kept",
          "[cli][number_list]") {
  CHECK(parse_number_steps("--percents", "0:100:25", 100) ==
        std::vector<double>{0, 25, 50, 75, 100});
  CHECK(parse_number_steps("--fbar", "0.1:0.3:0.1", 100).size() == 3);
  CHECK(parse_number_steps("--fbar", "20,40", 100) == std::vector<double>{20, 40});
}

TEST_CASE("FROM:TO:STEP is refused for a bad form, step or count before allocating",
          "[cli][number_list]") {
  CHECK_THROWS_WITH(parse_number_steps("--fbar", "1:2", 100), Contains("is not FROM:TO:STEP"));
  CHECK_THROWS_WITH(parse_number_steps("--fbar", "1:2:3:4", 100), Contains("is not FROM:TO:STEP"));
  CHECK_THROWS_WITH(parse_number_steps("--fbar", "10:100:0", 100), Contains("needs STEP > 0"));
  CHECK_THROWS_WITH(parse_number_steps("--fbar", "100:10:5", 100), Contains("TO >= FROM"));
  CHECK_THROWS_WITH(parse_number_steps("--fbar", "1:nan:1", 100),
                    Contains("'nan' is not a finite number"));
  CHECK_THROWS_WITH(parse_number_steps("--fbar", "1:1e9:1e-3", 1000000),
                    Contains("values (limit 1000000)"));
  CHECK_THROWS_WITH(parse_number_steps("--fbar", "0:1e10:1e-300", 1000000),
                    Contains("(limit 1000000)"));
}

TEST_CASE("a lattice text becomes the engine's lattice, spacing in metres", "[cli][lattice]") {
  const auto spec = parse_lattice_spec("--specimen", "lattice:nx=20,ny=12,pixel_mm=0.5");
  CHECK(spec.nx == 20);
  CHECK(spec.ny == 12);
  CHECK(spec.spacing == 0.5 * 1e-3);
  CHECK(spec.phase == mixlab::dem::Phase::matrix);
  const auto agg =
      parse_lattice_spec("--specimen", "lattice:phase=aggregate,pixel_mm=1,ny=2,nx=2.0");
  CHECK(agg.phase == mixlab::dem::Phase::aggregate);
  CHECK(agg.nx == 2);
}

TEST_CASE("a lattice text with a bad key, count, pixel or phase is refused naming it",
          "[cli][lattice]") {
  struct Case {
    const char* text;
    const char* mention;
  };
  const auto c = GENERATE(values<Case>({
      {"uniform:pixel_mm=1", "is not lattice:nx=N"},
      {"lattice:nx=10,nx=12,ny=10,pixel_mm=1", "key 'nx' is given twice"},
      {"lattice:nx=10,ny=10,pixel_mm=1,nz=3", "unknown key 'nz'"},
      {"lattice:nx=10,ny=10", "pixel_mm is missing"},
      {"lattice:nx=10,ny,pixel_mm=1", "'ny' is not KEY=VALUE"},
      {"lattice:nx=1,ny=10,pixel_mm=1", "nx is '1', but must be a whole number in 2..100000"},
      {"lattice:nx=10,ny=100001,pixel_mm=1", "ny is '100001'"},
      {"lattice:nx=10.5,ny=10,pixel_mm=1", "nx is '10.5'"},
      {"lattice:nx=1e12,ny=10,pixel_mm=1", "nx is '1e12'"},
      {"lattice:nx=nan,ny=10,pixel_mm=1", "nx is 'nan', but must be a finite number"},
      {"lattice:nx=10,ny=10,pixel_mm=0", "pixel_mm is 0"},
      {"lattice:nx=10,ny=10,pixel_mm=inf", "pixel_mm is 'inf'"},
      {"lattice:nx=10,ny=10,pixel_mm=1,phase=void", "phase is 'void'"},
      {"lattice:nx=100000,ny=100000,pixel_mm=1", "cap"},
  }));
  CAPTURE(c.text);
  CHECK_THROWS_AS(parse_lattice_spec("--specimen", c.text), std::invalid_argument);
  CHECK_THROWS_WITH(parse_lattice_spec("--specimen", c.text),
                    StartsWith("--specimen") && Contains(c.mention));
}
