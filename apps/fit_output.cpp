#include "fit_output.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/core.h>

#include "appkit/csv_text.h"
#include "appkit/plot.h"

namespace mixlab::apps {
namespace {

nlohmann::json number(double v) {
  if (std::isfinite(v)) return v;
  return nullptr;  // JSON has no NaN or infinity
}

nlohmann::json named(stats::Family family, const std::vector<double>& values) {
  nlohmann::json out = nlohmann::json::object();
  const auto names = stats::parameter_names(family);
  for (std::size_t i = 0; i < names.size() && i < values.size(); ++i)
    out[std::string(names[i])] = number(values[i]);
  return out;
}

std::string bound(double v) {
  if (v == -INFINITY) return "-inf";
  if (v == INFINITY) return "inf";
  return fmt::format("{:.6g}", v);
}

// Up to four best-ranked families: enough to compare, few enough to read.
std::vector<std::size_t> top_fits(const stats::FitReport& report, std::size_t most) {
  std::vector<std::size_t> top(
      report.ranking.begin(),
      report.ranking.begin() + static_cast<std::ptrdiff_t>(std::min(most, report.ranking.size())));
  return top;
}

const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};

// One line per family in `top`, `curve(distribution, x)` sampled at 401 points on [a, b].
template <class Curve>
void add_fitted_curves(Figure& fig, const stats::FitReport& report,
                       const std::vector<std::size_t>& top, double a, double b, Curve curve) {
  for (std::size_t k = 0; k < top.size(); ++k) {
    const auto& d = report.fits[top[k]].fit.distribution;
    Series s = make_series(std::string(stats::to_string(d.family())), SeriesStyle::line);
    s.color = kPalette[k];
    for (int i = 0; i <= 400; ++i) {
      const double xi = a + (b - a) * i / 400.0;
      s.x.push_back(xi);
      s.y.push_back(curve(d, xi));
    }
    fig.series.push_back(s);
  }
}

}  // namespace

std::string parameter_text(const stats::FitResult& fit, bool with_std_errors) {
  const auto& d = fit.distribution;
  const auto names = stats::parameter_names(d.family());
  std::string text;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const double se = k < fit.std_errors.size() ? fit.std_errors[k] : NAN;
    if (with_std_errors)
      text += fmt::format("{}{} = {:.5g} ± {}", k ? ", " : "", names[k], d.parameters()[k],
                          std::isfinite(se) ? fmt::format("{:.3g}", se) : "n/a");
    else
      text += fmt::format("{}{}={:.5g}", k ? " " : "", names[k], d.parameters()[k]);
  }
  return text;
}

nlohmann::json fit_report_json(const stats::FitReport& report, const std::string& column) {
  nlohmann::json fits = nlohmann::json::array();
  for (const auto& f : report.fits) {
    const auto& d = f.fit.distribution;
    const std::vector<double> params(d.parameters().begin(), d.parameters().end());
    nlohmann::json cells = nlohmann::json::array();
    for (const auto& c : f.chi_square.cells)
      cells.push_back({{"lower", number(c.lower)},
                       {"upper", number(c.upper)},
                       {"observed", c.observed},
                       {"expected", number(c.expected)}});
    nlohmann::json j = {
        {"distribution", std::string(stats::to_string(d.family()))},
        {"parameters", named(d.family(), params)},
        {"std_errors", named(d.family(), f.fit.std_errors)},
        {"loglik", number(f.fit.log_likelihood)},
        {"aic", number(f.fit.aic)},
        {"bic", number(f.fit.bic)},
        {"converged", f.fit.summary.converged},
        {"iterations", f.fit.summary.iterations},
        {"message", f.fit.summary.message},
        {"chi_square",
         {{"binning", std::string(stats::to_string(f.chi_square.binning))},
          {"cells", cells},
          {"statistic", number(f.chi_square.statistic)},
          {"df", f.chi_square.df},
          {"p_value", number(f.chi_square.p_value)},
          {"critical_value", number(f.chi_square.critical_value)},
          {"alpha", f.chi_square.alpha},
          {"rejected", f.chi_square.rejected}}},
        {"ks", {{"statistic", number(f.edf.ks)}, {"p_value", nullptr}}},
        {"cvm", {{"statistic", number(f.edf.cvm)}, {"p_value", nullptr}}},
        {"ad", {{"statistic", number(f.edf.ad)}, {"p_value", nullptr}}},
    };
    if (f.edf_p_values) {
      j["ks"]["p_value"] = number(f.edf_p_values->ks);
      j["cvm"]["p_value"] = number(f.edf_p_values->cvm);
      j["ad"]["p_value"] = number(f.edf_p_values->ad);
      j["gof_bootstrap"] = {{"replicates", f.edf_p_values->replicates},
                            {"failed", f.edf_p_values->failed}};
    }
    if (f.intervals) {
      nlohmann::json ci = nlohmann::json::object();
      const auto names = stats::parameter_names(d.family());
      for (std::size_t i = 0; i < names.size() && i < f.intervals->intervals.size(); ++i)
        ci[std::string(names[i])] = {number(f.intervals->intervals[i].lower),
                                     number(f.intervals->intervals[i].upper)};
      j["bootstrap_ci"] = {{"level", f.intervals->level},
                           {"replicates", f.intervals->replicates},
                           {"failed", f.intervals->failed},
                           {"intervals", ci}};
    }
    fits.push_back(std::move(j));
  }
  nlohmann::json ranking = nlohmann::json::array();
  for (std::size_t i : report.ranking)
    ranking.push_back(std::string(stats::to_string(report.fits[i].fit.distribution.family())));
  nlohmann::json skipped = nlohmann::json::array();
  for (const auto& s : report.skipped)
    skipped.push_back(
        {{"distribution", std::string(stats::to_string(s.family))}, {"reason", s.reason}});
  return {{"n", report.n},      {"column", column},
          {"fits", fits},       {"skipped", skipped},
          {"ranking", ranking}, {"ranked_by", std::string(stats::to_string(report.ranked_by))}};
}

