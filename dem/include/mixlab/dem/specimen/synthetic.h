#pragma once
// Synthetic specimens from a gradation, for users without an image (docs/design.md "Specimens").
//
// Aggregates are random convex polygons, placed without overlap inside the test geometry until
// the aggregate area fraction reaches a target. The recipe:
//   * Size classes: the coarse sieve intervals [s_{k+1}, s_k) of the gradation down to the cut-off
//     sieve (gradation.h). Interval k holds the mass fraction w_k = (P(s_k) - P(s_{k+1})) /
//     (100 - P(cut)) of the coarse aggregate; mass ~ area, so it receives w_k of the target
//     aggregate area A* = target_area_fraction * specimen area.
//   * Budget: intervals are filled largest first, each up to the CUMULATIVE target
//     (w_1 + ... + w_k) A*, so an interval that over- or undershoots by part of a grain is
//     corrected by the next one and the percent passing at every sieve stays within about half a
//     grain of the target. A polygon is added while that brings the placed area closer to the
//     budget (placed + a / 2 <= budget).
//   * Shape: n vertices (uniform in [min_vertices, max_vertices]) at jittered equal angles with
//     radii in [0.6, 1] of a circle, stretched along x by an elongation uniform in
//     [1, max_elongation], randomly rotated, convex hull, scaled to the area pi d^2 / 4 of its
//     equivalent diameter d, drawn uniformly in the interval. Rasterised by pixel centres (a
//     pixel is aggregate when its centre is inside the polygon) and reduced to its largest
//     4-connected part. A shape whose rasterised equivalent diameter falls outside its interval is
//     redrawn, so the measured gradation sees every grain in the interval it was drawn for.
//   * Placement: within an interval, largest first, at uniformly random whole-pixel offsets; a
//     position is accepted when every pixel of the polygon is inside the geometry and no pixel is
//     an 8-neighbour of (or on) an already placed grain, so grains keep at least one pixel of
//     matrix between them and stay separate grains (and separate DEM clumps).
//   * Stone-on-stone contacts (touch_probability p > 0): each placed grain is, with probability p,
//     slid from its gap-keeping position in whole-pixel steps toward the centre of the nearest
//     grain placed before it until the next step would overlap a grain or leave the geometry
//     (then, if it touches only at a corner, one pixel along x or y into edge contact where that
//     is free). The grains stay separate grains (Raster grain labels), and their shared pixel
//     edges are stone-on-stone contacts (specimen_model leaves them unbonded). p is a packing
//     parameter of the mixture's design: an open-graded or stone-matrix coarse skeleton touches
//     throughout (p near 1), a dense-graded mix less (data/gradations/volumetrics.csv). p = 0
//     draws nothing extra: the specimen has the bits it had before contacts existed.
//   * If an interval cannot place its polygons (max_failed_polygons in a row fail after
//     placement_trials positions each), the remaining area passes to the next interval; if the
//     last interval cannot, the target is not reached and SynthesisReport says by how much.
// Default target 0.45, for a typical dense mix. Delesse's principle (area fraction = volume
// fraction) with about 85 % aggregate by volume and 58-89 % of it coarser than 2.36 mm (the
// shipped gradations) would give 0.5-0.75, but a section cuts most particles off their widest
// plane, so many coarse particles show as cuts below the cut-off; and random sequential placement
// of these polygons with a one-pixel gap jams near 0.6 (Superpave-C at 0.5 mm reaches about
// 0.61). 0.45 is a conservative working value; set it from an image of the mix when there is one.
//   * Air voids (void_fraction > 0): after the aggregates, void_fraction of the inside pixels are
//     turned from matrix into void, by one of two recipes (VoidPlacement):
//     - interstitial (default): the matrix pixels farthest from any aggregate go first: in
//       decreasing order of their distance to the nearest aggregate pixel (3-4 chamfer distance
//       in pixels) plus a jitter uniform in [0, 1) pixel (random tie-breaking, rough pore
//       walls). This is where the voids of an open-graded mix sit: the mastic (binder and the
//       few fines) coats the stones and bridges them where they nearly touch, and the pores are
//       the rest of each interstice, largest where the stones are farthest apart. Narrow gaps
//       between stones keep their matrix, so the load paths between neighbouring stones (the
//       stone-on-stone skeleton of a PFC, which this generator's one-pixel gap otherwise
//       replaces by mortar) survive. It has no free parameter.
//     - clustered: clusters seeded uniformly in the matrix, each grown by 4-neighbour matrix
//       pixels drawn uniformly from its frontier up to the pixel count of a circle of diameter
//       void_cluster_diameter_m (at least 1 pixel); clusters that meet merge. Voids anywhere in
//       the mortar, also in the narrow gaps: at 20 % voids the mortar becomes a web of
//       one-pixel strands (docs/analyses.md measures what that does to strength).
//     Aggregate pixels are never touched, so the gradation and achieved_area_fraction are those
//     of the void-free specimen.
//     One body: a matrix pixel becomes void only if its solid (matrix or aggregate) 4-neighbours
//     stay connected to each other without it: at once when they are connected through its
//     8-neighbourhood ring (consecutive ring pixels are 4-adjacent), else by a breadth-first
//     search over the solid pixels around it. So the solid pixels stay ONE 4-connected set:
//     every disk of the DEM specimen stays bonded to the rest (specimen_model bonds 4-neighbours
//     only and would keep an isolated island as loose disks). The ring test alone would also
//     forbid two pores to merge (it preserves topology) and leave one-pixel walls between them;
//     the search lets pores join into the connected pore space of an open-graded mix.
//     A refused pixel is skipped (clustered: dropped as a seed and from the frontier;
//     interstitial: tried again in the next pass, after its neighbours changed). When the matrix
//     runs out of removable pixels before the target, SynthesisReport says how far it got.
//     void_fraction 0 draws nothing from the engine: the specimen has the bits it had before voids
//     existed.
// Randomness: only from the passed engine, through our own mapping of its 64-bit output to
// [0, 1) (top 53 bits times 2^-53), never std::*_distribution, so a seed gives the same bits on
// every platform.
#include <random>
#include <vector>

