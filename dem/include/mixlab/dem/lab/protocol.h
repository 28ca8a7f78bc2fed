#pragma once
// The virtual lab tests of seed chapter III (docs/design.md "Virtual lab tests"), on any specimen
// model (specimen_model.h) centred on the origin:
//
//   ucs        rectangle between two flat platens; strength P / (W t), modulus from the linear
//              part of stress = P/(W t) against strain = u/H
//   brazilian  disk between two flat platens; sigma_t = 2P / (pi D t)
//   idt        disk loaded through two strips 12.7 mm wide (AASHTO T 322 for a 100 mm specimen);
//              sigma_t = 2P / (pi D t). The strip face seats on the specimen's face (StripFace)
//
// The bottom platen is fixed, the top one moves down at the platen velocity until the load has
// fallen below stop_fraction of its peak (after at least one bond broke, so that start-up noise
// cannot end a test, and for consecutive records, so that a transient dip cannot: at least
// confirm_records of them and at least confirm_fraction of the records up to the peak), or the
// platens have closed by max_displacement (when set), or max_steps have been taken. A specimen
// that comes apart (the Simulation's DemInstabilityError) after confirm_records records below the
// stop fraction has failed too: the run ends there as post_peak_drop (a long rise, as in a
// lattice UCS, asks confirm_fraction for more records than the broken pieces stay together).
// P is the mean of the forces on the two platens along the loading axis; u is the closing
// displacement of the platens.
//
// Quasi-static time step: with density scaling (default), every free disk's mass is set so its
// stable step equals dt, where dt = safety * the MEDIAN over disks of the real critical step
// sqrt(m_i / sum_c max(Kn, Ks)) (simulation.h). Stiff aggregate disks get heavier, soft matrix
// disks lighter; static results do not depend on masses, and the rate study (rate_study) is how a
// user shows that the velocity is slow enough for the peak to have converged (seed figure 3.2).
// The velocity is therefore a numerical loading rate, like the seed's 51 mm/s, not the lab's
// 50 mm/min, and the rate that has converged depends on the specimen: a homogeneous disk, elastic
// almost to its peak, converges at 100 mm/s; the Superpave-C mixture, whose interface bonds break
// from a third of the peak on, stays within 3 % from 25 mm/s down and within 0.1 % at 3.125 mm/s
// at 2 mm pixels, and converges (1.6 %) at 6.25 mm/s at 0.5 mm (docs/lab.md "Seating the
// strips"): each break's pulse meets the local damping, whose drag on the moving disks makes the
// two platens' loads differ (platen_imbalance) in proportion to the velocity.
//
// Load stages (docs/design.md "Load stages"): Case III is the first recorded step with P >= 2 kN,
// Case II the first with P >= 0.5 * peak, Case I the step of the peak. Their snapshots come from a
// deterministic re-run of the same model to those steps (same bits as the first run).
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "mixlab/dem/lab/failure.h"
#include "mixlab/dem/materials.h"
#include "mixlab/dem/measure.h"
#include "mixlab/dem/model.h"

