#pragma once
// Reading a lab test's snapshot: where and how bonds broke (the failure mode), and the horizontal
// stress across the loaded diameter (the elastic check of the splitting tests).
//
// Coordinates are those of the lab models (protocol.h): the specimen is centred on the origin and
// loaded along y, so the loaded diameter (or the loading axis of the UCS) is x = 0.
#include <array>
#include <cstddef>
#include <string_view>

#include "mixlab/dem/measure.h"
#include "mixlab/dem/model.h"
#include "mixlab/dem/types.h"

namespace mixlab::dem::lab {

/// Where a test's broken bonds say it failed. The thresholds are the documented rule of
/// classify_failure(); the label is for a human reading the result, the counts are the data.
///   none:            no bond broke
///   axial_split:     most breaks lie in the band |x| < band_half_width around the loading axis
///                    and away from the platens (a splitting crack along the loaded diameter)
///   platen_crushing: most breaks lie near the platens (a platen artefact in a Brazilian test;
///                    see docs/design.md "Known behaviour of pixel lattices")
///   distributed:     neither (shear bands, diffuse damage)
enum class FailurePattern : std::uint8_t { none, axial_split, platen_crushing, distributed };
std::string_view to_string(FailurePattern pattern);

struct BreakCounts {
  std::size_t tension = 0;
  std::size_t shear = 0;
  /// Broken bonds whose disks have since separated: the snapshot lists only touching or bonded
  /// contacts, so how they broke is no longer known.
  std::size_t separated = 0;
  std::size_t total() const { return tension + shear + separated; }
};

struct FailureMode {
  std::array<std::size_t, 3> initial_bonds{};  // AA, MM, AM bonds at the start
  std::array<BreakCounts, 3> by_type{};        // AA, MM, AM (indexed like ContactType)
  // Bonds across stone-on-stone contacts (materials [stone_contacts]; AA bonds whose disks belong
  // to two grains): counted here, not in by_type's AA, which is cracking inside a grain.
  std::size_t initial_stone_bonds = 0;
  BreakCounts stone_contacts;
  BreakCounts all;
  BreakCounts near_platens;  // contact point within near_platen_depth of the top or bottom
  BreakCounts central;       // |y| < central_half_height
  BreakCounts axial_band;    // |x| < band_half_width (any y)
  FailurePattern pattern = FailurePattern::none;
};

/// Regions, in m, of a specimen of half-height `half_height` centred on the origin.
struct FailureRegions {
  double half_height = 0.0;          // m: R for a disk, H/2 for the UCS rectangle
  double near_platen_depth = 0.0;    // m, measured from the top and from the bottom
  double central_half_height = 0.0;  // m
  double band_half_width = 0.0;      // m
};

/// The default regions: near the platens = within 0.25 * half_height of the top or bottom,
/// central = |y| < 0.5 * half_height, axial band = |x| < 0.1 * half_height (a fifth of the
/// radius: wide enough for a crack that wanders by a few pixels at 0.5 mm, narrow against the
/// specimen).
FailureRegions regions_for(double half_height);

/// Counts the bonds of `model` (the initial bonds) that are no longer intact in `snapshot`, by
/// type, mode and region (at the midpoint of the two disks' current positions), and labels
/// the pattern: axial_split when axial_band >= 0.5 of all breaks and near_platens < 0.5;
/// platen_crushing when near_platens >= 0.5; distributed otherwise.
FailureMode classify_failure(const Model& model, const Snapshot& snapshot,
                             const FailureRegions& regions);

/// The mean horizontal stress (Pa, tension positive) carried across the vertical diameter x = 0 by
/// the intact bonds whose contact point lies within |x| < pixel/2 and |y| < half_window and whose
/// normal is within 25 degrees of horizontal: mean(-Fn) / (pixel * thickness), i.e. the bond force
/// per contact width d and thickness t (square lattice: one horizontal bond per row). Throws
/// DemInputError when no bond qualifies or a size is not > 0.
double central_horizontal_stress(const Snapshot& snapshot, double pixel_m, double thickness_m,
                                 double half_window_m);

}  // namespace mixlab::dem::lab
