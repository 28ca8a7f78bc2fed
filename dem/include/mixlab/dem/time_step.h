#pragma once
// The critical (stable) time step of the leapfrog integration (docs/design.md "DEM contact-bond
// model"), in s. The one place both the Simulation (simulation.h) and the lab protocol
// (lab/protocol.h) compute it.
//
// One free disk of mass m (kg) and moment of inertia I (kg m^2), whose contacts give it the
// translational stiffness kt = sum_c max(Kn_c, Ks_c) (N/m) and the rotational stiffness
// kr = sum_c Ks_c r^2 (N m), has the critical step
//   min( sqrt(m / kt), sqrt(I / kr) ),
// each term only where its stiffness is > 0. I and kr may both be given divided by r^2.
//
// A model's step reduces its disks' steps by a rule, and the two users differ on purpose:
//  - minimum: the Simulation's own estimate (dt = safety * minimum), so that every disk of a run
//    with real masses is stable;
//  - median: the lab protocol's quasi-static runs, whose density scaling then gives every free disk
//    the mass that makes its own step equal dt, so no disk needs dt below its step for stability.
//    The median keeps dt at a typical disk's real step, where the minimum would make every run
//    as many times longer as its stiffest or lightest disk is faster than the typical one.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace mixlab::dem {

/// How critical_time_step reduces the disks' steps (see the header comment).
enum class StepReduction { minimum, median };

/// The critical step of one disk (s): min(sqrt(m / kt), sqrt(I / kr)), a term only where its
/// stiffness is > 0; +inf when neither is. m in kg, kt in N/m, I in kg m^2, kr in N m (or I and
/// kr both divided by r^2).
inline double disk_critical_step(double m, double kt, double inertia, double kr) {
  double step = std::numeric_limits<double>::infinity();
  if (kt > 0.0) step = std::sqrt(m / kt);
  if (kr > 0.0) step = std::min(step, std::sqrt(inertia / kr));
  return step;
}

/// The disks' critical steps (s) reduced by `rule`: the smallest, or the median (for an even
/// count the upper one, element n / 2 in ascending order). +inf when `disk_steps` is empty.
inline double critical_time_step(std::vector<double> disk_steps, StepReduction rule) {
  if (disk_steps.empty()) return std::numeric_limits<double>::infinity();
  if (rule == StepReduction::minimum)
    return *std::min_element(disk_steps.begin(), disk_steps.end());
  const auto mid = disk_steps.begin() + static_cast<std::ptrdiff_t>(disk_steps.size() / 2);
  std::nth_element(disk_steps.begin(), mid, disk_steps.end());
  return *mid;
}

}  // namespace mixlab::dem
