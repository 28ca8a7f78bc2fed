#pragma once
// Calibration of contact-bond micro-parameters to lab results (seed section "DEM of aggregates",
// chapter III; docs/calibration.md), in two layers:
//
// 1. Searches on plain callables (no DEM inside), so they can be checked on closed-form responses:
//
//    search_scale      one positive parameter p and one response y(p) > 0 that grows with p:
//                      find p with |y(p)/y* - 1| <= tolerance. Steps are secants on (log p, log y)
//                      (the first one assumes y proportional to p, which is exact for the modulus
//                      of a linear lattice, E = Kn/t, and for a brittle strength against a bond
//                      strength), kept inside the bracket found so far and replaced by bisection
//                      in log p when a secant leaves it.
//    search_strengths  two bond strengths, normal n and shear s, for two strengths (UCS, tensile).
//                      Written as a level n and a ratio rho = s/n: with linear springs and no
//                      body forces, multiplying every bond strength by a factor multiplies every
//                      peak load by the same factor, so the strength ratio UCS/tensile depends on
//                      rho only. Each iteration evaluates (n, rho); rho follows a safeguarded
//                      secant on (log rho, log(UCS/tensile)), the evaluations at one rho merged
//                      into their mean residual. Each evaluation estimates the level n* = n x the
//                      geometric mean of the two strength ratios target/achieved; the next n is
//                      the geometric mean of the estimates at the current rho (all of them, so a
//                      noisy response does not make n wander). A ratio target outside what
//                      rho in [rho_min, rho_max] can give is reported as unreachable.
//
// 2. The DEM wrappers (calibrate_aggregate, calibrate_matrix) that run the virtual lab tests of
//    protocol.h on specimen models (specimen_model.h) inside those searches.
//
// Rock-core specimens (rock_core_raster): a perfect square lattice of equal disks has no Poisson
// effect (nu = 0, docs/design.md "Analytic checks"), so between platens its columns are loaded in
// pure compression, the bonds between columns carry nothing and the UCS never fails. The cores are
// therefore square lattices with a seeded fraction of their pixels left vacant (no disk), after
// Cheng et al. (2003, cited in the seed, chapter V), who deleted elements at random from their
// crushing-test models. The vacancies divert the load paths, so bonds see shear and tension and the
// core fails; the disks are the same pixel lattice as the mixture models, so the parameters
// transfer to them. The modulus is calibrated on the full lattice (the aggregate as the mixture
// model contains it).
//
// Nothing here prints: progress goes through the callbacks. A search that does not meet its
// tolerance returns a status saying why, with the best point found; it never reports a match.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "mixlab/dem/errors.h"
#include "mixlab/dem/lab/protocol.h"
#include "mixlab/dem/materials.h"
#include "mixlab/dem/specimen/raster.h"

