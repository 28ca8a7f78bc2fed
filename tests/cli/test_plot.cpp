// apps/appkit/plot.h: the gnuplot script of a figure (no gnuplot needed to test the script).
#include <catch2/catch.hpp>

#include "appkit/plot.h"

using mixlab::apps::Figure;
using mixlab::apps::gnuplot_script;
using mixlab::apps::make_figure;
using mixlab::apps::make_series;
using mixlab::apps::SeriesStyle;

namespace {

Figure two_points() {
  Figure f = make_figure("strength by mixture", "mixture", "IDT strength (kPa)");
  auto s = make_series("model", SeriesStyle::points);
  s.x = {1.0, 2.0};
  s.y = {500.0, 45.0};
  f.series = {s};
  return f;
}

}  // namespace

TEST_CASE("a categorical x axis names each category at its position in the script", "[cli]") {
  Figure f = two_points();
  f.x_tic_labels = {{1.0, "superpave-c"}, {2.0, "pfc \"open\""}};
  const std::string g = gnuplot_script(f, "svg", "out.svg");
  // gnuplot's tic list syntax: set xtics ("label" pos, ...); the quote in a label is escaped.
  CHECK_THAT(g, Catch::Contains("set xtics (\"superpave-c\" 1, \"pfc \\\"open\\\"\" 2)\n"));
}

TEST_CASE("without tic labels the script leaves the x tics to gnuplot", "[cli]") {
  const std::string g = gnuplot_script(two_points(), "svg", "out.svg");
  CHECK_THAT(g, !Catch::Contains("set xtics ("));
}

TEST_CASE("an axis whose values are all the same gets an explicit range around them", "[cli]") {
  // gnuplot would warn "empty y range [1:1]" on stderr (blend's segregation figure when no blend
  // changes the strength) and pick a range itself; plot.cpp sets +-5 % of the value, +-1 at 0.
  Figure f = two_points();
  f.series[0].y = {1.0, 1.0};
  std::string g = gnuplot_script(f, "svg", "out.svg");
  CHECK_THAT(g, Catch::Contains("set yrange [0.94999999999999996:1.05]\n"));
  CHECK_THAT(g, Catch::Contains("set xrange [*:*]\n"));  // x varies: gnuplot's autoscale
  f.series[0].y = {0.0, 0.0};
  g = gnuplot_script(f, "svg", "out.svg");
  CHECK_THAT(g, Catch::Contains("set yrange [-1:1]\n"));
  f.log_y = true;
  f.series[0].y = {10.0, 10.0};
  g = gnuplot_script(f, "svg", "out.svg");
  CHECK_THAT(g, Catch::Contains("set yrange [9.0909090909090899:11]\n"));
  // Bounds the figure gives are kept.
  f.y_min = 5.0;
  g = gnuplot_script(f, "svg", "out.svg");
  CHECK_THAT(g, Catch::Contains("set yrange [5:*]\n"));
  // Varying values are left to gnuplot.
  g = gnuplot_script(two_points(), "svg", "out.svg");
  CHECK_THAT(g, Catch::Contains("set yrange [*:*]\n"));
}