#include "mixlab/dem/specimen/geometry.h"
#include "mixlab/dem/specimen/gradation.h"
#include "mixlab/dem/specimen/raster.h"

namespace mixlab::dem::specimen {

/// Where the air voids go (see the recipe above).
enum class VoidPlacement { interstitial, clustered };

struct SynthesisOptions {
  Geometry geometry = Geometry::disk100;  // `full` is not allowed (no size)
  double pixel_size_m = 0.5e-3;
  double target_area_fraction = 0.45;      // in (0, 0.9]
  double cutoff_m = 2.36e-3;               // finer material is matrix
  double area_fraction_tolerance = 0.005;  // target_reached when achieved >= target - tolerance
  int min_vertices = 5;
  int max_vertices = 10;
  double max_elongation = 1.5;     // >= 1
  int placement_trials = 400;      // random positions tried per polygon
  int max_failed_polygons = 40;    // consecutive unplaceable polygons that end an interval
  int max_shape_redraws = 20;      // redraws of a shape whose raster size left its interval
  double touch_probability = 0.0;  // in [0, 1]: share of grains slid into contact
  double void_fraction = 0.0;      // air voids / inside pixels, in [0, 0.5]
  VoidPlacement void_placement = VoidPlacement::interstitial;
  // > 0, clustered only: equivalent diameter of one cluster (m). 3 mm, of the order of the finest
  // coarse stones (2.36-4.75 mm) whose interstices hold the pores; 2 pixels at 2 mm.
  double void_cluster_diameter_m = 3e-3;
  double void_fraction_tolerance = 0.005;  // void_target_reached when achieved >= target - this
};

/// What one size interval received.
struct IntervalReport {
  double upper_m = 0.0;
  double lower_m = 0.0;
  double target_area_m2 = 0.0;  // w_k A*
  double placed_area_m2 = 0.0;  // rasterised area of its grains
  int grains = 0;
  int failed_polygons = 0;  // polygons that found no position
};

struct SynthesisReport {
  double target_area_fraction = 0.0;
  double achieved_area_fraction = 0.0;  // aggregate pixels / inside pixels
  bool target_reached = false;
  int grains = 0;
  std::vector<IntervalReport> intervals;  // largest first
  std::size_t touching_pairs = 0;         // pairs of grains sharing a pixel edge (raster.h)
  double contacts_per_grain = 0.0;        // mean number of grains each grain touches
  double contact_length_m = 0.0;          // total length of the shared edges
  double target_void_fraction = 0.0;
  double achieved_void_fraction = 0.0;  // void pixels / inside pixels
  bool void_target_reached = true;
  int void_clusters = 0;  // clustered: clusters started (before merging); else 0
  int void_pores = 0;     // 4-connected components of the void phase
};

struct SyntheticSpecimen {
  Raster raster;
  SynthesisReport report;
};

/// Throws SpecimenInputError for bad options (named). Deterministic for a given engine state.
SyntheticSpecimen synthesize_specimen(const Gradation& gradation, const SynthesisOptions& options,
                                      std::mt19937_64& engine);

}  // namespace mixlab::dem::specimen
