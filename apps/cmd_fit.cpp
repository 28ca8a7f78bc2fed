// mixlab fit DATA.csv --column NAME: fit distributions to a lab CSV column, test their goodness
// of fit and rank them. Strings from the command line become stats enums here.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

#include <fmt/core.h>

#include "appkit/atomic_file.h"
#include "appkit/csv_column.h"
#include "appkit/limits.h"
#include "appkit/output_folder.h"
#include "appkit/run_info.h"
#include "commands.h"
#include "documents.h"
#include "fit_output.h"

namespace mixlab::apps {
namespace {

// A group label as a folder name: characters other than letters, digits, '.', '-' and '_' become
// '_' (a label such as "../x" or "a/b" must not write outside --out); "." and ".." are prefixed.
std::string folder_name(const std::string& group) {
  std::string name;
  for (const char c : group)
    name +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_') ? c : '_';
  if (name.empty() || name == "." || name == "..") name.insert(0, 1, '_');
  return name;
}

void check_sample(const std::vector<double>& v, const std::string& where) {
  if (v.size() < 3)
    throw std::invalid_argument(
        fmt::format("{}: {} value(s); at least 3 are needed to fit", where, v.size()));
  bool constant = true;
  for (double x : v) constant = constant && x == v.front();
  if (constant)
    throw std::invalid_argument(fmt::format(
        "{}: all {} values equal {} (zero variance); nothing to fit", where, v.size(), v.front()));
}

stats::FitReportOptions report_options(const FitCommandOptions& o) {
  stats::FitReportOptions r;
  for (const auto& d : o.dists) r.families.push_back(stats::parse_family(d));
  r.fit.method = stats::parse_fit_method(o.method);
  r.chi_square.binning = stats::parse_binning(o.binning);
  if (o.bins > 0) {
    if (r.chi_square.binning == stats::Binning::r)
      throw std::invalid_argument(
          "--bins applies to --binning equiprobable; --binning r chooses its own cells");
    r.chi_square.bins = o.bins;
  }
  r.chi_square.alpha = o.alpha;
  r.rank_by = stats::parse_rank_by(o.rank_by);
  r.bootstrap = o.bootstrap;
  r.gof_bootstrap = o.gof_bootstrap;
  r.seed = o.seed;
  return r;
}

nlohmann::json resolved_config(const FitCommandOptions& o) {
  return {{"file", o.file},
          {"column", o.column},
          {"dist", o.dists},
          {"method", o.method},
          {"binning", o.binning},
          {"bins", o.bins},
          {"alpha", o.alpha},
          {"rank_by", o.rank_by},
          {"bootstrap", o.bootstrap},
          {"gof_bootstrap", o.gof_bootstrap},
          {"seed", o.seed},
          {"group", o.group},
          {"skip_missing", o.skip_missing}};
}

void write_outputs(const std::filesystem::path& dir, const stats::FitReport& report,
                   const nlohmann::json& doc, const std::vector<double>& values,
                   const std::string& column) {
  write_fit_figures(report, values, column, dir);
  write_file_atomic(dir / "cells.csv", chi_square_cells_csv(report));
  write_file_atomic(dir / "fit.json", to_json_text(doc));
}

void run_fit(const FitCommandOptions& o) {
  // The output folder is checked (created, probed) before any work, and what a failed run wrote
  // into it is removed again (appkit/output_folder.h).
  std::optional<OutputFolder> folder;
  if (!o.out.empty()) folder.emplace(o.out);
  const auto options = report_options(o);
  CsvColumnOptions csv_options;
  csv_options.skip_missing = o.skip_missing;
  if (!o.group.empty()) csv_options.group_column = o.group;
  const CsvColumn data = read_csv_column(o.file, o.column, csv_options);
  const std::filesystem::path out_dir =
      o.out.empty() ? std::filesystem::path() : std::filesystem::path(o.out);

  // Groups in order of first appearance, so output follows the file.
  std::vector<std::string> order;
  std::map<std::string, std::vector<double>> groups;
  if (o.group.empty()) {
    order.push_back("");
    groups[""] = data.values;
  } else {
    for (std::size_t i = 0; i < data.values.size(); ++i) {
      auto [it, inserted] = groups.try_emplace(data.groups[i]);
      if (inserted) order.push_back(data.groups[i]);
      it->second.push_back(data.values[i]);
    }
  }
  for (const auto& g : order) {
    const std::string what =
        g.empty() ? fmt::format("{}: column '{}'", o.file, o.column)
                  : fmt::format("{}: column '{}', group {}='{}'", o.file, o.column, o.group, g);
    check_sample(groups[g], what);
    const double n = static_cast<double>(groups[g].size());
    for (const auto& [option, replicates] :
         {std::pair{"--bootstrap", o.bootstrap}, std::pair{"--gof-bootstrap", o.gof_bootstrap}})
      check_count(
          fmt::format("{} {} x {} values of {}", option, replicates, groups[g].size(), what),
          replicates * n, kMaxBootstrapValues, "values to refit",
          "each replicate refits every distribution to a new sample; docs/reliability.md "
          "\"Limits\"");
  }

  // Every group is fitted before any file is written, so a group that fails leaves no output of
  // the others behind that would look like a complete run.
  std::vector<stats::FitReport> reports;
  for (const auto& g : order) reports.push_back(stats::fit_report(groups[g], options));

  // SIGINT/SIGTERM wait until every file is written (appkit/output_folder.h).
  WritingFiles writing;
  nlohmann::json documents = nlohmann::json::array();
  std::string table;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::string& g = order[k];
    nlohmann::json doc = fit_report_json(reports[k], o.column);
    if (!o.group.empty()) doc["group"] = g;
    const std::string title = o.group.empty()
                                  ? fmt::format("{} : {}", o.file, o.column)
                                  : fmt::format("{} : {} [{} = {}]", o.file, o.column, o.group, g);
    table += fit_report_table(reports[k], title, o.show_cells) + "\n";
    if (!out_dir.empty())
      write_outputs(o.group.empty() ? out_dir : out_dir / folder_name(g), reports[k], doc,
                    groups[g], o.column);
    documents.push_back(std::move(doc));
  }
  nlohmann::json result = o.group.empty()
                              ? documents.front()
                              : nlohmann::json{{"group_column", o.group}, {"groups", documents}};
  if (data.skipped_missing > 0) result["skipped_missing_rows"] = data.skipped_missing;
  if (!out_dir.empty()) {
    nlohmann::json info = run_info(resolved_config(o));
    info["summary"] = result;
    write_file_atomic(out_dir / "run.json", to_json_text(info));
  }
  if (o.json) {
    fmt::print("{}", to_json_text(result));
  } else {
    fmt::print("{}", table);
    if (data.skipped_missing > 0)
      fmt::print("{} row(s) with an empty cell skipped (--skip-missing)\n", data.skipped_missing);
    if (!out_dir.empty()) fmt::print("results written to {}\n", out_dir.string());
  }
}

}  // namespace

