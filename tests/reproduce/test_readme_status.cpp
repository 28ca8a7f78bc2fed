// The README's reproduction table is checked against the report.json of the last full run kept
// in docs/reproduce/report.json: every section listed once with its verdict, and the pixel size.
#include <catch2/catch.hpp>

#include <map>
#include <regex>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

using mixlab::test::read_file;

TEST_CASE("the README's reproduction table has every section of the kept report with its verdict",
          "[reproduce]") {
  const auto report = nlohmann::json::parse(read_file(MIXLAB_SOURCE "/docs/reproduce/report.json"));
  const std::string readme = read_file(MIXLAB_SOURCE "/README.md");
  // Rows of the form "| `table_3_3` | partly | ... |".
  std::map<std::string, std::string> listed;
  const std::regex row(R"(\n\| `([a-z0-9_]+)` \| (reproduced|partly|not_reproduced|not_run) \|)");
  for (auto it = std::sregex_iterator(readme.begin(), readme.end(), row);
       it != std::sregex_iterator(); ++it) {
    INFO("listed twice: " << (*it)[1]);
    CHECK(listed.emplace((*it)[1], (*it)[2]).second);
  }
  REQUIRE(report["items"].size() > 0);
  CHECK(listed.size() == report["items"].size());
  for (const auto& item : report["items"]) {
    const std::string id = item["id"];
    INFO(id);
    REQUIRE(listed.count(id) == 1);
    CHECK(listed.at(id) == item["verdict"].get<std::string>());
  }
  const std::string pixel =
      fmt::format("`mixlab reproduce --pixel-mm {}`", report["pixel_mm"].get<double>());
  CHECK(readme.find(pixel) != std::string::npos);
}
