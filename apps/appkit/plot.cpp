#include "appkit/plot.h"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <fmt/core.h>

#include "appkit/atomic_file.h"

namespace mixlab::apps {
namespace {

// gnuplot strings are double-quoted; escape what would end or break them.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

void check(const Figure& figure) {
  if (figure.series.empty()) throw std::invalid_argument("figure '" + figure.title + "' has no series");
  for (const auto& s : figure.series) {
    if (s.x.size() != s.y.size())
      throw std::invalid_argument(fmt::format("figure '{}', series '{}': {} x values but {} y values",
                                              figure.title, s.title, s.x.size(), s.y.size()));
    if (s.style == SeriesStyle::band && s.y_low.size() != s.y.size())
      throw std::invalid_argument(fmt::format("figure '{}', band '{}': y_low has {} values, y has {}",
                                              figure.title, s.title, s.y_low.size(), s.y.size()));
  }
}

std::string range(const std::optional<double>& lo, const std::optional<double>& hi) {
  return fmt::format("[{}:{}]", lo ? fmt::format("{:.17g}", *lo) : "*",
                     hi ? fmt::format("{:.17g}", *hi) : "*");
}

// gnuplot autoscales an axis to the data; when every value is the same (a blend sweep whose
// strengths all equal the 0 % one) it prints "Warning: empty y range [v:v]" on stderr and widens
// the axis itself. Such an axis gets an explicit range around the value instead: +-5 % of it
// (+-1 at 0), or v / 1.1 ... v x 1.1 on a log axis. Given bounds and varying data are left as they are.
std::string axis_range(const std::optional<double>& lo, const std::optional<double>& hi,
                       const std::vector<double>& values, bool log) {
  if (lo || hi) return range(lo, hi);
  double mn = std::numeric_limits<double>::infinity(), mx = -mn;
  for (double v : values) {
    if (!std::isfinite(v) || (log && !(v > 0.0))) continue;
    mn = std::min(mn, v), mx = std::max(mx, v);
  }
  if (!(mn == mx)) return range(lo, hi);  // no value, or values that differ: gnuplot's autoscale
  if (log) return range(mn / 1.1, mn * 1.1);
  const double d = mn == 0.0 ? 1.0 : 0.05 * std::abs(mn);
  return range(mn - d, mn + d);
}

// The plotted values of each axis: the points whose x and y are both finite (the others are gaps).
void plotted_values(const Figure& figure, std::vector<double>& xs, std::vector<double>& ys) {
  for (const Series& s : figure.series)
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      xs.push_back(s.x[k]);
      ys.push_back(s.y[k]);
      if (s.style == SeriesStyle::band) ys.push_back(s.y_low[k]);
    }
}

}  // namespace

Series make_series(std::string title, SeriesStyle style) {
  Series s;
  s.title = std::move(title);
  s.style = style;
  return s;
}

Figure make_figure(std::string title, std::string x_label, std::string y_label) {
  Figure f;
  f.title = std::move(title);
  f.x_label = std::move(x_label);
  f.y_label = std::move(y_label);
  return f;
}

