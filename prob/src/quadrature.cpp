#include "mixlab/prob/quadrature.h"

#include <cmath>
#include <cstdio>
#include <string>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include "mixlab/prob/errors.h"

namespace mixlab::prob {
namespace {

int gsl_key(KronrodRule rule) {
  switch (rule) {
    case KronrodRule::gk15:
      return GSL_INTEG_GAUSS15;
    case KronrodRule::gk21:
      return GSL_INTEG_GAUSS21;
    case KronrodRule::gk31:
      return GSL_INTEG_GAUSS31;
    case KronrodRule::gk41:
      return GSL_INTEG_GAUSS41;
    case KronrodRule::gk51:
      return GSL_INTEG_GAUSS51;
    case KronrodRule::gk61:
      return GSL_INTEG_GAUSS61;
  }
  return GSL_INTEG_GAUSS61;
}

double counted(double x, void* p) {
  auto* t = static_cast<Integrator::Trampoline*>(p);
  ++t->count;
  return t->fn(x, t->object);
}

}  // namespace

void ensure_gsl_errors_are_status_codes() {
  // A const function-local static: initialised exactly once, thread-safely (C++11 magic
  // statics), and never mutated afterwards.
  static const bool switched_off = [] {
    gsl_set_error_handler_off();
    return true;
  }();
  (void)switched_off;
}

struct Integrator::Workspace {
  gsl_integration_workspace* w = nullptr;
  std::size_t size = 0;
  ~Workspace() {
    if (w) gsl_integration_workspace_free(w);
  }
};

Integrator::Integrator(QuadratureOptions options)
    : options_(options), workspace_(std::make_unique<Workspace>()) {
  ensure_gsl_errors_are_status_codes();
  if (!(options_.relative_tolerance >= 0.0) || !(options_.absolute_tolerance >= 0.0) ||
      (options_.relative_tolerance == 0.0 && options_.absolute_tolerance == 0.0))
    throw InputError("Integrator: tolerances must be >= 0 and not both zero (relative " +
                     std::to_string(options_.relative_tolerance) + ", absolute " +
                     std::to_string(options_.absolute_tolerance) + ")");
  if (options_.absolute_tolerance == 0.0 && options_.relative_tolerance < 50 * 2.220446e-16)
    throw InputError("Integrator: relative_tolerance " +
                     std::to_string(options_.relative_tolerance) +
                     " is below QUADPACK's limit 50 * DBL_EPSILON = 1.1e-14");
  if (options_.max_intervals < 1)
    throw InputError("Integrator: max_intervals is 0, but must be >= 1");
  workspace_->w = gsl_integration_workspace_alloc(options_.max_intervals);
  workspace_->size = options_.max_intervals;
  if (!workspace_->w) throw ComputationError("Integrator: GSL could not allocate its workspace");
}

Integrator::~Integrator() = default;
Integrator::Integrator(Integrator&&) noexcept = default;
Integrator& Integrator::operator=(Integrator&&) noexcept = default;

QuadratureResult Integrator::integrate_impl(Trampoline& t, double lo, double hi) {
  if (!std::isfinite(lo) || std::isnan(hi) || lo > hi)
    throw InputError("Integrator::integrate: interval [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "] must have a finite lower end and lo <= hi");
  QuadratureResult r;
  if (lo == hi) return r;
  gsl_function fn{&counted, &t};
  int status = 0;
  if (std::isinf(hi)) {
    status =
        gsl_integration_qagiu(&fn, lo, options_.absolute_tolerance, options_.relative_tolerance,
                              workspace_->size, workspace_->w, &r.value, &r.error_estimate);
  } else {
    status = gsl_integration_qag(
        &fn, lo, hi, options_.absolute_tolerance, options_.relative_tolerance, workspace_->size,
        gsl_key(options_.rule), workspace_->w, &r.value, &r.error_estimate);
  }
  r.evaluations = t.count;
  r.intervals = workspace_->w->size;
  if (status != GSL_SUCCESS) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "adaptive quadrature on [%.6g, %.6g] did not reach relative tolerance %.3g "
                  "(value %.17g, error estimate %.3g, %zu subintervals): GSL: %s",
                  lo, hi, options_.relative_tolerance, r.value, r.error_estimate, r.intervals,
                  gsl_strerror(status));
    throw ComputationError(buf);
  }
  return r;
}

}  // namespace mixlab::prob
