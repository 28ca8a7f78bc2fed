#include "mixlab/prob/force_pdf.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <string>

#include <boost/math/special_functions/gamma.hpp>

#include "boost_reason.h"
#include "mixlab/prob/errors.h"
#include "number_text.h"

namespace mixlab::prob {

using detail::number_text;  // numbers in messages (number_text.h)

namespace {

// Boost's default policy throws on domain errors; our arguments are checked first, and an
// underflowing Q must come back as 0 (we then switch to the log-form continued fraction).
// promote_double<false>: Boost by default computes double functions in long double, 4x slower
// for gamma_q(65, x); in double its relative error stays below 1e-14 (checked against the
// promoted version and against mpmath in tests/prob), far inside the 1e-10 P is asked for.
using QuietPolicy = boost::math::policies::policy<
    boost::math::policies::underflow_error<boost::math::policies::ignore_error>,
    boost::math::policies::promote_double<false>>;

void check_coefficients(const ForcePdfCoefficients& k) {
  auto reject = [](const char* name, double v, const char* need) {
    throw InputError("ForcePdf: coefficient " + std::string(name) + " is " + number_text(v) +
                     ", but must be " + need);
  };
  if (!std::isfinite(k.a) || k.a < 0.0) reject("a", k.a, "finite and >= 0");
  if (!std::isfinite(k.b) || k.b <= -1.0) reject("b", k.b, "finite and > -1");
  if (!std::isfinite(k.c) || k.c <= 0.0) reject("c", k.c, "finite and > 0");
  if (!std::isfinite(k.d)) reject("d", k.d, "finite");
}

// lgamma that returns +inf where the result is beyond double range (b+1 above about 2.5e305)
// instead of throwing Boost's overflow_error.
using RangePolicy = boost::math::policies::policy<
    boost::math::policies::underflow_error<boost::math::policies::ignore_error>,
    boost::math::policies::overflow_error<boost::math::policies::ignore_error>,
    boost::math::policies::promote_double<false>>;

constexpr double kLogMax = 709.0;  // exp(709.78) is the largest double

// Six digits: enough to recognise the coefficients in a message.
std::string short_num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string coefficients_text(const ForcePdfCoefficients& k) {
  return "a = " + short_num(k.a) + ", b = " + short_num(k.b) + ", c = " + short_num(k.c) +
         ", d = " + short_num(k.d);
}

// g(f) = exp(b log(f + a) - c f - d), its area exp(c a - d - (b+1) log c + lgamma(b+1) + log Q)
// and its mean must be doubles. The coefficient named is the one whose term dominates.
void check_representable(const ForcePdfCoefficients& k) {
  const double s = k.b + 1.0;
  const double lg = boost::math::lgamma(s, RangePolicy());
  if (!std::isfinite(lg))
    throw InputError("ForcePdf: coefficient b is " + number_text(k.b) +
                     ": lgamma(b+1) in the normalising constant of g is beyond the double range "
                     "(b must be below about 2.5e305)");
  const double t_ca = k.c * k.a, t_d = -k.d, t_c = -s * std::log(k.c);
  const double log_scale = t_ca + t_d + t_c + lg;
  double log_q = 0.0;
  try {
    log_q = log_gamma_q(s, t_ca);
  } catch (const std::exception& e) {
    throw ComputationError("ForcePdf (" + coefficients_text(k) +
                           "): the incomplete gamma function Q(b+1, c a) of g's area failed: " +
                           detail::boost_reason(e));
  }
  const double log_area = log_scale + log_q;
  auto dominant = [&] {
    const double terms[] = {t_ca, t_d, t_c, lg};
    const char* names[] = {"a", "d", "c", "b"};
    std::size_t best = 0;
    for (std::size_t i = 1; i < 4; ++i)
      if (terms[i] > terms[best]) best = i;
    return std::string(names[best]);
  };
  auto value_of = [&](const std::string& name) {
    return name == "a" ? k.a : name == "b" ? k.b : name == "c" ? k.c : k.d;
  };
  if (std::isnan(log_area) || log_area > kLogMax) {
    const std::string name = dominant();
    throw InputError("ForcePdf: coefficient " + name + " is " + number_text(value_of(name)) +
                     " (with " + coefficients_text(k) +
                     "): the area of g, its normalising constant, is e^" + short_num(log_area) +
                     ", beyond the double range (e^709)");
  }
  // g's largest value: at its mode f = b/c - a when that is > 0, else at f = 0.
  const double mode = std::max(0.0, k.b / k.c - k.a);
  const double log_peak = (mode + k.a > 0.0 ? k.b * std::log(mode + k.a) : 0.0) - k.c * mode - k.d;
  if (std::isnan(log_peak) || log_peak > kLogMax) {
    const std::string name = k.b * std::log(mode + k.a) > -k.d ? "b" : "d";
    throw InputError("ForcePdf: coefficient " + name + " is " + number_text(value_of(name)) +
                     " (with " + coefficients_text(k) + "): g's largest value is e^" +
                     short_num(log_peak) + ", beyond the double range (e^709)");
  }
}

// log Gamma(s, x) - lgamma(s) by the Legendre continued fraction, evaluated with the modified
// Lentz algorithm. Converges quickly for x > s + 1, which is where gamma_q can underflow.
double log_q_continued_fraction(double s, double x) {
  constexpr double tiny = 1e-300;
  double b = x + 1.0 - s;
  double c = 1.0 / tiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - s);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < 1e-16) break;
  }
  return s * std::log(x) - x - std::lgamma(s) + std::log(h);
}

}  // namespace

