#pragma once
// Crack patterns (seed chapter VI, tables 6.2 and 6.3): broken bonds by contact type and the
// energy to the peak.
//
// A crack is a bond of the initial model that is no longer intact: cohesive in the aggregate (AA),
// cohesive in the matrix (MM) or adhesive at the interface (AM). The snapshot lists only touching
// or bonded contacts, so a broken bond whose disks separated is absent from it; the count is
// therefore taken over the model's bonds (every bond not listed as intact is broken).
#include <array>
#include <cstddef>
#include <vector>

#include "mixlab/dem/lab/protocol.h"
#include "mixlab/dem/measure.h"
#include "mixlab/dem/model.h"

namespace mixlab::analyses {

struct CrackCounts {
  std::array<std::size_t, 3> initial{};  // AA, MM, AM bonds of the model
  std::array<std::size_t, 3> broken{};   // AA, MM, AM
  std::size_t total_broken = 0;
  /// broken[k] / total_broken * 100, so the three add up to 100 (all 0 when nothing broke).
  std::array<double, 3> percent{};
  /// broken[k] / initial[k] * 100 (0 for a type without bonds).
  std::array<double, 3> percent_of_initial{};
};

/// The cracks of `snapshot` against the bonds of `model` (the model the run started from).
/// Throws AnalysisInputError when a bond names a disk the snapshot does not have.
CrackCounts count_cracks(const dem::Model& model, const dem::Snapshot& snapshot);

/// Energy density to the peak (seed section 6.4: "the area under the stress-strain curve taken up
/// to ... Case I"), J/m^3: the trapezoid rule over the recorded curve from its first point to
/// curve[peak_index] of stress = strength_from_load(test, P) (2P/(pi D t) for the splitting tests,
/// P/(W t) for the UCS) against strain = u / size (platen closing over D, or H). Throws
/// AnalysisInputError for an empty curve, peak_index out of range or a size that is not > 0.
double energy_to_peak(const std::vector<dem::lab::LoadPoint>& curve, std::size_t peak_index,
                      dem::lab::LabTest test, double size_m, double width_m, double thickness_m);

}  // namespace mixlab::analyses