std::string gnuplot_script(const Figure& figure, const std::string& terminal,
                           const std::filesystem::path& output) {
  check(figure);
  std::ostringstream g;
  if (terminal == "svg") {
    g << fmt::format("set terminal svg size {},{} dynamic noenhanced font 'Helvetica,13' background '#ffffff'\n",
                     figure.width_px, figure.height_px);
  } else if (terminal == "png") {
    g << fmt::format("set terminal pngcairo size {},{} noenhanced font 'Helvetica,11' background '#ffffff'\n",
                     figure.width_px, figure.height_px);
  } else {
    throw std::invalid_argument("gnuplot terminal '" + terminal + "' is not svg or png");
  }
  g << "set output " << quoted(output.string()) << "\n";
  g << "set encoding utf8\nset grid lc rgb '#dddddd'\nset key top left box opaque\n";
  g << "set title " << quoted(figure.title) << "\n";
  g << "set xlabel " << quoted(figure.x_label) << "\n";
  g << "set ylabel " << quoted(figure.y_label) << "\n";
  if (figure.log_x) g << "set logscale x\n";
  if (figure.log_y) g << "set logscale y\n";
  std::vector<double> xs, ys;
  plotted_values(figure, xs, ys);
  g << "set xrange " << axis_range(figure.x_min, figure.x_max, xs, figure.log_x) << "\n";
  if (!figure.x_tic_labels.empty()) {
    g << "set xtics (";
    for (std::size_t i = 0; i < figure.x_tic_labels.size(); ++i)
      g << (i ? ", " : "") << quoted(figure.x_tic_labels[i].second) << " "
        << figure.x_tic_labels[i].first;
    g << ")\n";
  }
  g << "set yrange " << axis_range(figure.y_min, figure.y_max, ys, figure.log_y) << "\n";
  g << "set style fill solid 0.35 border -1\n";

  // Data blocks first, then one plot command referencing them.
  for (std::size_t i = 0; i < figure.series.size(); ++i) {
    const Series& s = figure.series[i];
    g << "$d" << i << " << EOD\n";
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) {
        g << "\n";  // a gap, never a made-up value
        continue;
      }
      if (s.style == SeriesStyle::band)
        g << fmt::format("{:.17g} {:.17g} {:.17g}\n", s.x[k], s.y_low[k], s.y[k]);
      else
        g << fmt::format("{:.17g} {:.17g}\n", s.x[k], s.y[k]);
    }
    g << "EOD\n";
  }
  g << "plot ";
  bool first = true;
  for (std::size_t i = 0; i < figure.series.size(); ++i) {
    const Series& s = figure.series[i];
    if (!first) g << ", \\\n     ";
    first = false;
    const std::string color = s.color.empty() ? "" : " lc rgb " + quoted(s.color);
    const std::string title = s.title.empty() ? " notitle" : " title " + quoted(s.title);
    switch (s.style) {
      case SeriesStyle::line:
        g << "$d" << i << " using 1:2 with lines lw " << s.line_width << color << title;
        break;
      case SeriesStyle::points:
        g << "$d" << i << " using 1:2 with points pt 7 ps 0.6" << color << title;
        break;
      case SeriesStyle::steps:
        g << "$d" << i << " using 1:2 with steps lw " << s.line_width << color << title;
        break;
      case SeriesStyle::boxes:
        g << "$d" << i << fmt::format(" using 1:2:({:.17g}) with boxes", s.box_width) << color << title;
        break;
      case SeriesStyle::band:
        g << "$d" << i << " using 1:2:3 with filledcurves fs transparent solid 0.25 noborder" << color
          << title;
        break;
    }
  }
  if (figure.identity_line) g << ", \\\n     x with lines dt 2 lc rgb '#888888' title 'y = x'";
  g << "\nunset output\n";
  return g.str();
}

void render_figure(const Figure& figure, const std::filesystem::path& stem) {
  for (const std::string terminal : {"svg", "png"}) {
    std::filesystem::path target = stem;
    target += "." + terminal;
    std::error_code ec;
    if (!target.parent_path().empty()) std::filesystem::create_directories(target.parent_path(), ec);
    const std::filesystem::path tmp = temporary_sibling(target);
    const std::string script = gnuplot_script(figure, terminal, tmp);
    FILE* pipe = ::popen("gnuplot 1>&2", "w");  // gnuplot messages go to our stderr, never stdout
    if (!pipe) throw std::runtime_error("cannot start gnuplot (is gnuplot-nox installed?)");
    std::fwrite(script.data(), 1, script.size(), pipe);
    const int status = ::pclose(pipe);
    if (status != 0 || !std::filesystem::exists(tmp)) {
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(fmt::format(
          "{}: gnuplot failed (exit status {}); is gnuplot-nox installed?", target.string(),
          WIFEXITED(status) ? WEXITSTATUS(status) : -1));
    }
    commit_file(tmp, target);
  }
}

}  // namespace mixlab::apps