namespace mixlab::dem::lab {

/// Bad input to a calibration (non-positive target, tolerance outside (0, 1), ...).
class CalibrationInputError : public DemInputError {
 public:
  using DemInputError::DemInputError;
};

enum class SearchStatus : std::uint8_t {
  converged,       // every response within tolerance of its target
  unreachable,     // the target lies outside what the parameter range gives
  no_failure,      // a test did not fail (reach its peak) within its step budget
  max_iterations,  // still outside tolerance after the iteration budget
};
std::string_view to_string(SearchStatus status);  // "converged", "unreachable", ...

// ---- layer 1: searches on callables ------------------------------------------------------------

struct ScaleSearchOptions {
  double tolerance = 0.02;  // on |y/y* - 1|, in (0, 1)
  std::size_t max_iterations = 10;
  double parameter_min = 0.0;  // bounds on p (> 0 when given; 0 / inf = unbounded)
  double parameter_max = 0.0;  // 0 = unbounded
};

struct ScaleStep {
  std::size_t iteration = 0;  // from 1
  double parameter = 0.0;
  double response = 0.0;
  double relative_error = 0.0;  // y/y* - 1
};

struct ScaleSearch {
  SearchStatus status = SearchStatus::max_iterations;
  double parameter = 0.0;  // best p evaluated (smallest |relative_error|)
  double response = 0.0;   // y at that p
  double relative_error = 0.0;
  std::vector<ScaleStep> steps;
  std::string reason;  // why it stopped, in words
};

/// A response at a parameter; `valid` false means the test produced no usable value (for a
/// strength: the specimen did not fail), which ends the search with SearchStatus::no_failure.
struct Response {
  double value = 0.0;
  bool valid = true;
};

/// See the file comment. Throws CalibrationInputError for target or start not finite and > 0,
/// or bad options. `on_step` (may be empty) is called after every evaluation.
ScaleSearch search_scale(const std::function<Response(double)>& response, double target,
                         double start, const ScaleSearchOptions& options = {},
                         const std::function<void(const ScaleStep&)>& on_step = {});

struct StrengthTargets {
  double compressive = 0.0;  // Pa, UCS
  double tensile = 0.0;      // Pa, splitting (Brazilian) strength
};

struct StrengthResponse {
  double compressive = 0.0;        // Pa
  double tensile = 0.0;            // Pa
  bool compressive_failed = true;  // the UCS reached a peak (post-peak drop)
  bool tensile_failed = true;
};

struct StrengthSearchOptions {
  double tolerance = 0.02;  // on each strength, in (0, 1)
  std::size_t max_iterations = 12;
  double ratio_start = 2.0;  // rho = s/n at the first evaluation
  /// The search range of rho. Below 1 the vacancy cores fail in compression by shear breakage
  /// followed by frictional crushing (their modulus collapses, e.g. 45 -> 6.5 GPa at rho = 0.5,
  /// docs/calibration.md), and UCS/tensile stops growing with rho: the range keeps the search on
  /// the branch where the ratio rises with rho.
  double ratio_min = 1.0;
  double ratio_max = 16.0;
};

struct StrengthStep {
  std::size_t iteration = 0;
  double bond_normal = 0.0;  // N
  double bond_shear = 0.0;   // N
  StrengthResponse response;
  double compressive_error = 0.0;  // achieved/target - 1
  double tensile_error = 0.0;
};

struct StrengthSearch {
  SearchStatus status = SearchStatus::max_iterations;
  StrengthStep best;  // smallest max(|compressive_error|, |tensile_error|)
  std::vector<StrengthStep> steps;
  std::string reason;
};

/// See the file comment. `response(n, s)` runs both tests at bond strengths n, s (N);
/// `normal_start` (N) is the first level. Throws CalibrationInputError for targets or start not
/// finite and > 0, or bad options (0 < ratio_min <= ratio_start <= ratio_max).
StrengthSearch search_strengths(const std::function<StrengthResponse(double, double)>& response,
                                const StrengthTargets& targets, double normal_start,
                                const StrengthSearchOptions& options = {},
                                const std::function<void(const StrengthStep&)>& on_step = {});

// ---- layer 2: the DEM calibrations -------------------------------------------------------------

/// The rock-core raster of `test` (ucs: the 50 x 50 mm rectangle, brazilian: the 50 mm disk; the
/// IDT is a mixture test and is refused) at pixel size `pixel_m`, every pixel aggregate except a
/// seeded fraction left vacant (air_void): each inside pixel is vacant with probability
/// `vacancy_fraction` (a uniform draw from the top 53 bits of one engine output), and a disk left
/// with no 4-neighbour is removed too (it would carry nothing). vacancy_fraction = 0 gives the
/// perfect lattice. Throws CalibrationInputError for a fraction outside [0, 0.5] or a bad pixel.
///
/// `pore_pixels` k > 1 clusters the vacancies into k x k pores (a coarser porosity at the same
/// fraction): every pixel of the bounding box is the top-left corner of a pore with probability
/// q = 1 - (1 - f)^(1/k^2), one engine output each, so that a pixel away from the top and left
/// edges is vacant with probability 1 - (1 - q)^(k^2) = f (pores overlap independently); pores
/// are clipped to the geometry. k = 1 is the independent-vacancy raster above, bit for bit.
/// Throws CalibrationInputError for k < 1 or k > 8.
specimen::Raster rock_core_raster(LabTest test, double pixel_m, double vacancy_fraction,
                                  std::uint64_t seed, int pore_pixels = 1);

/// A copy of `materials` with the `phase` ball stiffnesses set to kn, ks (N/m) and the series
/// stiffnesses of the contact rows that involve the phase recomputed (materials.h).
Materials with_phase_stiffness(const Materials& materials, Phase phase, double kn, double ks);

/// `mixture` with its [aggregate] table, AA contact row and [mineral_grains] replaced by those of
/// `aggregate` (after converting `aggregate` to the mixture's calibration pixel and thickness, when
/// both record them: at_resolution), and the AM series stiffness recomputed. Throws
/// CalibrationInputError when `aggregate` has no [aggregate] table.
Materials with_aggregate(const Materials& mixture, const Materials& aggregate);

// ---- the strength cores on their own: what the strength search measures, at any seed --------

/// The strength cores of one calibration point: the UCS core (rock_core_raster(ucs, ..., seed))
/// and the Brazilian disk core (rock_core_raster(brazilian, ..., seed + 1)), as calibrate_aggregate
/// builds them.
struct CoreOptions {
  double pixel_m = 2e-3;      // m, disk diameter
  double thickness_m = 0.05;  // m
  double vacancy_fraction = 0.05;
  int pore_pixels = 1;   // k x k pores (rock_core_raster)
  LabOptions ucs;        // protocol options of the UCS run
  LabOptions brazilian;  // and of the Brazilian run
};

/// The responses of one pair of cores.
struct CoreStrengths {
  std::uint64_t seed = 0;
  double compressive = 0.0;   // Pa, UCS = P/(W t)
  double tensile = 0.0;       // Pa, Brazilian 2P/(pi D t)
  double core_modulus = 0.0;  // Pa, modulus of the UCS core's linear part (vacancies included)
  bool compressive_failed = false;  // the UCS reached its post-peak drop within max_steps
  bool tensile_failed = false;
  std::size_t compressive_steps = 0, tensile_steps = 0;
};

/// UCS and Brazilian strength of the cores of `seed` with `materials` (already at the cores'
/// resolution). calibrate_aggregate evaluates exactly this at its seed, so the same materials give
/// the same bits. Throws CalibrationInputError for bad options, DemInputError from the models,
/// DemInstabilityError from the engine.
CoreStrengths core_strengths(const Materials& materials, const CoreOptions& options,
                             std::uint64_t seed);

/// An ensemble of core pairs (one per seed). The ratio of the means, not the mean of the ratios,
/// is the material's UCS/tensile ratio: each mean is an estimate of a strength over specimens,
/// and a ratio of two noisy strengths is dominated by its smallest denominators.
struct CoreEnsemble {
  std::vector<CoreStrengths> cores;
  std::size_t unfailed = 0;       // cores with a test that did not reach its post-peak drop
  double mean_compressive = 0.0;  // Pa, over all cores
  double mean_tensile = 0.0;      // Pa
  double ratio_of_means = 0.0;    // mean_compressive / mean_tensile
  double ratio_min = 0.0, ratio_max = 0.0;  // of the per-seed ratios UCS/tensile
};

/// The statistics above. Throws CalibrationInputError for an empty list or a strength that is
/// not finite and > 0.
CoreEnsemble summarize_cores(std::vector<CoreStrengths> cores);

struct AggregateTargets {
  double modulus = 0.0;      // Pa, Young's modulus from the UCS (seed table 3.2)
  double compressive = 0.0;  // Pa, UCS
  double tensile = 0.0;      // Pa, splitting tensile strength
};

struct AggregateCalibrationOptions {
  double pixel_m = 1e-3;          // disk diameter of the cores
  double thickness_m = 0.05;      // out-of-plane thickness of the cores
  double vacancy_fraction = 0.1;  // of the strength cores (rock_core_raster)
  std::uint64_t seed = 1;         // of the vacancies
  /// Core pairs per strength evaluation: seeds seed, seed + 1, ..., seed + strength_seeds - 1
  /// (core_strengths of each; the Brazilian disk of seed s uses s + 1, a different raster from
  /// the UCS rectangle of seed s + 1). The response is the mean UCS and the mean tensile strength
  /// over the pairs (as in summarize_cores), so the search fits the material over specimens rather
  /// than one specimen pair; a test that did not fail in any pair ends the search with no_failure.
  /// 1 = one pair, bit for bit the single-specimen search. >= 1.
  std::size_t strength_seeds = 1;
  LabOptions ucs;        // protocol options of the UCS runs (velocity, steps, ...)
  LabOptions brazilian;  // and of the Brazilian runs
  /// The modulus runs (unbreakable bonds: strengths x unbreakable_scale) stop after the platen
  /// has closed modulus_strain * H; the modulus is the slope of their linear part.
  double modulus_strain = 2e-4;
  double unbreakable_scale = 1e6;
  ScaleSearchOptions stiffness{0.005, 8, 0.0, 0.0};  // tighter than 2 %: it is cheap and exact
  StrengthSearchOptions strengths;
  std::function<void(const ScaleStep&)> on_stiffness_step;
  std::function<void(const StrengthStep&)> on_strength_step;
};

struct AggregateCalibration {
  SearchStatus status = SearchStatus::max_iterations;  // converged only if both stages did
  /// The calibrated aggregate (the best point found when not converged): [aggregate] kn = ks
  /// ratio of the start kept, [contact.AA] bond strengths, pixel_mm and thickness_mm of the cores.
  Materials materials;
  ScaleSearch stiffness;
  StrengthSearch strengths;
  double modulus = 0.0;      // Pa, achieved (full lattice, unbreakable bonds)
  double compressive = 0.0;  // Pa, achieved by the best strength point
  double tensile = 0.0;      // Pa
  std::string reason;
};

/// The start of an aggregate calibration, from what the seed states (section "DEM of aggregates":
/// density 2560 kg/m^3, kn = ks, wall friction 0.5, a small ball friction 0.2) and placeholders for
/// what the calibration sets (ball stiffness 1e9 N/m, bond strengths 1000 N). Platens 1e12 N/m, far
/// stiffer than any calibrated ball (about 7e9 N/m for 71 GPa).
Materials seed_aggregate_start();

/// Stiffness first (search_scale on the aggregate ball kn, from the square-lattice value
/// kn = 2 E t, i.e. Kn = E t for two equal balls in series), then the AA bond strengths
/// (search_strengths from n = sigma_t d t, the bond force of the Brazilian centre) on the
/// vacancy cores. `start` needs [aggregate], [wall] and [contact.AA] (its friction and the
/// ks/kn ratio are kept). Throws CalibrationInputError for bad targets or options,
/// DemInputError from the models, DemInstabilityError from the engine.
AggregateCalibration calibrate_aggregate(const Materials& start, const AggregateTargets& targets,
                                         const AggregateCalibrationOptions& options);

struct MatrixCalibrationOptions {
  double thickness_m = 0.05;
  LabOptions idt;
  ScaleSearchOptions search{0.02, 10, 1e-3, 1e3};
  std::function<void(const ScaleStep&)> on_step;
};

struct MatrixCalibration {
  SearchStatus status = SearchStatus::max_iterations;
  /// `start` with the MM and AM bond strengths (normal and shear) multiplied by the factor found.
  Materials materials;
  ScaleSearch search;      // parameter = that factor, response = IDT strength (Pa)
  double strength = 0.0;   // Pa, IDT strength achieved by `materials` (mean over the specimens)
  double stiffness = 0.0;  // N/m, IDT stiffness (linear part) of that run (mean likewise)
  /// Pa, the IDT strength of each specimen at the factor found, in the order given.
  std::vector<double> specimen_strengths;
  /// The broken AA, MM and AM bonds (indexed like ContactType) of each specimen at its IDT peak at
  /// the factor found: the loading curve's record at the peak (LoadPoint::broken), the counts of
  /// LabResult::failure_at_peak's by_type without its stage re-run (the bonds of [stone_contacts],
  /// which failure_at_peak counts apart, are AA here).
  std::vector<std::array<std::size_t, 3>> specimen_broken_at_peak;
  std::string reason;
};

/// The matrix (and interface) bond strengths of `start` scaled by one factor so that the IDT
/// strength of `mixture` (a 100 mm disk raster) matches `target_strength` (Pa). The matrix
/// stiffness is left as given: table 3.3 has no mixture stiffness to match it to. `start` must
/// be at the raster's resolution (at_resolution).
MatrixCalibration calibrate_matrix(const specimen::Raster& mixture, const Materials& start,
                                   double target_strength, const MatrixCalibrationOptions& options);

/// The same search on several specimens of the mixture (e.g. synthetic ones of several seeds):
/// the response is the mean IDT strength over them, as the lab value is the mean of its
/// specimens; a factor at which any of them fails to reach the post-peak drop is a failed
/// evaluation. One raster gives the same bits as the overload above. Throws DemInputError when
/// `mixtures` is empty.
MatrixCalibration calibrate_matrix(const std::vector<specimen::Raster>& mixtures,
                                   const Materials& start, double target_strength,
                                   const MatrixCalibrationOptions& options);

/// The "particle" aggregate-strength convention (docs/mixture-model.md). The single-particle
/// crushing test (seed table 5.4: mean load F of particles between the 9.5 and 12.5 mm sieves)
/// gives the particle's tensile strength sigma_p = F / d^2 (McDowell & Bolton 1998, "On the
/// micromechanics of crushable aggregates", Geotechnique 48(5)), d the particle size (m). Throws
/// CalibrationInputError unless both are finite and > 0.
double particle_tensile_strength(double crushing_load_N, double particle_size_m);

/// Core-calibrated materials (their AA bonds give the rock's tensile strength core_tensile_Pa in
/// the Brazilian test) with every AA bond strength, normal and shear, multiplied by
/// particle_tensile_Pa / core_tensile_Pa, so that the aggregate has the particle's tensile
/// strength (to first order: at a fixed shear/normal ratio the tensile strength is proportional to
/// the bond strengths). Stiffnesses, other contact types and mineral grains are kept; the factor is
/// returned in *factor when given. Throws CalibrationInputError for strengths not finite and > 0.
Materials with_particle_strength(const Materials& core_calibrated, double core_tensile_Pa,
                                 double particle_tensile_Pa, double* factor = nullptr);

}  // namespace mixlab::dem::lab
