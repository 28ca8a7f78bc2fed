#include "appkit/plot.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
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
  if (figure.series.empty())
    throw std::invalid_argument("figure '" + figure.title + "' has no series");
  for (const auto& s : figure.series) {
    if (s.x.size() != s.y.size())
      throw std::invalid_argument(
          fmt::format("figure '{}', series '{}': {} x values but {} y values", figure.title,
                      s.title, s.x.size(), s.y.size()));
    if (s.style == SeriesStyle::band && s.y_low.size() != s.y.size())
      throw std::invalid_argument(
          fmt::format("figure '{}', band '{}': y_low has {} values, y has {}", figure.title,
                      s.title, s.y_low.size(), s.y.size()));
  }
}

std::string range(const std::optional<double>& lo, const std::optional<double>& hi) {
  return fmt::format("[{}:{}]", lo ? fmt::format("{:.17g}", *lo) : "*",
                     hi ? fmt::format("{:.17g}", *hi) : "*");
}

// gnuplot autoscales an axis to the data; when every value is the same (a blend sweep whose
// strengths all equal the 0 % one) it prints "Warning: empty y range [v:v]" on stderr and widens
// the axis itself. Such an axis gets an explicit range around the value instead: +-5 % of it
// (+-1 at 0), or v / 1.1 ... v x 1.1 on a log axis. Given bounds and varying data are left as they
// are.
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
    g << fmt::format(
        "set terminal svg size {},{} dynamic noenhanced font 'Helvetica,13' background '#ffffff'\n",
        figure.width_px, figure.height_px);
  } else if (terminal == "png") {
    g << fmt::format(
        "set terminal pngcairo size {},{} noenhanced font 'Helvetica,11' background '#ffffff'\n",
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
        g << "$d" << i << fmt::format(" using 1:2:({:.17g}) with boxes", s.box_width) << color
          << title;
        break;
      case SeriesStyle::band:
        g << "$d" << i << " using 1:2:3 with filledcurves fs transparent solid 0.25 noborder"
          << color << title;
        break;
    }
  }
  if (figure.identity_line) g << ", \\\n     x with lines dt 2 lc rgb '#888888' title 'y = x'";
  g << "\nunset output\n";
  return g.str();
}

namespace {

// The first line of gnuplot's output that says something (its messages start with blank lines
// and a caret under the offending column), at most 160 characters.
std::string first_message(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    const auto start = line.find_first_not_of(" \t\r^");
    if (start == std::string::npos) continue;
    line = line.substr(start);
    if (line.size() > 160) line = line.substr(0, 157) + "...";
    return line;
  }
  return "no message";
}

// Runs `gnuplot SCRIPT` with stdin from /dev/null and stdout and stderr into `log`: nothing of
// gnuplot's reaches the terminal. Returns its wait status, or -1 if it could not be started.
int run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::string program = "gnuplot", file = script.string();
  char* argv[] = {program.data(), file.data(), nullptr};
  pid_t pid = -1;
  const int started = ::posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0) return -1;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return status;
}

// gnuplot exits 0 when a write of its output fails (a full disk, a file-size limit) and leaves the
// file cut short, so the output is checked for its end: an SVG ends with "</svg>" (and white
// space), a PNG with its IEND chunk (RFC 2083: length 0, "IEND", CRC AE 42 60 82).
bool output_complete(const std::filesystem::path& file, const std::string& terminal) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  const std::streamoff tail = std::min<std::streamoff>(size, 64);
  std::string end(static_cast<std::size_t>(tail), '\0');
  in.seekg(size - tail);
  in.read(end.data(), tail);
  if (!in) return false;
  if (terminal == "png") {
    static const std::string iend("\0\0\0\0IEND\xAE\x42\x60\x82", 12);
    return end.size() >= iend.size() &&
           end.compare(end.size() - iend.size(), iend.size(), iend) == 0;
  }
  const auto last = end.find_last_not_of(" \t\r\n");
  return last != std::string::npos && last + 1 >= 6 && end.compare(last + 1 - 6, 6, "</svg>") == 0;
}

// Writes the script with write(2), so that a failure reports its errno (EFBIG, ENOSPC).
std::string write_script(const std::filesystem::path& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return std::strerror(errno);
  std::string why;
  if (const int err = write_all(fd, text); err != 0) why = std::strerror(err);
  if (::close(fd) != 0 && why.empty()) why = std::strerror(errno);
  return why;
}

}  // namespace

void render_figure(const Figure& figure, const std::filesystem::path& stem) {
  const std::string name = figure.title.empty() ? stem.filename().string() : figure.title;
  for (const std::string terminal : {"svg", "png"}) {
    std::filesystem::path target = stem;
    target += "." + terminal;
    std::error_code ec;
    if (!target.parent_path().empty())
      std::filesystem::create_directories(target.parent_path(), ec);
    const std::filesystem::path tmp = temporary_sibling(target);
    std::filesystem::path script = tmp, log = tmp;
    script += ".gp";
    log += ".log";
    auto clean = [&] {
      std::filesystem::remove(tmp, ec);
      std::filesystem::remove(script, ec);
      std::filesystem::remove(log, ec);
    };
    if (const std::string why = write_script(script, gnuplot_script(figure, terminal, tmp));
        !why.empty()) {
      clean();
      throw std::runtime_error(fmt::format("figure '{}' ({}): cannot write its gnuplot script: {}",
                                           name, target.string(), why));
    }
    const int status = run_gnuplot(script, log);
    if (status == -1 || (WIFEXITED(status) && WEXITSTATUS(status) == 127)) {
      clean();
      throw std::runtime_error(
          fmt::format("figure '{}' ({}): cannot start gnuplot (is gnuplot-nox installed?)", name,
                      target.string()));
    }
    if (status != 0 || !std::filesystem::exists(tmp)) {
      const std::string message = first_message(log);
      clean();
      throw std::runtime_error(fmt::format(
          "figure '{}' ({}): gnuplot failed ({}): {}", name, target.string(),
          WIFEXITED(status) ? fmt::format("exit status {}", WEXITSTATUS(status))
                            : fmt::format("signal {}", WIFSIGNALED(status) ? WTERMSIG(status) : 0),
          message));
    }
    if (!output_complete(tmp, terminal)) {
      clean();
      throw std::runtime_error(fmt::format(
          "figure '{}' ({}): gnuplot's output is cut short (a full disk or a file-size limit?)",
          name, target.string()));
    }
    std::filesystem::remove(script, ec);
    std::filesystem::remove(log, ec);
    commit_file(tmp, target);
  }
}

}  // namespace mixlab::apps
