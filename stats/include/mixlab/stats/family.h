#pragma once
// Distribution families as data. A family is one FamilyTraits record: its name, its parameters
// (names and kinds, in constructor order), its distribution functions and its estimators.
// Distribution (distribution.h) and fit (fit.h) work only through the record, so a family is
// added by writing one record; the built-in records are in stats/src/families.cpp, one entry per
// family, each a small type in the manner of Boost.Math's distributions.
//
// A Family is a handle to a record: a value that compares equal when it refers to the same record.
// The built-in families are the constants Family::normal, ..., Family::gamma3 (see
// distribution.h for their parametrisations); a family defined elsewhere (a test's) is
// Family(its_record), usable with Distribution, fit() and the goodness-of-fit functions alike.
// Records are immutable and must outlive every Family that refers to them (a namespace-scope
// constant does).
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mixlab::stats {

struct FitOptions;
class Distribution;

/// What a parameter may be, and how an estimator measures a change in it.
enum class ParameterKind {
  /// Any real (a location such as a mean). Convergence and differencing steps are measured on
  /// the family's scale, its second parameter, not on the location's own magnitude.
  location,
  /// > 0 (a scale, shape, rate or mean of a positive variable); steps relative to its magnitude.
  positive,
  /// > the first parameter (the uniform's max); steps measured like a location.
  above_first,
  /// Any real: the location of a shifted family, always its last parameter. The family is then
  /// the family of its other parameters applied to x - shift, and its distribution functions
  /// below see y = x - shift. Steps are measured on the gap between min(x) and the shift.
  shift,
};

/// Why an estimator stopped, in the manner of Ceres' Solver::Summary.
struct FitSummary {
  bool converged = false;
  int iterations = 0;   // 0 for closed forms
  std::string message;  // e.g. "closed form", "converged: relative step 3e-12 < 1e-10"
};

/// Parameters in constructor order, and how the estimator that produced them stopped.
struct ParameterEstimate {
  std::vector<double> parameters;
  FitSummary summary;
};

/// One family. The distribution functions take the parameters p (already checked against
/// parameter_kinds by the Distribution constructor) and y = x - shift (y = x without a shift
/// parameter). The Distribution members answer NaN arguments, x outside the support and the
/// quantile at p = 0 and 1 themselves, so these see only y in the support (its ends included,
/// for pdf and log_pdf) and q in (0, 1).
struct FamilyTraits {
  std::string_view name;                              // command line and JSON spelling
  std::span<const std::string_view> parameter_names;  // constructor order
  std::span<const ParameterKind> parameter_kinds;     // the same order and length
  /// True when the support is x > 0 (or x >= 0) with no shift parameter: fits need data > 0.
  bool positive_data = false;

  double (*support_lower)(std::span<const double> p);  // of y; may be -inf
  double (*support_upper)(std::span<const double> p);  // of y; may be +inf
  double (*pdf)(std::span<const double> p, double y);
  double (*log_pdf)(std::span<const double> p, double y);  // accurate far in the tails
  double (*cdf)(std::span<const double> p, double y);
  double (*sf)(std::span<const double> p, double y);  // 1 - cdf, accurate in the upper tail
  double (*quantile)(std::span<const double> p, double q);
  double (*mean)(std::span<const double> p);  // of y
  double (*sd)(std::span<const double> p);
  /// Sum of log_pdf over the data, for a family with a faster form than that sum (the same
  /// value); nullptr: Distribution's log_likelihood sums log_pdf.
  double (*log_likelihood)(const Distribution& dist, std::span<const double> data) = nullptr;

  /// Maximum likelihood for x (at least 3 finite values, not all equal, > 0 with positive_data).
  /// Throws ComputationError when a solver does not converge.
  ParameterEstimate (*mle)(std::span<const double> x, const FitOptions& options);
  /// Method of moments for the same x: the parameters that reproduce the sample mean and
  /// variance (and skewness with a shift parameter). Throws ComputationError when none do.
  /// nullptr: the family has none, and fit with FitMethod::moments throws InputError.
  std::vector<double> (*moments)(std::span<const double> x) = nullptr;
  /// Why the observed information gives no standard errors for the MLE (a non-regular model);
  /// empty when it does.
  std::string_view standard_errors_undefined = {};

  /// True when the last parameter is a ParameterKind::shift.
  bool shifted() const {
    return !parameter_kinds.empty() && parameter_kinds.back() == ParameterKind::shift;
  }
};

namespace detail {
extern const FamilyTraits normal_family, lognormal_family, weibull_family, gamma_family,
    exponential_family, logistic_family, gumbel_family, loglogistic_family, rayleigh_family,
    inverse_gaussian_family, uniform_family, weibull3_family, lognormal3_family, gamma3_family;
}  // namespace detail

class Family {
 public:
  constexpr explicit Family(const FamilyTraits& traits) : traits_(&traits) {}
  constexpr const FamilyTraits& traits() const { return *traits_; }
  friend constexpr bool operator==(Family a, Family b) { return a.traits_ == b.traits_; }

  static const Family normal, lognormal, weibull, gamma, exponential, logistic, gumbel, loglogistic,
      rayleigh, inverse_gaussian, uniform, weibull3, lognormal3, gamma3;

 private:
  const FamilyTraits* traits_;
};

inline constexpr Family Family::normal{detail::normal_family};
inline constexpr Family Family::lognormal{detail::lognormal_family};
inline constexpr Family Family::weibull{detail::weibull_family};
inline constexpr Family Family::gamma{detail::gamma_family};
inline constexpr Family Family::exponential{detail::exponential_family};
inline constexpr Family Family::logistic{detail::logistic_family};
inline constexpr Family Family::gumbel{detail::gumbel_family};
inline constexpr Family Family::loglogistic{detail::loglogistic_family};
inline constexpr Family Family::rayleigh{detail::rayleigh_family};
inline constexpr Family Family::inverse_gaussian{detail::inverse_gaussian_family};
inline constexpr Family Family::uniform{detail::uniform_family};
inline constexpr Family Family::weibull3{detail::weibull3_family};
inline constexpr Family Family::lognormal3{detail::lognormal3_family};
inline constexpr Family Family::gamma3{detail::gamma3_family};

/// Every built-in family, in the order of the table in distribution.h.
std::span<const Family> all_families();

/// "normal", "lognormal", ..., "gamma3": the names used on the command line and in JSON.
std::string_view to_string(Family family);
/// The built-in family of that name; throws InputError listing the known names.
Family parse_family(std::string_view name);
/// The names of all_families(), joined by `separator` (for help texts and error messages).
std::string family_names(std::string_view separator = ", ");

/// Parameter names of a family, in constructor order.
std::span<const std::string_view> parameter_names(Family family);
/// Number of parameters of a family.
std::size_t parameter_count(Family family);
/// FamilyTraits::positive_data: lognormal, weibull, gamma, exponential, loglogistic, rayleigh,
/// inverse_gaussian among the built-in families.
bool requires_positive_data(Family family);

}  // namespace mixlab::stats