std::string fit_report_table(const stats::FitReport& report, const std::string& title,
                             bool show_cells) {
  std::ostringstream out;
  out << fmt::format("{} (n = {}), ranked by {}\n", title, report.n,
                     stats::to_string(report.ranked_by));
  out << fmt::format(
      "{:>4} {:<17} {:<44} {:>11} {:>11} {:>9} {:>4} {:>8} {:>7} {:>8} {:>8} {:>8}\n", "rank",
      "distribution", "parameters", "loglik", "AIC", "chi2", "df", "p(chi2)", "chi2 ok", "KS",
      "CvM", "AD");
  int rank = 1;
  for (std::size_t i : report.ranking) {
    const auto& f = report.fits[i];
    const auto& d = f.fit.distribution;
    const std::string params = parameter_text(f.fit, false);
    out << fmt::format(
        "{:>4} {:<17} {:<44} {:>11.4f} {:>11.4f} {:>9.4f} {:>4} {:>8.4f} {:>7} {:>8.5f} {:>8.5f} "
        "{:>8.5f}\n",
        rank++, stats::to_string(d.family()), params, f.fit.log_likelihood, f.fit.aic,
        f.chi_square.statistic, f.chi_square.df, f.chi_square.p_value,
        f.chi_square.df <= 0 ? "n/a" : (f.chi_square.rejected ? "reject" : "accept"), f.edf.ks,
        f.edf.cvm, f.edf.ad);
  }
  for (const auto& s : report.skipped)
    out << fmt::format("   - {:<17} skipped: {}\n", stats::to_string(s.family), s.reason);
  if (!report.fits.empty()) {
    const auto& c = report.fits.front().chi_square;
    out << fmt::format("chi-square: {} binning, alpha = {}; 'accept' = not rejected at alpha",
                       stats::to_string(c.binning), c.alpha);
    out << "; KS/CvM/AD p-values need --gof-bootstrap N\n";
  }
  if (show_cells) {
    for (std::size_t i : report.ranking) {
      const auto& f = report.fits[i];
      out << fmt::format("\n{}: chi-square {:.4f}, df {}, p {:.4g}, critical {:.4f}\n",
                         stats::to_string(f.fit.distribution.family()), f.chi_square.statistic,
                         f.chi_square.df, f.chi_square.p_value, f.chi_square.critical_value);
      out << fmt::format("  {:>12} {:>12} {:>9} {:>10}\n", "lower", "upper", "observed",
                         "expected");
      for (const auto& cell : f.chi_square.cells)
        out << fmt::format("  {:>12} {:>12} {:>9g} {:>10.4f}\n", bound(cell.lower),
                           bound(cell.upper), cell.observed, cell.expected);
    }
  }
  return out.str();
}

std::string chi_square_cells_csv(const stats::FitReport& report) {
  CsvWriter out({"distribution", "cell", "lower", "upper", "observed", "expected"});
  for (const auto& f : report.fits) {
    int k = 1;
    for (const auto& c : f.chi_square.cells)
      out.cells(std::string(stats::to_string(f.fit.distribution.family())), k++,
                csv_number(c.lower, 17), csv_number(c.upper, 17), csv_number(c.observed, 17),
                csv_number(c.expected, 17));
  }
  return out.text();
}

