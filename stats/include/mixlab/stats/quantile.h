#pragma once
// Sample quantiles of type 7 (Hyndman & Fan 1996; R's default, numpy.quantile's default
// "linear"): for n values sorted ascending, x[0] <= ... <= x[n-1], and h = (n - 1) p (0-based),
//   Q(p) = x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]),   and Q(p) = x[n-1] when
// floor h = n - 1 (p = 1, or n = 1).
// Q has the unit of the values. The one implementation for stats, prob and the apps.
#include <span>
#include <vector>

namespace mixlab::stats {

/// The type-7 p-quantile of `sorted`, which must be sorted ascending (not checked). Throws
/// InputError when `sorted` is empty or p is not in [0, 1].
double quantile_type7_sorted(std::span<const double> sorted, double p);

/// The type-7 p-quantile of `values` in any order (sorts its copy). Throws as above.
double quantile_type7(std::vector<double> values, double p);

}  // namespace mixlab::stats
