#include "mixlab/analyses/blend_chart.h"

#include <cmath>

#include <fmt/core.h>

#include "mixlab/analyses/errors.h"

namespace mixlab::analyses {

MeanSd mean_sd(const std::vector<double>& values) {
  if (values.empty()) throw AnalysisInputError("mean_sd: values is empty, but needs >= 1 value");
  MeanSd s;
  s.n = values.size();
  double sum = 0.0;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k]))
      throw AnalysisInputError(
          fmt::format("mean_sd: values[{}] is {}, but must be finite", k, values[k]));
    sum += values[k];
  }
  s.mean = sum / static_cast<double>(s.n);
  if (s.n >= 2) {
    double ss = 0.0;
    for (double v : values) ss += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(ss / static_cast<double>(s.n - 1));
  }
  return s;
}

namespace {
void require_reference(const char* function, double reference) {
  if (!(std::isfinite(reference) && reference > 0.0))
    throw AnalysisInputError(
        fmt::format("{}: reference is {}, but must be finite and > 0", function, reference));
}
}  // namespace

double reduction_percent(double value, double reference) {
  require_reference("reduction_percent", reference);
  return 100.0 * (1.0 - value / reference);
}

double percent_change(double value, double reference) {
  require_reference("percent_change", reference);
  return 100.0 * (value - reference) / reference;
}

std::optional<double> first_crossing(const std::vector<double>& x, const std::vector<double>& y,
                                     double level) {
  if (x.size() != y.size())
    throw AnalysisInputError(
        fmt::format("first_crossing: x has {} values but y has {}", x.size(), y.size()));
  for (std::size_t k = 1; k < x.size(); ++k)
    if (!(x[k] > x[k - 1]))
      throw AnalysisInputError(fmt::format("first_crossing: x[{}] = {} is not above x[{}] = {}", k,
                                           x[k], k - 1, x[k - 1]));
  if (x.empty()) return std::nullopt;
  if (y[0] >= level) return x[0];
  for (std::size_t k = 0; k + 1 < x.size(); ++k)
    if (y[k] < level && y[k + 1] >= level)
      return x[k] + (level - y[k]) / (y[k + 1] - y[k]) * (x[k + 1] - x[k]);
  return std::nullopt;
}

}  // namespace mixlab::analyses
