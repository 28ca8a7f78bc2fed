#pragma once
// Simulation: steps a Model with central differences (leapfrog), local damping, a cell-grid
// neighbour search with a Verlet skin, and the contact model of laws.h; measures loads, energies
// and snapshots. The engine is deterministic: the same model and options give the same bits
// whatever the number of OpenMP threads and whatever the order of the disks in the Model (disks
// are renumbered internally by position; contacts by their internal disk pair).
//
// One step n (docs/dem.md "Time step"):
//   1. contact forces at positions x(n), velocities v(n-1/2) for the shear increments (parallel,
//      one result per contact, no shared writes);
//   2. wall contacts (serial, few);
//   3. per disk, in a fixed order: sum of its contact forces, local damping
//      Fd = -alpha*|F|*sign(v) per degree of freedom (docs/design.md), v(n+1/2) = v(n-1/2) +
//      dt*(F+Fd)/m, x(n+1) = x(n) + dt*v(n+1/2); prescribed disks move at their velocity;
//   4. walls move (servo walls from the force just measured); the neighbour list is rebuilt
//      when a disk or wall has moved more than half the skin since the last build.
// Measured quantities refer to step n: forces and energies at x(n); kinetic energy is the
// leapfrog 1/2 m v(n-1/2).v(n+1/2). Positions in snapshots are x(n+1), the state after the step.
//
// Stable time step (docs/design.md "DEM contact-bond model"): dt = safety * min_i min( sqrt(m_i /
// sum_c max(Kn_c, Ks_c)), sqrt(I_i / sum_c Ks_c r_i^2) ), over the contacts c of disk i at set-up
// (touching or bonded), safety 0.8 (time_step.h). Density scaling replaces every free disk's mass
// (and inertia) by the one that makes its own stable step equal to the requested time step, for
// quasi-static runs.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mixlab/dem/laws.h"
#include "mixlab/dem/measure.h"
#include "mixlab/dem/model.h"

namespace mixlab::dem {

/// The contact law the Simulation evaluates for every ball-ball and ball-wall contact (laws.h).
/// Its stiffness and spring energy are the ones the time step and the energy bookkeeping use.
using ContactLaw = laws::PfcContactBondModel;

/// The law's parameters for a contact type's row of the model's table: Kn and Ks (N/m) and the
/// friction coefficient (-); the bond strengths are per contact, not here.
inline ContactLaw::Params contact_law_params(const ContactParams& p) {
  return {{p.kn}, {p.ks, p.friction}};
}

/// The widest SIMD instruction set the engine's fast paths may use (x86-64). Every choice gives
/// the same bits (test_determinism.cpp): the lanes do the scalar operations in the scalar order.
/// `best` takes the widest the CPU has, and a wider one than the CPU has falls back to that;
/// `none` evaluates every contact through the general contact law (the reference for the others).
enum class Simd : std::uint8_t { best, avx, sse2, none };

struct SimulationOptions {
  double damping = 0.7;    // local damping coefficient alpha in [0, 1)
  double time_step = 0.0;  // s; 0 = the stable time step times `safety`
  double safety = 0.8;     // factor on the critical time step estimate (0, 1]
  /// Scale masses so that every free disk's stable step equals time_step (which must be given).
  bool density_scaling = false;
  double skin = 0.0;  // m, Verlet skin; 0 = 0.2 * the smallest radius
  int threads = 0;    // OpenMP threads for this simulation; 0 = the OpenMP default
  /// Below this many disks the loops run on one thread: a fork-join costs more than it saves on
  /// small models, and far more on a loaded machine. Results are the same bits either way.
  std::size_t min_parallel_disks = 4096;
  /// Steps between checks for non-finite state and energy growth (each check is O(N)).
  std::size_t check_every = 100;
  Simd simd = Simd::best;
};

/// Where a run stands between two of its steps, so that a paused run (RunOptions::on_progress)
/// can be continued, also by another process from a checkpoint (checkpoint.h).
struct RunProgress {
  std::size_t done = 0;             // steps this run has taken so far
  std::vector<double> peak_load;    // per trigger, the largest load of its channel seen (N)
  std::vector<std::uint8_t> fired;  // per trigger, 1 once it has fired
};

struct RunOptions {
  std::size_t max_steps = 0;
  std::size_t record_every = 100;  // a TimeSeries row every this many steps (and at the end)
  std::vector<Trigger> triggers;
  /// Called for every snapshot trigger that fires (and never for stop triggers).
  std::function<void(const Trigger&, const Snapshot&)> on_snapshot;
  /// Called after each chunk of steps (every step when there are triggers, else at each recorded
  /// step), after that step's row was appended to the series, with the run's progress. Returning
  /// true pauses the run: run() returns with RunSummary::paused set. Not called after a stop
  /// trigger fired. This is the point where a checkpoint holds everything needed to continue.
  std::function<bool(const RunProgress&)> on_progress;
  /// Continue a paused run from its progress instead of starting at zero: with the Simulation's
  /// state restored to that point (restore_state) and the same other options, the run continues
  /// with the same bits as if it had never paused. Its sizes must match `triggers`.
  const RunProgress* resume = nullptr;
};

struct RunSummary {
  std::size_t steps = 0;          // steps taken in this run
  bool stopped = false;           // a stop trigger fired
  std::string stopped_by;         // its name
  std::vector<double> peak_load;  // per trigger, the largest load of its channel seen
  bool paused = false;            // on_progress asked to pause; continue with RunOptions::resume
};

class Simulation {
 public:
  /// Validates the model (Model::validate) and the options (DemInputError naming the option),
  /// builds the neighbour list and the initial contacts, bonds and time step.
  explicit Simulation(Model model, const SimulationOptions& options = {});
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Advances n steps. Throws DemInstabilityError on a non-finite state or energy growth.
  /// The energies are measured at the last of them, and every options.check_every steps (where
  /// the stability check runs); with measure_last false only at the latter, so energies() and the
  /// energies of snapshot() and record() are those of the last such step (a measured step costs an
  /// O(contacts) sweep). The motion is the same bits either way.
  void step(std::size_t n = 1, bool measure_last = true);
  /// Advances until max_steps or a stop trigger; appends rows to `series` if given.
  RunSummary run(const RunOptions& options, TimeSeries* series = nullptr);

