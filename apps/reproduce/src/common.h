#pragma once
// Private helpers of the report's sections: the seed tables as rows of named cells, the runs of
// the per-aggregate steps, number formatting and rankings.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mixlab/reproduce/item.h"
#include "mixlab/reproduce/items.h"

namespace mixlab::reproduce::detail {

/// One CSV row by column name. Lines starting with '#' and blank lines are skipped; the seed
/// tables hold no quoted cells.
using Row = std::map<std::string, std::string>;
std::vector<Row> read_rows(const std::filesystem::path& csv);

/// A JSON file; std::runtime_error naming it when it cannot be read or parsed.
nlohmann::json read_json_file(const std::filesystem::path& file);

/// The number in `cell`; none when it is empty. std::runtime_error for text that is not one.
std::optional<double> number(const std::string& cell);
/// The number in row[column]; std::runtime_error naming the column when it is missing or empty.
double need(const Row& row, const std::string& column);

/// The table 3.3 spelling of a gradation label ("superpave-c" -> "Superpave-C").
std::string table_mixture(const std::string& gradation);

/// One mixture of a per-aggregate analysis step (cracks-<aggregate>, forces-<aggregate>, ...).
struct MixtureRow {
  std::string aggregate;  // from the step id
  std::string mixture;    // table 3.3 spelling
  nlohmann::json row;     // the step's JSON entry for the mixture
};
/// The "mixtures" entries of every finished step `prefix<aggregate>`, in step order.
std::vector<MixtureRow> mixture_rows(const StepOutputs& steps, const std::string& prefix);

/// Text of a number with `digits` decimals; "-" for none.
std::string fixed(double v, int digits);
std::string fixed(const std::optional<double>& v, int digits);
/// 100 (model - seed) / seed with one decimal and a sign, e.g. "+1.8".
std::string percent_difference(double model, double seed);

/// Rank agreement of two rankings of the same things: the share of equal ranks and Spearman's
/// rho on the ranks (Pearson correlation of the rank vectors; NaN when either is constant).
struct RankAgreement {
  int equal = 0;
  int count = 0;
  double spearman = 0.0;
};
RankAgreement rank_agreement(const std::vector<int>& a, const std::vector<int>& b);

/// Adds a row to the item's table.
inline void add_row(Item& item, std::vector<std::string> row) {
  item.table.rows.push_back(std::move(row));
}

}  // namespace mixlab::reproduce::detail
