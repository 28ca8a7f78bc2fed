#pragma once
// Probability that an aggregate contact bond breaks (crushing probability), seed eq. 5.8 after
// Marketos & Bolton (2007):
//
//   P(Fbar) = int_{phi_min}^{phi_max} h(phi) * T(phi / Fbar) dphi,  T(x) = int_x^inf g(u) du,
//
// with g the force PDF of the normalised maximum contact force (force_pdf.h), h the PDF of the
// bond strength phi (N) restricted to [phi_min, phi_max], and Fbar (N) the mean maximum contact
// force. The inner integral is T's closed form; the outer one is adaptive Gauss-Kronrod
// (quadrature.h), up to phi = Fbar x_cut where T(x_cut) = 1e-30 T(0), the rest bounded by
// T(x_cut) S_h(Fbar x_cut) and integrated too unless that bound is negligible.
// probability_nested() does the inner integral by QAGIU too: the cross-check.
//
// Conventions (the seed's coefficients do not define normalised PDFs, so every result says
// which one it used):
//   ForcePdfConvention::as_given    g as given (area T(0) may differ from 1, e.g. 0.05 - 0.21)
//   ForcePdfConvention::normalized  g / T(0)
//   StrengthConvention::truncated     h restricted to [min, max], not rescaled (the seed's eq.)
//   StrengthConvention::renormalized  h / mass, mass = H(max) - H(min)
// As Fbar -> inf, T(phi/Fbar) -> T(0) for phi >= 0, so P -> area_eff * mass_eff (limit()), with
// area_eff = 1 for normalized g and mass_eff = 1 for renormalized h.
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "mixlab/prob/force_pdf.h"
#include "mixlab/prob/quadrature.h"
#include "mixlab/stats/distribution.h"

namespace mixlab::prob {

enum class ForcePdfConvention { as_given, normalized };
enum class StrengthConvention { truncated, renormalized };
std::string_view to_string(ForcePdfConvention convention);  // "as_given" | "normalized"
std::string_view to_string(StrengthConvention convention);  // "truncated" | "renormalized"

/// The bond-strength PDF h (N) restricted to [min, max] (N).
class StrengthModel {
 public:
  /// Throws InputError when min is negative or not finite, max <= min (max may be +inf), h
  /// has no mass on [min, max], or h cannot be represented in double there (its density at the
  /// range's median or its mean is not finite; the message lists h's parameters).
  StrengthModel(stats::Distribution h, double min, double max);
  /// The range [max(0, support lower), support upper] of h.
  explicit StrengthModel(stats::Distribution h);

  const stats::Distribution& distribution() const { return h_; }
  double min() const { return min_; }
  double max() const { return max_; }
  double mass() const { return mass_; }  // H(max) - H(min)

 private:
  stats::Distribution h_;
  double min_ = 0.0;
  double max_ = 0.0;
  double mass_ = 0.0;
};

struct CrushingModel {
  ForcePdf force;
  StrengthModel strength;
  ForcePdfConvention force_convention = ForcePdfConvention::as_given;
  StrengthConvention strength_convention = StrengthConvention::truncated;
};

struct CrushingOptions {
  /// Default: GK41 at 1e-10 relative. The integrand is smooth; GK41 needed the fewest
  /// evaluations over a 1,000-point curve of the seed's cases (GK21..GK61 compared).
  QuadratureOptions outer{1e-10, 0.0, 1000, KronrodRule::gk41};
  /// Inner QAGIU of probability_nested() only; tighter than the outer tolerance so that the
  /// cross-check measures the outer quadrature and the closed form, not the inner one.
  QuadratureOptions nested_inner{1e-13, 0.0, 1000, KronrodRule::gk61};
};

struct ProbabilityPoint {
  double fbar = 0.0;  // N
  double probability = 0.0;
  double error_estimate = 0.0;  // the outer quadrature's estimate (absolute)
  std::size_t evaluations = 0;  // integrand evaluations of the outer quadrature
};

struct BreakageLimit {
  double probability = 0.0;
  std::optional<double> fbar;  // N; nullopt when the level is not below limit()
};

/// Evaluates P for one model. Owns quadrature workspaces: one object per thread.
class CrushingProbability {
 public:
  explicit CrushingProbability(CrushingModel model, CrushingOptions options = {});

  const CrushingModel& model() const { return model_; }
  /// g with the model's convention applied (normalized() or as given).
  const ForcePdf& effective_force_pdf() const { return g_; }
  /// 1 for truncated h, 1 / mass for renormalized h.
  double strength_weight() const { return weight_; }

  /// P(fbar) with T in closed form. Throws InputError for fbar <= 0 or not finite.
  ProbabilityPoint probability(double fbar);
  /// P(fbar) with T by adaptive quadrature as well (slow; the cross-check).
  ProbabilityPoint probability_nested(double fbar);
  std::vector<ProbabilityPoint> curve(std::span<const double> fbar);

  /// lim_{Fbar -> inf} P = area_eff * mass_eff (closed form).
  double limit() const;
  /// The Fbar (N) at which P reaches `level` (0 < level < 1), by TOMS 748 in log Fbar to a
  /// relative 1e-12 (P is increasing in Fbar); nullopt when level >= limit().
  BreakageLimit breakage_limit(double level);

 private:
  CrushingModel model_;
  ForcePdf g_;
  double weight_ = 1.0;
  double x_cut_ = 0.0;        // T(x_cut) = 1e-30 T(0): where the outer integrand is negligible
  double tail_at_cut_ = 0.0;  // T(x_cut)
  Integrator outer_;
  Integrator inner_;
};

/// Probability that a grain with `contacts` bonded contacts loses at least one bond,
/// 1 - (1 - p)^contacts, ASSUMING the contacts break independently (the seed's own caveat: at
/// high load breakages are not independent). Throws InputError for p outside [0, 1] or
/// contacts < 1.
double grain_probability(double p, int contacts);

}  // namespace mixlab::prob