namespace mixlab::dem::lab {

/// A lab computation that could not complete on valid input (no peak before max_steps is not
/// one: it is reported in LabResult::outcome).
class LabError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class LabTest : std::uint8_t { ucs, brazilian, idt };
std::string_view to_string(LabTest test);
/// "ucs", "brazilian", "idt"; throws DemInputError listing them.
LabTest parse_lab_test(std::string_view text);

enum class LoadStage : std::uint8_t { case_I_peak, case_II_half_peak, case_III_2kN };
std::string_view to_string(LoadStage stage);  // "case_I_peak", ...

/// AASHTO T 322 strip width for a 100 mm specimen (12.7 mm = 0.5 in), m.
inline constexpr double idt_strip_width_m = 12.7e-3;

/// The face of an IDT loading strip. AASHTO T 322's strip is an arc of the specimen's radius so
/// that it bears on a round specimen over its whole width. A pixel specimen is not round at the
/// strip's scale: under a 12.7 mm strip its boundary is one flat row of disks (x = -9 ... 9 mm at
/// 2 mm pixels, -5 ... 5 mm at 0.5 mm; docs/lab.md "Seating the strips"). So
///   flat  (default) a flat face strip_width wide on the highest / lowest disks under it: the
///         strip seats on the whole row, as the lab's strip seats on its specimen;
///   arc   the literal AASHTO arc, centred on the origin, of the smallest radius that touches the
///         disks under it without overlap. On a flat row it touches only the row's two end disks
///         (one or two at any pixel size), whose local crushing then starts at a tenth of the peak
///         and makes the peak depend on the loading rate (docs/lab.md).
enum class StripFace : std::uint8_t { arc, flat };
std::string_view to_string(StripFace face);
/// "arc", "flat"; throws DemInputError listing them.
StripFace parse_strip_face(std::string_view text);

/// Adds the loading walls of `test` to a specimen model centred on the origin: wall 0 "bottom"
/// (fixed), wall 1 "top" (run_lab_test moves it down at the platen velocity). UCS and Brazilian
/// platens are segments touching the highest / lowest disk, wider than the specimen; IDT strips
/// have the face `strip_face` (above). Stiffness from the materials' [wall] table. Throws
/// DemInputError when the model has no disk, the materials have no [wall] table, or the strip is
/// wider than the specimen.
void add_loading_walls(Model& model, LabTest test, const Materials& materials,
                       double strip_width_m = idt_strip_width_m,
                       StripFace strip_face = StripFace::flat);

struct LoadPoint {
  std::size_t step = 0;
  double time = 0.0;                    // s
  double displacement = 0.0;            // m, platen closing
  double load = 0.0;                    // N, mean of the two platens
  double load_top = 0.0;                // N
  double load_bottom = 0.0;             // N
  std::array<std::size_t, 3> broken{};  // broken AA, MM, AM bonds so far
  /// m/s, the top platen's speed over the record interval ending here (0 at the first point);
  /// LabOptions::velocity unless the quiet-interval rate (LabOptions::fast_velocity) is on.
  double velocity = 0.0;
};

struct StageSnapshot {
  LoadStage stage = LoadStage::case_I_peak;
  std::size_t step = 0;
  double load = 0.0;          // N
  double displacement = 0.0;  // m
  Snapshot snapshot;
};

struct Progress {
  std::size_t step = 0;
  double load = 0.0;            // N
  double peak = 0.0;            // N
  double displacement = 0.0;    // m
  bool post_peak = false;       // at least one bond broke and the load is below its peak
  bool rerun = false;           // the stage re-run
  bool hold = false;            // the hold check (hold_check): its replay, then the held steps
  std::size_t target_step = 0;  // of the re-run, or the hold's last step
};

/// Checkpoints of the loading run (docs/reliability.md "Checkpoint and resume"). Each
/// checkpoint (checkpoint.h: save_checkpoint, the newest two kept) holds the Simulation's state
/// and, in CheckpointData::context, the protocol's own state: the LoadPoint curve so far, the peak
/// and its index, the count of records below the stop fraction, the loading options that shape the
/// run (velocity, stop_fraction, damping, safety, time step, record_every, confirm_records,
/// max_steps, density scaling; fast_velocity and quiet_steps, and max_displacement, when on) and
/// the caller's `context` text. The PlatenSchedule's state is not stored: a resumed run replays it
/// over the curve. The stage re-run is not checkpointed: it is a deterministic re-run from step 0
/// and is done again after a resume; a checkpoint is written when the loading run ends, so a stop
/// during the re-run loses only the re-run. Checkpoints are taken only at LoadPoints (every
/// record_every steps), so a resumed run takes the same sequence of Simulation::step calls and
/// gives the same bits as an uninterrupted one.
struct LabCheckpoints {
  std::filesystem::path dir;  // folder of checkpoint-<step>.bin; empty = no checkpoints
  /// A checkpoint at the first LoadPoint at or past each multiple of this step count; 0 = none.
  std::size_t every_steps = 0;
  double every_seconds = 0.0;  // also after this much wall time since the last one (s); 0 = none
  /// Polled at every LoadPoint (e.g. a SIGINT/SIGTERM flag owned by the application; the library
  /// installs no handler): true = write a checkpoint now and pause (LabResult::paused).
  std::function<bool()> stop;
  /// Folder whose newest accepted checkpoint the loading run continues from; empty = from step 0.
  /// A refused newest one (CheckpointError: corrupt, truncated, another model) falls back to the
  /// one before it (LabResult::resume_note says so); when all are refused, the newest's
  /// CheckpointError is thrown. A checkpoint written with other loading options or another
  /// `context` throws DemInputError naming both (a resume must continue the same run).
  std::filesystem::path resume;
  std::string context;  // the caller's text stored in every checkpoint and compared on resume
};

struct LabOptions {
  double velocity = 0.05;  // m/s, top platen speed (a numerical rate, see above), > 0
  /// Quiet-interval loading (PlatenSchedule): m/s, the speed of the top platen while no bond has
  /// broken for quiet_steps steps (and before the first break); `velocity` otherwise. 0 (default)
  /// = off, every interval at `velocity`. Must be 0 or > velocity.
  double fast_velocity = 0.0;
  /// Steps at `velocity` after a break, >= 1. 1000 with fast_velocity 25 mm/s on the 0.5 mm
  /// Superpave-C IDT peaked within 1 % of the constant 6.25 mm/s run (docs/lab.md).
  std::size_t quiet_steps = 1000;
  double stop_fraction = 0.7;  // stop when P < stop_fraction * peak, in (0, 1)
  double damping = 0.7;        // local damping alpha, in [0, 1)
  double safety = 0.8;         // time step / critical step (see above), in (0, 1]
  bool density_scaling = true;
  double time_step = 0.0;         // s; 0 = safety * median real critical step (see above)
  std::size_t record_every = 20;  // steps between LoadPoints (also the stop check)
  /// The stop condition must hold at this many consecutive LoadPoints (a transient dip when a
  /// bond under a platen breaks recovers within a wave transit; a post-peak drop persists).
  std::size_t confirm_records = 10;
  /// ... and for at least this fraction of the records up to the peak, in [0, 1). A skeleton of
  /// unbonded stone contacts rattles while it seats: on the touching CMHB-C (2 mm, seed 1) the
  /// platen load swings by half its value with a period of about 3 000 steps, and after an early
  /// aggregate break such a swing passed the 10-record rule at 8-13 % of the real peak; a tenth of
  /// the records still let 4 of 14 runs with drawn aggregate strengths stop there (docs/lab.md).
  double confirm_fraction = 0.25;
  std::size_t max_steps = 400000;
  /// m, the platen closing (LoadPoint::displacement) at which the loading run ends when the stop
  /// rule has not ended it before (Outcome::max_displacement): a specimen that does not fail, such
  /// as the square lattice under uniaxial load (`mixlab dem ucs`), is loaded to a set strain. It is
  /// checked at each LoadPoint, so the run ends at the first one at or past it. Finite and >= 0;
  /// 0 (default) = off: the run ends by the stop rule or at max_steps only.
  double max_displacement = 0.0;
  bool stage_snapshots = true;
  double case_III_load = 2000.0;  // N
  int threads = 0;
  double strip_width = idt_strip_width_m;  // m
  StripFace strip_face = StripFace::flat;  // IDT strips (rate_study adds the walls)
  MaxForceDefinition max_force_definition = MaxForceDefinition::tension_or_shear;
  std::function<void(const Progress&)> progress;  // called at every LoadPoint
  LabCheckpoints checkpoints;                     // none by default
};

/// Throws DemInputError ("run_lab_test: FIELD is VALUE, but must be ...", FIELD a member's name)
/// when an option is out of its range; run_lab_test and hold_check begin with it, and a program
/// can call it before it builds a specimen. Its ranges are the ones stated above.
void check_options(const LabOptions& options);

/// How the loading run ended: the stop rule (post_peak_drop), max_steps, or
/// LabOptions::max_displacement.
enum class Outcome : std::uint8_t { post_peak_drop, max_steps, max_displacement };
std::string_view to_string(Outcome outcome);  // "post_peak_drop", "max_steps", "max_displacement"

struct LabResult {
  LabTest test = LabTest::idt;
  double size = 0.0;       // m: D of a disk, H of the rectangle (height, loaded direction)
  double width = 0.0;      // m: W of the rectangle (= D for disks)
  double thickness = 0.0;  // m
  double pixel = 0.0;      // m, disk diameter
  std::size_t disks = 0, bonds = 0;
  double time_step = 0.0;  // s
  double velocity = 0.0;   // m/s
  std::vector<LoadPoint> curve;
  std::size_t peak_index = 0;         // into curve
  double peak_load = 0.0;             // N
  double displacement_at_peak = 0.0;  // m
  /// Pa: P/(W t) for the UCS, 2P/(pi D t) for the splitting tests.
  double strength = 0.0;
  /// N/m: least-squares slope of P against u over the rising branch between 10 % and 50 % of the
  /// peak (the linear part).
  double stiffness = 0.0;
  /// Pa: for the UCS, stiffness * H / (W t) (Young's modulus from the linear part); for the
  /// splitting tests the same expression with D, reported as an apparent modulus only.
  double modulus = 0.0;
  Outcome outcome = Outcome::max_steps;
  std::size_t steps = 0;
  FailureMode failure_at_end;
  std::optional<FailureMode> failure_at_peak;  // from the Case I snapshot
  std::vector<StageSnapshot> stages;           // in LoadStage order, those that were reached
  Snapshot final_snapshot;
  double run_seconds = 0.0;  // wall time of the loading run in this call (since a resume)
  // The loading loop alone in this call (stepping, LoadPoints, checkpoints; no Simulation set-up,
  // resume or final snapshot): its wall time and the steps it took, for a stepping rate.
  double loop_seconds = 0.0;
  std::size_t loop_steps = 0;
  double rerun_seconds = 0.0;  // wall time of the stage re-run
  /// LabCheckpoints::stop asked to stop. During the loading run: it paused after writing
  /// last_checkpoint, and only test, size ... velocity, curve and steps are set. During the stage
  /// re-run: last_checkpoint is the one written when the loading run ended, the loading results
  /// (peak, strength, ...) are set, the stages are not; a resume from it re-runs the stages only.
  bool paused = false;
  std::filesystem::path last_checkpoint;  // the newest checkpoint this call wrote (empty if none)
  std::filesystem::path resumed_from;     // the checkpoint the loading run continued from
  std::string resume_note;  // non-empty when a newer checkpoint was refused: its error
};

/// The platen speed of each record interval (LabOptions::fast_velocity). A bond break is a pulse
/// that the damped disks need a few wave transits to absorb; a platen moving fast meanwhile drags
/// the load above its quasi-static value (docs/lab.md "Loading rate"). Between breaks the
/// specimen is elastic, and an elastic disk converges at 100 mm/s. So the platen moves at the
/// converged `velocity` from the record that shows a break until quiet_steps steps have passed
/// without one, and at fast_velocity otherwise. The speed of the next interval depends only on the
/// records so far, so a resumed run and the stage re-run replay the same speeds.
class PlatenSchedule {
 public:
  explicit PlatenSchedule(const LabOptions& options);
  /// Takes the next record (in order, starting with the one at step 0) and returns the speed of
  /// the interval after it (m/s).
  double next(const LoadPoint& point);