std::vector<std::string> write_fit_figures(const stats::FitReport& report,
                                           const std::vector<double>& data,
                                           const std::string& column,
                                           const std::filesystem::path& dir) {
  std::vector<std::string> written;
  if (report.ranking.empty()) return written;
  std::vector<double> x = data;
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  const double lo = x.front();
  const double hi = x.back();
  const double span = hi - lo;
  const auto top = top_fits(report, 4);

  // Histogram (Freedman-Diaconis width, at least 5 bins) as a density, with fitted PDFs.
  {
    const double q1 = x[static_cast<std::size_t>(0.25 * (n - 1))];
    const double q3 = x[static_cast<std::size_t>(0.75 * (n - 1))];
    double width = 2.0 * (q3 - q1) / std::cbrt(n);
    if (!(width > 0.0)) width = span / 10.0;
    int bins = std::clamp(static_cast<int>(std::ceil(span / width)), 5, 60);
    width = span / bins;
    Series hist = make_series("data", SeriesStyle::boxes);
    hist.box_width = width;
    hist.color = "#7f7f7f";
    std::vector<double> counts(static_cast<std::size_t>(bins), 0.0);
    for (double v : x) {
      auto b = static_cast<std::size_t>(std::min(bins - 1, static_cast<int>((v - lo) / width)));
      counts[b] += 1.0;
    }
    for (int b = 0; b < bins; ++b) {
      hist.x.push_back(lo + (b + 0.5) * width);
      hist.y.push_back(counts[static_cast<std::size_t>(b)] / (n * width));
    }
    Figure fig = make_figure("Histogram and fitted densities", column, "probability density");
    fig.series.push_back(hist);
    add_fitted_curves(fig, report, top, lo - 0.1 * span, hi + 0.1 * span,
                      [](const stats::Distribution& d, double at) { return d.pdf(at); });
    render_figure(fig, dir / "histogram");
    written.push_back("histogram");
  }
  // Empirical CDF against fitted CDFs (the left column of the seed's figure 5.13).
  {
    Figure fig = make_figure("Empirical and fitted cumulative distribution", column,
                             "cumulative probability");
    Series ecdf = make_series("data", SeriesStyle::steps);
    ecdf.color = "#7f7f7f";
    ecdf.x.push_back(lo);
    ecdf.y.push_back(0.0);
    for (std::size_t i = 0; i < x.size(); ++i) {
      ecdf.x.push_back(x[i]);
      ecdf.y.push_back(static_cast<double>(i + 1) / n);
    }
    fig.series.push_back(ecdf);
    add_fitted_curves(fig, report, top, lo - 0.1 * span, hi + 0.1 * span,
                      [](const stats::Distribution& d, double at) { return d.cdf(at); });
    fig.y_min = 0.0;
    fig.y_max = 1.0;
    render_figure(fig, dir / "cdf");
    written.push_back("cdf");
  }
  // P-P (right column of figure 5.13) and Q-Q plots for the best-ranked families.
  {
    Figure pp =
        make_figure("P-P plot", "empirical probability (i - 0.5)/n", "fitted probability F(x_(i))");
    Figure qq = make_figure("Q-Q plot", "fitted quantile F^-1((i - 0.5)/n) (" + column + ")",
                            "sample quantile x_(i) (" + column + ")");
    pp.identity_line = qq.identity_line = true;
    pp.x_min = pp.y_min = 0.0;
    pp.x_max = pp.y_max = 1.0;
    for (std::size_t k = 0; k < top.size(); ++k) {
      const auto& d = report.fits[top[k]].fit.distribution;
      Series p = make_series(std::string(stats::to_string(d.family())), SeriesStyle::points);
      Series q = p;
      p.color = q.color = kPalette[k];
      for (std::size_t i = 0; i < x.size(); ++i) {
        const double pi = (static_cast<double>(i) + 0.5) / n;
        p.x.push_back(pi);
        p.y.push_back(d.cdf(x[i]));
        q.x.push_back(d.quantile(pi));
        q.y.push_back(x[i]);
      }
      pp.series.push_back(p);
      qq.series.push_back(q);
    }
    render_figure(pp, dir / "pp");
    render_figure(qq, dir / "qq");
    written.push_back("pp");
    written.push_back("qq");
  }
  return written;
}

}  // namespace mixlab::apps
