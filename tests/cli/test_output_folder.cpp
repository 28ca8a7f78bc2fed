// apps/appkit/output_folder.h and apps/appkit/plot.h at the edges: an output folder checked before
// any work and cleaned up after a failed run, and figures whose gnuplot output stays off the
// terminal.
#include <catch2/catch.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "appkit/atomic_file.h"
#include "appkit/output_folder.h"
#include "appkit/plot.h"
#include "cli_runner.h"

namespace fs = std::filesystem;
using mixlab::apps::name_matches;
using mixlab::apps::OutputFolder;
using mixlab::apps::write_file_atomic;
using mixlab::test::ScratchDir;

TEST_CASE("an output folder below a regular file is refused naming the file", "[cli][io]") {
  ScratchDir dir;
  dir.write("plain", "x");
  CHECK_THROWS_AS(OutputFolder(dir.path() / "plain" / "out"), std::invalid_argument);
  CHECK_THROWS_WITH(OutputFolder(dir.path() / "plain" / "out"),
                    Catch::Contains("'" + (dir.path() / "plain").string() + "' is a file"));
  CHECK_THROWS_WITH(OutputFolder(dir.path() / "plain", "--out"),
                    Catch::Contains("it is a file, not a folder"));
}

TEST_CASE("a failed run removes what it wrote and the folders it created, and keeps the rest",
          "[cli][io]") {
  ScratchDir dir;
  const fs::path out = dir.path() / "a" / "b";
  try {
    OutputFolder folder(out);
    folder.keep_on_failure({"checkpoint-*"});
    write_file_atomic(out / "figure.svg", "<svg></svg>");
    write_file_atomic(out / "checkpoint-000000000100.bin", "state");
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  CHECK_FALSE(fs::exists(out / "figure.svg"));
  CHECK(fs::exists(out / "checkpoint-000000000100.bin"));  // kept for --resume, so b and a stay

  const fs::path fresh = dir.path() / "c" / "d";
  try {
    OutputFolder folder(fresh);
    write_file_atomic(fresh / "fit.json", "{}");
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  CHECK_FALSE(fs::exists(dir.path() / "c"));  // both folders it created are gone

  dir.write("e/notes.txt", "mine");
  try {
    OutputFolder folder(dir.path() / "e");
    write_file_atomic(dir.path() / "e" / "notes.txt", "overwritten");  // an entry it found: kept
    write_file_atomic(dir.path() / "e" / "new.csv", "x");
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error&) {
  }
  CHECK(fs::exists(dir.path() / "e" / "notes.txt"));
  CHECK_FALSE(fs::exists(dir.path() / "e" / "new.csv"));
}

TEST_CASE("a run that returns normally keeps its whole output folder", "[cli][io]") {
  ScratchDir dir;
  {
    OutputFolder folder(dir.path() / "out");
    write_file_atomic(dir.path() / "out" / "run.json", "{}");
  }
  CHECK(fs::exists(dir.path() / "out" / "run.json"));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path() / "out"))
    entries += e.is_regular_file() ? 1 : 0;
  CHECK(entries == 1);  // the probe file is gone
}

TEST_CASE("keep patterns match with '*' for any run of characters", "[cli][io]") {
  CHECK(name_matches("checkpoint-000000000100.bin", "checkpoint-*"));
  CHECK(name_matches("sweep.db-wal", "sweep.db*"));
  CHECK(name_matches("sweep.db", "sweep.db*"));
  CHECK(name_matches("a-b-c", "a*c"));
  CHECK_FALSE(name_matches(".checkpoint-1.bin.tmp-7", "checkpoint-*"));
  CHECK_FALSE(name_matches("fit.json", "checkpoint-*"));
}

TEST_CASE("a figure is written as a complete SVG and PNG with nothing left beside them",
          "[cli][io]") {
  ScratchDir dir;
  mixlab::apps::Figure f = mixlab::apps::make_figure("two points", "x", "y");
  mixlab::apps::Series s = mixlab::apps::make_series("s", mixlab::apps::SeriesStyle::line);
  s.x = {0.0, 1.0};
  s.y = {0.0, 2.0};
  f.series = {s};
  mixlab::apps::render_figure(f, dir.path() / "fig");
  const std::string svg = mixlab::test::read_file(dir.path() / "fig.svg");
  CHECK(svg.find("</svg>") != std::string::npos);
  const std::string png = mixlab::test::read_file(dir.path() / "fig.png");
  REQUIRE(png.size() > 12);
  CHECK(png.compare(png.size() - 8, 4, "IEND") == 0);  // RFC 2083: the last chunk is IEND
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) entries += e.is_regular_file() ? 1 : 0;
  CHECK(entries == 2);  // no script, log or temporary file left
}
