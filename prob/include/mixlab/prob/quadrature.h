#pragma once
// Adaptive Gauss-Kronrod quadrature (GSL's QUADPACK: QAG on finite intervals, QAGIU on
// [lo, inf)) for any callable double(double). The value comes back with QUADPACK's error
// estimate, the number of integrand evaluations and of subintervals used.
//
// GSL's default error handler aborts the process. The library switches it off once (a
// function-local static, so the first call from any thread does it, thread-safely) and turns
// every nonzero status into an exception: a tolerance that cannot be reached is a
// ComputationError naming the interval, the tolerance and GSL's reason. Note that switching the
// handler off is process-wide (GSL keeps one handler); mixlab never relies on the abort.
#include <cstddef>
#include <memory>
#include <type_traits>

namespace mixlab::prob {

/// Switches GSL's abort-on-error handler off (idempotent, thread-safe); called by every entry
/// point of this library that calls GSL.
void ensure_gsl_errors_are_status_codes();

enum class KronrodRule { gk15, gk21, gk31, gk41, gk51, gk61 };

struct QuadratureOptions {
  double relative_tolerance = 1e-10;  // requested |error| <= max(abs, rel * |value|)
  double absolute_tolerance = 0.0;
  std::size_t max_intervals = 1000;      // QUADPACK workspace size (subdivision limit)
  KronrodRule rule = KronrodRule::gk61;  // QAG only; QAGIU always uses GK15 on its mapping
};

struct QuadratureResult {
  double value = 0.0;
  double error_estimate = 0.0;  // QUADPACK's estimate of |value - exact|
  std::size_t evaluations = 0;
  std::size_t intervals = 0;
};

/// Owns a QUADPACK workspace, reused across calls (one per thread; not thread-safe).
class Integrator {
 public:
  explicit Integrator(QuadratureOptions options = {});
  ~Integrator();
  Integrator(Integrator&&) noexcept;
  Integrator& operator=(Integrator&&) noexcept;
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  const QuadratureOptions& options() const { return options_; }

  /// int_lo^hi f; lo < hi finite, or hi = +inf (QAGIU). lo == hi gives 0. Throws InputError for
  /// lo > hi or a non-finite lo, ComputationError when GSL reports failure (the message names
  /// the interval, the tolerance and GSL's reason).
  template <class F>
  QuadratureResult integrate(F&& f, double lo, double hi) {
    Trampoline t{&call<std::remove_reference_t<F>>, &f, 0};
    return integrate_impl(t, lo, hi);
  }

  struct Trampoline {
    double (*fn)(double, void*);
    void* object;
    std::size_t count;
  };

 private:
  template <class F>
  static double call(double x, void* object) {
    return (*static_cast<F*>(object))(x);
  }
  QuadratureResult integrate_impl(Trampoline& t, double lo, double hi);

  QuadratureOptions options_;
  struct Workspace;
  std::unique_ptr<Workspace> workspace_;
};

}  // namespace mixlab::prob
