#include "common.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "appkit/number_text.h"
#include "appkit/text.h"

namespace mixlab::reproduce::detail {
namespace fs = std::filesystem;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

}  // namespace

std::vector<Row> read_rows(const fs::path& csv) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read", csv.string()));
  std::vector<std::string> header;
  std::vector<Row> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split(line);
    if (header.empty()) {
      header = cells;
      continue;
    }
    Row r;
    for (std::size_t i = 0; i < header.size(); ++i) r[header[i]] = i < cells.size() ? cells[i] : "";
    rows.push_back(std::move(r));
  }
  return rows;
}

nlohmann::json read_json_file(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot read", file.string()));
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(fmt::format("{}: {}", file.string(), e.what()));
  }
}

std::optional<double> number(const std::string& cell) {
  if (cell.empty()) return std::nullopt;
  const auto v = apps::parse_finite_number(cell);
  if (!v) throw std::runtime_error(fmt::format("'{}' is not a number", cell));
  return v;
}

double need(const Row& row, const std::string& column) {
  const auto it = row.find(column);
  const auto v = it == row.end() ? std::nullopt : number(it->second);
  if (!v) throw std::runtime_error(fmt::format("no value in column {}", column));
  return *v;
}

std::string table_mixture(const std::string& gradation) {
  static const std::vector<std::string> names{"Superpave-C", "CMHB-C", "PFC", "Type-D"};
  for (const auto& n : names)
    if (apps::to_lower(n) == gradation) return n;
  return gradation;
}

std::vector<MixtureRow> mixture_rows(const StepOutputs& steps, const std::string& prefix) {
  std::vector<MixtureRow> out;
  for (const auto& id : steps.finished_with(prefix)) {
    const std::string aggregate = id.substr(prefix.size());
    const nlohmann::json doc = steps.document(id);
    for (const auto& m : doc.at("mixtures"))
      out.push_back({aggregate, table_mixture(m.at("mixture").get<std::string>()), m});
  }
  return out;
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  return fmt::format("{:.{}f}", v, digits);
}

std::string fixed(const std::optional<double>& v, int digits) {
  return v ? fixed(*v, digits) : std::string("-");
}

std::string percent_difference(double model, double seed) {
  return fmt::format("{:+.1f}", 100.0 * (model - seed) / seed);
}

RankAgreement rank_agreement(const std::vector<int>& a, const std::vector<int>& b) {
  RankAgreement r;
  r.count = static_cast<int>(std::min(a.size(), b.size()));
  for (int i = 0; i < r.count; ++i) r.equal += a[i] == b[i] ? 1 : 0;
  const double n = r.count;
  const double ma = std::accumulate(a.begin(), a.begin() + r.count, 0.0) / n;
  const double mb = std::accumulate(b.begin(), b.begin() + r.count, 0.0) / n;
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (int i = 0; i < r.count; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  r.spearman = saa > 0.0 && sbb > 0.0 ? sab / std::sqrt(saa * sbb) : std::nan("");
  return r;
}

}  // namespace mixlab::reproduce::detail