 private:
  double slow_, fast_;
  std::size_t quiet_;
  std::size_t broken_ = 0;  // total broken bonds at the last record
  bool any_break_ = false;
  std::size_t last_break_step_ = 0;
};

/// The test on a model that already has its loading walls (add_loading_walls). `size`, `width`
/// as in LabResult. Throws DemInputError for bad options, DemInstabilityError from the engine,
/// CheckpointError / DemInputError / DemOutputError for checkpoints (LabCheckpoints).
LabResult run_lab_test(const Model& model, LabTest test, double size_m, double width_m,
                       const LabOptions& options);

/// |load_top - load_bottom| / load of a record (0 when the load is not > 0). In a quasi-static
/// test the two platens carry the same load; a difference is the force that accelerates the
/// specimen's disks and the local damping's drag on them, so a large one says the rate is too fast
/// for that point of the curve (on the 100 mm mixture at 2 mm and 50 mm/s it is 10-40 % after the
/// first bonds break, at 12.5 mm/s a few %; docs/lab.md).
double platen_imbalance(const LoadPoint& point);

/// The test's strength from a load (see LabResult::strength).
double strength_from_load(LabTest test, double load_n, double size_m, double width_m,
                          double thickness_m);

/// Hold check: is a test's peak quasi-static? (docs/lab.md "Hold check".) The loading of a
/// finished run is replayed from step 0, bit for bit with its recorded platen speeds, to the first
/// record on the rising branch at or above `fraction` x its peak load; there the top platen stops
/// and the model runs `steps` more steps. A specimen loaded slowly enough is in equilibrium there
/// and keeps its load. One loaded faster than its cracks can grow keeps breaking bonds at the
/// held platen and sheds load, down to a complete split (the 1 mm rock cores at 12.75 mm/s held at
/// 95 %, docs/calibration.md). It is cheaper than a rate study (a replay to the level and the
/// hold, not a run at half the rate), and it asks the quasi-static question directly. It does not
/// replace a rate study: a specimen can hold at 95 % while its peak still moves when the rate
/// halves.
struct HoldOptions {
  double fraction = 0.95;     // of the peak load, in (0, 1]
  std::size_t steps = 50000;  // held steps, >= 1
  double tolerance = 0.02;    // the held load may fall by this fraction and still hold, [0, 1)
};

struct HoldCheck {
  double fraction = 0.0, tolerance = 0.0;  // as asked
  LoadPoint start;                // the record where the platen stopped (as in the loading run)
  LoadPoint end;                  // the last held record
  double min_load = 0.0;          // N, the least load over the hold
  double change = 0.0;            // end.load / start.load - 1
  std::size_t broken_during = 0;  // bonds broken while the platen stood
  bool holds = false;             // change >= -tolerance
  std::vector<LoadPoint> curve;   // start, then every record_every steps of the hold
  double seconds = 0.0;           // wall time of the replay and the hold
};

/// The hold check of `result`, which run_lab_test gave for `model` with `options` (the same
/// model and options: the replay checks that it meets the recorded load, and throws LabError if
/// not). Throws DemInputError for bad options or a result without a peak; DemInstabilityError
/// from the engine.
HoldCheck hold_check(const Model& model, const LabResult& result, const LabOptions& options,
                     const HoldOptions& hold = {});

/// The quasi-static time step of a model: safety * the median real critical step (see above;
/// time_step.h says why the median and not the minimum).
double median_critical_time_step(const Model& model, double safety);

struct RatePoint {
  double velocity = 0.0;              // m/s
  double peak_load = 0.0;             // N
  double strength = 0.0;              // Pa
  double displacement_at_peak = 0.0;  // m
  /// |top - bottom| / P at the peak record (platen_imbalance): the quasi-static check.
  double imbalance_at_peak = 0.0;
  std::size_t steps = 0;
  Outcome outcome = Outcome::max_steps;
  double seconds = 0.0;
};

/// Repeats the test at each velocity (without stage snapshots), in the order given.
std::vector<RatePoint> rate_study(const Model& model_without_walls, const Materials& materials,
                                  LabTest test, double size_m, double width_m,
                                  const std::vector<double>& velocities, const LabOptions& options);

/// How a rate study is read (docs/lab.md "Reading a rate study"). A velocity has converged when its
/// peak is within `tolerance` (relative) of the peak at every slower velocity of the study, and
/// there are at least `min_slower` of those. Only points that ran past their peak (post_peak_drop)
/// count; the others' loads are not peaks. One slower rate is not enough: on the 0.5 mm
/// Superpave-C IDT 6.25 mm/s was within 1.2 % of 3.125 mm/s, but 1.5625 mm/s peaked 4.4 % lower
/// (tests/dem/lab/test_protocol.cpp), hence two by default.
struct RateReadingOptions {
  double tolerance = 0.02;     // relative change of the peak; the rate studies' 2 %
  std::size_t min_slower = 2;  // slower velocities that must agree
};

struct RateReading {
  /// The fastest converged velocity (m/s), or 0 when none has converged by the rule above.
  double converged_velocity = 0.0;
  /// Points that ran past their peak, fastest first: the ones the rule looked at.
  std::size_t usable_points = 0;
  /// The usable points slower than the converged one, and the largest |peak(slower) /
  /// peak(converged) - 1| over them (both 0 when none converged).
  std::size_t slower_points = 0;
  double spread_below = 0.0;
};

/// Reads `points` in any order (sorted by velocity inside). Throws DemInputError for a
/// non-positive tolerance or velocity.
RateReading read_rate_study(const std::vector<RatePoint>& points,
                            const RateReadingOptions& options = {});

}  // namespace mixlab::dem::lab