double log_gamma_q(double s, double x) {
  if (!std::isfinite(s) || s <= 0.0)
    throw InputError("log_gamma_q: shape s is " + number_text(s) + ", but must be finite and > 0");
  if (std::isnan(x) || x < 0.0)
    throw InputError("log_gamma_q: x is " + number_text(x) + ", but must be >= 0");
  if (std::isinf(x)) return -std::numeric_limits<double>::infinity();
  const double q = boost::math::gamma_q(s, x, QuietPolicy());
  // Below ~1e-280 gamma_q loses relative accuracy to denormals; deep in the upper tail
  // (x > s) the continued fraction is accurate and never underflows in log form.
  if (q > 1e-280 || x <= s + 1.0) return std::log(q);
  return log_q_continued_fraction(s, x);
}

ForcePdf::ForcePdf(ForcePdfCoefficients coefficients) : k_(coefficients) {
  check_coefficients(k_);
  check_representable(k_);
  const double s = k_.b + 1.0;
  try {
    log_scale_ = k_.c * k_.a - k_.d - s * std::log(k_.c) + boost::math::lgamma(s, QuietPolicy());
    log_area_ = log_tail(0.0);
    area_ = std::exp(log_area_);
    // mean = (b+1) Q(b+2, ca) / (c Q(b+1, ca)) - a, the ratio taken in log space.
    const double ca = k_.c * k_.a;
    mean_ = s / k_.c * std::exp(log_gamma_q(s + 1.0, ca) - log_gamma_q(s, ca)) - k_.a;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw ComputationError(
        "ForcePdf (" + coefficients_text(k_) +
        "): the area or mean of g could not be computed: " + detail::boost_reason(e));
  }
  if (!std::isfinite(mean_))
    throw InputError("ForcePdf: with " + coefficients_text(k_) + " the mean of g is " +
                     number_text(mean_) + ", beyond the double range (c is " + number_text(k_.c) +
                     ")");
}

double ForcePdf::log_pdf(double f) const {
  if (std::isnan(f)) return f;
  if (f < 0.0) return -std::numeric_limits<double>::infinity();
  if (f + k_.a == 0.0) {
    if (k_.b > 0.0) return -std::numeric_limits<double>::infinity();
    if (k_.b < 0.0) return std::numeric_limits<double>::infinity();
    return -k_.d;
  }
  return log_g_unchecked(f, k_.a, k_.b, k_.c, k_.d);
}

double ForcePdf::pdf(double f) const {
  return std::exp(log_pdf(f));
}

double ForcePdf::log_tail(double x) const {
  if (std::isnan(x)) return x;
  const double xx = x < 0.0 ? 0.0 : x;
  return log_scale_ + log_gamma_q(k_.b + 1.0, k_.c * (xx + k_.a));
}

double ForcePdf::tail(double x) const {
  return std::exp(log_tail(x));
}

bool ForcePdf::is_normalized() const {
  return std::fabs(area_ - 1.0) < 1e-12;
}

ForcePdf ForcePdf::normalized() const {
  // log area, not log(area_): an area below the smallest double still normalises.
  return ForcePdf(k_.a, k_.b, k_.c, k_.d + log_area_);
}

double ForcePdf::sample(stats::Engine& engine) const {
  const double s = k_.b + 1.0;
  const double q_at_a = boost::math::gamma_q(s, k_.c * k_.a, QuietPolicy());
  const double u = stats::uniform_open01(engine);
  const double y = boost::math::gamma_q_inv(s, u * q_at_a) / k_.c;
  const double f = y - k_.a;
  return f < 0.0 ? 0.0 : f;  // rounding at the truncation point only
}

std::vector<double> ForcePdf::sample(stats::Engine& engine, std::size_t n) const {
  std::vector<double> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(sample(engine));
  return out;
}

}  // namespace mixlab::prob
