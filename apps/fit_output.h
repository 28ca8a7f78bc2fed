#pragma once
// What `mixlab fit` shows a user: the ranked table, the JSON document (fit_report_json), and
// the --out folder (fit.json, cells.csv, figures). Shared by `fit` and `demo`.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mixlab/stats/fit_report.h"

namespace mixlab::apps {

/// {"n", "column", "fits": [...], "skipped": [...], "ranking": [...], "ranked_by"}.
/// Non-finite numbers become null (JSON has no NaN); "converged" and "message" say why.
nlohmann::json fit_report_json(const stats::FitReport& report, const std::string& column);

/// "shape=5.78 scale=1.63", or with standard errors "shape = 5.78 ± 0.577, scale = ...".
std::string parameter_text(const stats::FitResult& fit, bool with_std_errors);

/// The ranked table for a terminal, one family per row, then each family's chi-square cells.
std::string fit_report_table(const stats::FitReport& report, const std::string& title,
                             bool show_cells);

/// cells.csv: family, cell, lower, upper, observed, expected.
std::string chi_square_cells_csv(const stats::FitReport& report);

/// Writes histogram-with-densities, CDF, P-P and Q-Q figures (SVG + PNG) into `dir`, returns the
/// file stems written. `data` is the sample the report was fitted to.
std::vector<std::string> write_fit_figures(const stats::FitReport& report,
                                           const std::vector<double>& data,
                                           const std::string& column,
                                           const std::filesystem::path& dir);

}  // namespace mixlab::apps
