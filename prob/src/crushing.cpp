#include "mixlab/prob/crushing.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <limits>
#include <string>

#include <boost/math/tools/roots.hpp>

#include "mixlab/prob/errors.h"
#include "number_text.h"

namespace mixlab::prob {

using detail::number_text;  // numbers in messages (number_text.h)

namespace {

// H(max) - H(min), from the upper tail when both ends are above the median (no cancellation).
double mass_between(const stats::Distribution& h, double lo, double hi) {
  const double upper = std::isinf(hi) ? 0.0 : h.sf(hi);
  const double from_sf = h.sf(lo) - upper;
  const double from_cdf = (std::isinf(hi) ? 1.0 : h.cdf(hi)) - h.cdf(lo);
  return h.cdf(lo) > 0.5 ? from_sf : from_cdf;
}

std::string parameters_text(const stats::Distribution& h) {
  std::string text = std::string(stats::to_string(h.family())) + ":";
  const auto names = stats::parameter_names(h.family());
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i ? "," : "") + std::string(names[i]) + "=" + number_text(h.parameters()[i]);
  return text;
}

// h must be a double on its range: its density at the range's median (where it has mass) finite,
// and its mean finite, else the outer integral of P has nothing to work with. A density of inf
// comes from a scale parameter near zero (sd = 1e-320), a NaN mean from parameters near the top
// of the double range; the parameters are named since no single one is at fault.
void check_representable(const stats::Distribution& h, double lo, double hi) {
  double median = 0.0, density = 0.0, mean = 0.0;
  try {
    const double h_lo = h.cdf(lo);
    const double h_hi = std::isinf(hi) ? 1.0 : h.cdf(hi);
    median = h.quantile(std::min(1.0, std::max(0.0, 0.5 * (h_lo + h_hi))));
    median = std::min(hi, std::max(lo, median));
    density = h.pdf(median);
    mean = h.mean();
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw ComputationError("StrengthModel (" + parameters_text(h) +
                           "): the strength density h could not be evaluated: " + e.what());
  }
  if (!std::isfinite(density) || !std::isfinite(mean) || !std::isfinite(median))
    throw InputError("StrengthModel: the strength density " + parameters_text(h) + " has density " +
                     number_text(density) + " at its median " + number_text(median) +
                     " N and mean " + number_text(mean) +
                     " N: beyond the double range; a parameter is too small or too large");
}

void check_fbar(double fbar) {
  if (!std::isfinite(fbar) || fbar <= 0.0)
    throw InputError("CrushingProbability: fbar (mean maximum contact force, N) is " +
                     number_text(fbar) + ", but must be finite and > 0");
}

}  // namespace

std::string_view to_string(ForcePdfConvention convention) {
  return convention == ForcePdfConvention::normalized ? "normalized" : "as_given";
}
std::string_view to_string(StrengthConvention convention) {
  return convention == StrengthConvention::renormalized ? "renormalized" : "truncated";
}

StrengthModel::StrengthModel(stats::Distribution h, double min, double max)
    : h_(std::move(h)), min_(min), max_(max) {
  if (!std::isfinite(min_) || min_ < 0.0)
    throw InputError("StrengthModel: range minimum is " + number_text(min_) +
                     " N, but must be finite and >= 0 (strengths are forces)");
  if (std::isnan(max_) || max_ <= min_)
    throw InputError("StrengthModel: range is [" + number_text(min_) + ", " + number_text(max_) +
                     "] N, but MIN must be < MAX");
  mass_ = mass_between(h_, min_, max_);
  if (!(mass_ > 0.0))
    throw InputError("StrengthModel: the strength distribution has no mass on [" +
                     number_text(min_) + ", " + number_text(max_) + "] N");
  check_representable(h_, min_, max_);
}

StrengthModel::StrengthModel(stats::Distribution h)
    : StrengthModel(h, std::max(0.0, h.support_lower()), h.support_upper()) {}

CrushingProbability::CrushingProbability(CrushingModel model, CrushingOptions options)
    : model_(std::move(model)),
      g_(model_.force_convention == ForcePdfConvention::normalized ? model_.force.normalized()
                                                                   : model_.force),
      weight_(model_.strength_convention == StrengthConvention::renormalized
                  ? 1.0 / model_.strength.mass()
                  : 1.0),
      outer_(options.outer),
      inner_(options.nested_inner) {
  // x_cut: T(x_cut) = 1e-30 T(0) (log T is decreasing; bisection to 1e-12).
  const double target = g_.log_tail(0.0) - 69.0;  // e^-69 = 1e-30
  double a = 0.0, b = 1.0;
  while (g_.log_tail(b) > target) b *= 2.0;
  for (int i = 0; i < 200 && b - a > 1e-12 * b; ++i) {
    const double m = 0.5 * (a + b);
    (g_.log_tail(m) > target ? a : b) = m;
  }
  x_cut_ = b;
  tail_at_cut_ = g_.tail(x_cut_);
}

