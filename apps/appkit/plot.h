#pragma once
// Figures for reports and --out folders, drawn by gnuplot (Debian's gnuplot-nox): each Figure is
// written as STEM.svg (inline-able in HTML) and STEM.png, both atomically. The figure is described
// here as data; gnuplot only renders it, so every number in a figure comes from our own code.
// Text is drawn literally (gnuplot's 'noenhanced' mode): x_(i) stays x_(i), no sub/superscripts.
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mixlab::apps {

enum class SeriesStyle {
  line,    // connected line
  points,  // markers only
  steps,   // empirical CDF style (horizontal then vertical)
  boxes,   // histogram bars: x = bin centre, y = height, width from Series::box_width
  band,    // filled band between y_low and y (x ascending), e.g. a 5-95 % band
};

struct Series {
  std::string title;  // legend entry; empty = no legend entry
  SeriesStyle style = SeriesStyle::line;
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> y_low;  // band only
  double box_width = 0.0;     // boxes only (data units)
  std::string color;          // e.g. "#1f77b4"; empty = gnuplot's default cycle
  double line_width = 2.0;
};

struct Figure {
  std::string title;
  std::string x_label;  // include the unit, e.g. "strength (N)"
  std::string y_label;
  std::vector<Series> series;
  bool log_x = false;
  bool log_y = false;
  std::optional<double> x_min, x_max, y_min, y_max;
  // A categorical x axis: a named tic at each position (e.g. mixtures at 1, 2, ...); empty = the
  // numeric tics gnuplot chooses.
  std::vector<std::pair<double, std::string>> x_tic_labels;
  bool identity_line = false;  // draw y = x (P-P and Q-Q plots)
  int width_px = 800;
  int height_px = 560;
};

/// A series or figure with the given labels and everything else at its default.
Series make_series(std::string title, SeriesStyle style);
Figure make_figure(std::string title, std::string x_label, std::string y_label);

/// Writes STEM.svg and STEM.png (STEM is a path without extension). gnuplot reads its script from
/// a temporary file and writes its messages to a temporary log, so nothing of it reaches stdout
/// or stderr. Throws std::runtime_error in one line naming the figure, its file and gnuplot's
/// first message if gnuplot is missing or fails, std::invalid_argument for an empty figure or a
/// series whose x and y lengths differ.
void render_figure(const Figure& figure, const std::filesystem::path& stem);

/// The gnuplot script for a figure and terminal ("svg" or "png"), for tests and debugging.
std::string gnuplot_script(const Figure& figure, const std::string& terminal,
                           const std::filesystem::path& output);

}  // namespace mixlab::apps