nlohmann::json fit_document(const std::vector<double>& values, const FitCommandOptions& o,
                            const std::string& where) {
  const auto options = report_options(o);
  check_sample(values, where);
  return fit_report_json(stats::fit_report(values, options), o.column);
}

void add_fit_command(CLI::App& app) {
  auto o = std::make_shared<FitCommandOptions>();
  CLI::App* cmd =
      app.add_subcommand("fit", "fit distributions to a column of a lab CSV and rank them");
  add_fit_options(*cmd, *o);
  cmd->callback([o]() { run_fit(*o); });
}

void add_fit_options(CLI::App& app, FitCommandOptions& options) {
  CLI::App* cmd = &app;
  FitCommandOptions* o = &options;
  cmd->add_option("file", o->file, "CSV file with a header row")->required();
  cmd->add_option("--column", o->column, "name of the numeric column to fit")->required();
  cmd->add_option("--dist", o->dists,
                  "families to fit (comma list; default all that apply): " + stats::family_names())
      ->delimiter(',');
  cmd->add_option("--method", o->method, "estimator: mle (default) or moments");
  cmd->add_option(
      "--binning", o->binning,
      "chi-square cells: equiprobable (default, as BestFit) or r (as fitdistrplus gofstat)");
  cmd->add_option("--bins", o->bins,
                  "number of equiprobable chi-square cells (default: rule in stats/gof.h)")
      ->check(CLI::Range(3, 100000));
  cmd->add_option("--alpha", o->alpha,
                  "significance level of the chi-square verdict (default 0.05)")
      ->check(CLI::Range(1e-6, 0.5));
  cmd->add_option("--rank-by", o->rank_by, "aic (default), bic, chi2, ks or ad");
  cmd->add_option("--bootstrap", o->bootstrap, "parametric-bootstrap replicates for parameter CIs")
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--gof-bootstrap", o->gof_bootstrap,
                  "bootstrap replicates for KS/CvM/AD p-values")
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--seed", o->seed, "seed of the bootstrap (default 1)");
  cmd->add_option("--group", o->group, "fit each group of this column separately");
  cmd->add_flag("--skip-missing", o->skip_missing, "drop rows whose value cell is empty");
  cmd->add_flag("--cells", o->show_cells, "also print every chi-square cell");
  cmd->add_flag("--json", o->json, "print one JSON document on stdout");
  cmd->add_option("--out", o->out,
                  "write fit.json, cells.csv, run.json and figures into this folder");
}

}  // namespace mixlab::apps