ProbabilityPoint CrushingProbability::probability(double fbar) {
  check_fbar(fbar);
  const stats::Distribution& h = model_.strength.distribution();
  const double inv = 1.0 / fbar;
  const double lo = model_.strength.min(), hi = model_.strength.max();
  // h(phi) T(phi/Fbar) as one exponential: no 0 * inf in the tails of either factor.
  auto integrand = [&](double phi) { return std::exp(h.log_pdf(phi) + g_.log_tail(phi * inv)); };
  // Above phi = Fbar x_cut the integrand is below 1e-30 of its scale; integrate up to there and
  // bound the rest by T(x_cut) * S_h(Fbar x_cut) (T is decreasing). Only if that bound is not
  // negligible (1e-3 of the tolerance) is the remainder integrated as well.
  const double cut = fbar * x_cut_;
  if (cut > lo && cut < hi) {
    QuadratureResult r = outer_.integrate(integrand, lo, cut);
    const double bound = tail_at_cut_ * h.sf(cut);
    if (bound <= 1e-3 * outer_.options().relative_tolerance * r.value) {
      return {fbar, weight_ * r.value, weight_ * (r.error_estimate + bound), r.evaluations};
    }
    const QuadratureResult rest = outer_.integrate(integrand, cut, hi);
    return {fbar, weight_ * (r.value + rest.value),
            weight_ * (r.error_estimate + rest.error_estimate), r.evaluations + rest.evaluations};
  }
  const QuadratureResult r = outer_.integrate(integrand, lo, hi);
  return {fbar, weight_ * r.value, weight_ * r.error_estimate, r.evaluations};
}

ProbabilityPoint CrushingProbability::probability_nested(double fbar) {
  check_fbar(fbar);
  const stats::Distribution& h = model_.strength.distribution();
  const double inv = 1.0 / fbar;
  const ForcePdf& g = g_;
  Integrator& inner = inner_;
  auto tail = [&](double x) {
    auto density = [&](double u) { return g.pdf(u); };
    return inner.integrate(density, std::max(0.0, x), std::numeric_limits<double>::infinity())
        .value;
  };
  auto integrand = [&](double phi) {
    const double hp = h.pdf(phi);
    return hp == 0.0 ? 0.0 : hp * tail(phi * inv);
  };
  const QuadratureResult r =
      outer_.integrate(integrand, model_.strength.min(), model_.strength.max());
  return {fbar, weight_ * r.value, weight_ * r.error_estimate, r.evaluations};
}

std::vector<ProbabilityPoint> CrushingProbability::curve(std::span<const double> fbar) {
  std::vector<ProbabilityPoint> out;
  out.reserve(fbar.size());
  for (double f : fbar) out.push_back(probability(f));
  return out;
}

double CrushingProbability::limit() const {
  return g_.area() * weight_ * model_.strength.mass();
}

BreakageLimit CrushingProbability::breakage_limit(double level) {
  if (!(level > 0.0 && level < 1.0))
    throw InputError("CrushingProbability::breakage_limit: level is " + number_text(level) +
                     ", but must be in (0, 1)");
  BreakageLimit out{level, std::nullopt};
  if (level >= limit()) return out;
  // P(Fbar) rises from 0 to limit(); search in s = log Fbar. Start at the scale of the strengths.
  const StrengthModel& s = model_.strength;
  const double scale = std::isfinite(s.max()) ? s.max() : s.distribution().quantile(0.999);
  auto excess = [&](double log_f) { return probability(std::exp(log_f)).probability - level; };
  double lo = std::log(scale), hi = lo;
  double f_lo = excess(lo), f_hi = f_lo;
  for (int i = 0; i < 200 && f_hi <= 0.0; ++i) f_hi = excess(hi += std::log(4.0));
  for (int i = 0; i < 200 && f_lo >= 0.0; ++i) f_lo = excess(lo -= std::log(4.0));
  if (f_hi <= 0.0 || f_lo >= 0.0)
    throw ComputationError("CrushingProbability::breakage_limit: could not bracket P = " +
                           number_text(level) + " between Fbar = " + number_text(std::exp(lo)) +
                           " and " + number_text(std::exp(hi)) + " N");
  std::uintmax_t iterations = 200;
  // 40 bits: the root in log Fbar to ~1e-12, well inside P's own 1e-10 accuracy.
  const auto [a, b] = boost::math::tools::toms748_solve(
      excess, lo, hi, f_lo, f_hi, boost::math::tools::eps_tolerance<double>(40), iterations);
  if (iterations >= 200)
    throw ComputationError(
        "CrushingProbability::breakage_limit: TOMS 748 did not converge for P = " +
        number_text(level));
  out.fbar = std::exp(0.5 * (a + b));
  return out;
}

double grain_probability(double p, int contacts) {
  if (!(p >= 0.0 && p <= 1.0))
    throw InputError("grain_probability: p is " + number_text(p) + ", but must be in [0, 1]");
  if (contacts < 1)
    throw InputError("grain_probability: contacts is " + std::to_string(contacts) +
                     ", but must be >= 1");
  if (p == 1.0) return 1.0;
  // 1 - (1-p)^N without cancellation for small p.
  return -std::expm1(static_cast<double>(contacts) * std::log1p(-p));
}

}  // namespace mixlab::prob
