// Distribution (distribution.h): the parts every family shares, written once on top of the
// family's record (family.h): parameter checks against the parameter kinds, the support, NaN
// and out-of-support arguments, the quantile's end points and the shift of the shifted
// families. The family-specific formulas are the record's (stats/src/families.cpp).
#include "mixlab/stats/distribution.h"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "mixlab/stats/errors.h"
#include "number_text.h"

namespace mixlab::stats {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void bad_parameter(Family family, std::string_view name, double value,
                                std::string_view requirement) {
  throw InputError("Distribution: " + std::string(to_string(family)) + " " + std::string(name) +
                   " is " + detail::number_text(value) + ", but must be " +
                   std::string(requirement));
}

void check_parameters(Family family, const std::vector<double>& p) {
  const auto names = parameter_names(family);
  if (p.size() != names.size()) {
    throw InputError("Distribution: " + std::string(to_string(family)) + " takes " +
                     std::to_string(names.size()) + " parameters, but " + std::to_string(p.size()) +
                     " were given");
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p[i])) bad_parameter(family, names[i], p[i], "finite");
  }
  const auto kinds = family.traits().parameter_kinds;
  for (std::size_t i = 0; i < p.size(); ++i) {
    switch (kinds[i]) {
      case ParameterKind::location:
      case ParameterKind::shift:
        break;  // any real
      case ParameterKind::positive:
        if (!(p[i] > 0.0)) bad_parameter(family, names[i], p[i], "> 0");
        break;
      case ParameterKind::above_first:
        if (!(p[i] > p[0])) {
          bad_parameter(family, names[i], p[i],
                        "> " + std::string(names[0]) + " = " + detail::number_text(p[0]));
        }
        break;
    }
  }
}

double shift_of(Family family, std::span<const double> p) {
  return family.traits().shifted() ? p.back() : 0.0;
}

}  // namespace

Distribution::Distribution(Family family, std::vector<double> parameters)
    : family_(family), parameters_(std::move(parameters)) {
  check_parameters(family_, parameters_);
}

double Distribution::parameter(std::string_view name) const {
  const auto names = parameter_names(family_);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return parameters_[i];
  }
  throw InputError("Distribution::parameter: " + std::string(to_string(family_)) +
                   " has no parameter '" + std::string(name) + "'");
}

double Distribution::support_lower() const {
  return shift_of(family_, parameters_) + family_.traits().support_lower(parameters_);
}

double Distribution::support_upper() const {
  return shift_of(family_, parameters_) + family_.traits().support_upper(parameters_);
}

double Distribution::pdf(double x) const {
  if (std::isnan(x)) return nan;
  if (x < support_lower() || x > support_upper() || std::isinf(x)) return 0.0;
  return family_.traits().pdf(parameters_, x - shift_of(family_, parameters_));
}

double Distribution::log_pdf(double x) const {
  if (std::isnan(x)) return nan;
  if (x < support_lower() || x > support_upper() || std::isinf(x)) return -inf;
  return family_.traits().log_pdf(parameters_, x - shift_of(family_, parameters_));
}

double Distribution::cdf(double x) const {
  if (std::isnan(x)) return nan;
  if (x <= support_lower()) return 0.0;
  if (x >= support_upper()) return 1.0;
  const double y = x - shift_of(family_, parameters_);
  return family_.traits().cdf(parameters_, y);
}

double Distribution::sf(double x) const {
  if (std::isnan(x)) return nan;
  if (x <= support_lower()) return 1.0;
  if (x >= support_upper()) return 0.0;
  const double y = x - shift_of(family_, parameters_);
  return family_.traits().sf(parameters_, y);
}

double Distribution::quantile(double p) const {
  if (!(p >= 0.0 && p <= 1.0)) {
    throw InputError("Distribution::quantile: p is " + detail::number_text(p) +
                     ", but must be in [0, 1]");
  }
  // The end points are the support's ends; answering them here keeps Boost's overflow path (and
  // its -inf/+inf conventions) out of the picture.
  if (p == 0.0) return support_lower();
  if (p == 1.0) return support_upper();
  const double y = family_.traits().quantile(parameters_, p);
  return y + shift_of(family_, parameters_);
}

double Distribution::mean() const {
  const double m = family_.traits().mean(parameters_);
  return m + shift_of(family_, parameters_);
}

double Distribution::sd() const {
  return family_.traits().sd(parameters_);
}

double Distribution::sample(Engine& engine) const {
  return quantile(uniform_open01(engine));
}

std::vector<double> Distribution::sample(Engine& engine, std::size_t n) const {
  std::vector<double> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(sample(engine));
  return out;
}

double log_likelihood(const Distribution& dist, std::span<const double> data) {
  if (const auto faster = dist.family().traits().log_likelihood) return faster(dist, data);
  double sum = 0.0;
  for (double x : data) {
    const double lp = dist.log_pdf(x);
    if (lp == -inf) return -inf;
    sum += lp;
  }
  return sum;
}

}  // namespace mixlab::stats