  std::size_t step_count() const;
  double time() const;       // s
  double time_step() const;  // s
  const Model& model() const;
  const SimulationOptions& options() const;

  // Loads and boundary control.
  LoadReading wall_load(std::size_t wall) const;
  LoadReading group_load(std::size_t group) const;
  double load(const LoadChannel& channel) const;  // force along channel.direction, N
  void set_wall_velocity(std::size_t wall, Vec2 velocity);
  void set_group_velocity(std::size_t group, Vec2 velocity);
  void set_damping(double alpha);

  // Measurements at the last step.
  Energies energies() const;
  std::array<std::size_t, contact_type_count> intact_bonds() const;
  std::array<std::size_t, contact_type_count> initial_bonds() const;
  Snapshot snapshot(MaxForceDefinition definition = MaxForceDefinition::tension_or_shear) const;
  TimeSeriesRow record() const;
  TimeSeries empty_series() const;  // names filled in, no rows

  // Engine statistics.
  std::size_t contact_count() const;    // ball-ball pairs in contact or bonded
  std::size_t candidate_count() const;  // ball-ball pairs in the neighbour list
  std::size_t neighbour_builds() const;

  // Checkpoint and resume (checkpoint.h puts these bytes in a file with a header and checksum).
  /// The complete mutable state after the last step, in internal order: disks (positions,
  /// velocities, spins, rotations, masses), every contact with its overlap, shear force, bond
  /// state and dissipation, wall contacts, walls (displacement, velocity, force, servo velocity),
  /// the neighbour list with its build reference positions and rebuild flag, the step count, the
  /// energy bookkeeping and the damping coefficient (set_damping). There is no random engine in
  /// a Simulation. Little-endian, doubles by bit pattern (ByteWriter).
  std::vector<std::uint8_t> save_state() const;
  /// Replaces the state by one from save_state(). This Simulation must have been constructed from
  /// the same Model and the same options (threads and min_parallel_disks may differ: the results
  /// are the same bits); stepping on then gives the same bits as the saved simulation would have.
  /// Throws CheckpointError (a DemInputError) when the bytes are malformed or do not fit this
  /// model and options (disk, contact or wall counts, time step, disk order); the state is
  /// unchanged then.
  void restore_state(const std::vector<std::uint8_t>& bytes);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace mixlab::dem
