#include "mixlab/dem/lab/protocol.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include "../text.h"
#include "mixlab/dem/checkpoint.h"
#include "mixlab/dem/errors.h"
#include "mixlab/dem/least_squares.h"
#include "mixlab/dem/simulation.h"
#include "mixlab/dem/time_step.h"

namespace mixlab::dem::lab {
namespace {

constexpr double pi = 3.14159265358979323846;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Distance from point p to the arc (centre origin, radius R, angles [a0, a1]).
double distance_to_arc(Vec2 p, double R, double a0, double a1) {
  const double angle = std::atan2(p.y, p.x);
  auto within = [&](double a) {
    for (double shift : {-2.0 * pi, 0.0, 2.0 * pi})
      if (a + shift >= a0 && a + shift <= a1) return true;
    return false;
  };
  const double rho = std::hypot(p.x, p.y);
  if (within(angle)) return std::abs(rho - R);
  const double d0 = std::hypot(p.x - R * std::cos(a0), p.y - R * std::sin(a0));
  const double d1 = std::hypot(p.x - R * std::cos(a1), p.y - R * std::sin(a1));
  return std::min(d0, d1);
}

// Smallest arc radius >= the disks' outer radius within the span that overlaps no disk.
double touching_arc_radius(const Model& model, double a0, double a1) {
  double R = 0.0;
  double rmin = std::numeric_limits<double>::infinity();
  for (const Disk& d : model.disks) {
    rmin = std::min(rmin, d.radius);
    const double angle = std::atan2(d.position.y, d.position.x);
    bool in = false;
    for (double shift : {-2.0 * pi, 0.0, 2.0 * pi})
      in = in || (angle + shift >= a0 && angle + shift <= a1);
    if (in) R = std::max(R, std::hypot(d.position.x, d.position.y) + d.radius);
  }
  // Disks just beyond the ends of the span may still reach the arc's end points: grow R in small
  // steps until none does (R only grows, the strip seats on the outermost disks).
  for (int iteration = 0; iteration < 10000; ++iteration) {
    bool overlap = false;
    for (const Disk& d : model.disks) {
      if (std::hypot(d.position.x, d.position.y) + d.radius <= R) continue;  // inside the arc
      if (distance_to_arc(d.position, R, a0, a1) < d.radius * (1.0 - 1e-9)) {
        overlap = true;
        break;
      }
    }
    if (!overlap) return R;
    R += 0.01 * rmin;
  }
  throw LabError("add_loading_walls: found no arc radius that clears the specimen's disks");
}

std::array<std::size_t, 3> broken_bonds(
    const Simulation& sim, const std::array<std::size_t, contact_type_count>& initial) {
  const auto intact = sim.intact_bonds();
  return {initial[0] - intact[0], initial[1] - intact[1], initial[2] - intact[2]};
}

// Least-squares slope of load on displacement over the rising branch between lo and hi * peak.
double linear_stiffness(const std::vector<LoadPoint>& curve, std::size_t peak_index, double lo,
                        double hi) {
  const double peak = curve[peak_index].load;
  std::vector<double> u, load;
  for (std::size_t k = 0; k <= peak_index; ++k) {
    const LoadPoint& p = curve[k];
    if (p.load < lo * peak || p.load > hi * peak) continue;
    u.push_back(p.displacement), load.push_back(p.load);
  }
  return least_squares_slope(u, load);
}

// The stop rule's persistence test: `below` consecutive records under the stop fraction, against
// the longer of confirm_records and confirm_fraction of the records up to the peak.
bool drop_confirmed(const LabOptions& o, std::size_t below, std::size_t peak_index) {
  const auto share =
      static_cast<std::size_t>(std::ceil(o.confirm_fraction * static_cast<double>(peak_index + 1)));
  return below >= std::max(o.confirm_records, share);
}

// One recording interval of loading. Returns false when the specimen came apart (the
// Simulation's DemInstabilityError) after the drop had held for confirm_records records: the
// failure the stop rule was waiting to confirm. An instability before that is rethrown.
bool step_unless_came_apart(Simulation& sim, const LabOptions& o, std::size_t below) {
  try {
    sim.step(std::min(o.record_every, o.max_steps - sim.step_count()), false);
  } catch (const DemInstabilityError&) {
    if (below < o.confirm_records) throw;
    return false;
  }
  return true;
}

// Whether the platens have closed by LabOptions::max_displacement at `p` (never when it is off).
bool at_max_displacement(const LabOptions& o, const LoadPoint& p) {
  return o.max_displacement > 0.0 && p.displacement >= o.max_displacement;
}

// The loading options that shape the run beyond the Model (whose hash the checkpoint checks): the
// wall velocities set after construction are in the saved state and would silently win, and the
// stop rule and record spacing decide which steps the run takes. Doubles in the shortest text that
// reads back to the same bits (detail::double_text), so any difference shows. threads are not here:
// any thread count gives the same bits.
std::string exact(double v) {
  return detail::double_text(v, detail::DoubleText::shortest);
}

std::string loading_options_text(LabTest test, const LabOptions& o) {
  return detail::format(
             "lab {}: velocity_m_s={} stop_fraction={} damping={} safety={} density_scaling={} "
             "time_step_s={} record_every={} confirm_records={} confirm_fraction={} "
             "max_steps={}",
             to_string(test), exact(o.velocity), exact(o.stop_fraction), exact(o.damping),
             exact(o.safety), o.density_scaling ? 1 : 0, exact(o.time_step), o.record_every,
             o.confirm_records, exact(o.confirm_fraction), o.max_steps) +
         // Only when on, so that checkpoints of constant-rate runs (or without a displacement
         // stop) keep their text.
         (o.fast_velocity > 0.0 ? detail::format(" fast_velocity_m_s={} quiet_steps={}",
                                                 exact(o.fast_velocity), o.quiet_steps)
                                : std::string()) +
         (o.max_displacement > 0.0
              ? detail::format(" max_displacement_m={}", exact(o.max_displacement))
              : std::string());
}

// Where the loading loop of run_lab_test stands between two LoadPoints.
struct LoadingState {
  std::vector<LoadPoint> curve;
  double peak = -std::numeric_limits<double>::infinity();
  std::size_t peak_index = 0;
  std::size_t below = 0;  // consecutive records below the stop fraction
  bool done = false;      // the loading run has ended (only the stage re-run is left)
};

constexpr const char* lab_context_tag = "mixlab lab loading run v1";

// CheckpointData::context of a lab checkpoint: tag, loading options, caller's text, then the
// loading state, little-endian with doubles by bit pattern (ByteWriter), so it restores exactly.
std::string encode_context(const std::string& options_text, const std::string& caller,
                           const LoadingState& st) {
  ByteWriter w;
  w.text(lab_context_tag);
  w.text(options_text);
  w.text(caller);
  w.u64(st.curve.size());
  for (const LoadPoint& p : st.curve) {
    w.u64(p.step);
    for (double v : {p.time, p.displacement, p.load, p.load_top, p.load_bottom}) w.f64(v);
    for (std::size_t b : p.broken) w.u64(b);
  }
  w.f64(st.peak);
  w.u64(st.peak_index);
  w.u64(st.below);
  w.u8(st.done ? 1 : 0);
  return {w.data().begin(), w.data().end()};
}

struct DecodedContext {
  std::string options_text, caller;
  LoadingState state;
};

// Throws CheckpointError (via ByteReader) when the context is not a lab context of this layout.
DecodedContext decode_context(const std::string& context, const std::filesystem::path& file) {
  const std::vector<std::uint8_t> bytes(context.begin(), context.end());
  ByteReader r(bytes, file.string() + ": checkpoint refused: lab context");
  DecodedContext d;
  if (r.text() != lab_context_tag) r.fail("not written by mixlab lab (run_lab_test)");
  d.options_text = r.text();
  d.caller = r.text();
  const std::size_t n = r.count(8 * 9);
  d.state.curve.resize(n);
  for (LoadPoint& p : d.state.curve) {
    p.step = r.u64();
    for (double* v : {&p.time, &p.displacement, &p.load, &p.load_top, &p.load_bottom}) *v = r.f64();
    for (std::size_t& b : p.broken) b = r.u64();
  }
  d.state.peak = r.f64();
  d.state.peak_index = r.u64();
  d.state.below = r.u64();
  d.state.done = r.u8() != 0;
  if (!r.at_end()) r.fail("trailing bytes");
  if (d.state.curve.empty() || d.state.peak_index >= d.state.curve.size())
    r.fail("peak index outside the curve");
  return d;
}

// Restores the newest accepted checkpoint of `dir` into sim (see LabCheckpoints::resume).
LoadingState resume_loading(const std::filesystem::path& dir, Simulation& sim,
                            const std::string& options_text, const std::string& caller,
                            LabResult& result) {
  // The restored checkpoint's context: set only by a decode that succeeds, the last one tried.
  DecodedContext d;
  const auto restored =
      restore_newest_checkpoint(dir, sim, [&](const auto& file, const CheckpointData& data) {
        d = decode_context(data.context, file);
      });
  if (!restored)
    throw CheckpointError(detail::format(
        "run_lab_test: resume from {}: no checkpoint-*.bin files in this folder", dir.string()));
  const std::filesystem::path& file = restored->file;
  if (d.options_text != options_text || d.caller != caller)
    throw DemInputError(detail::format(
        "{} was written by a run with other options ({}; {}); this run has ({}; {}); resume "
        "with the same options",
        file.string(), d.options_text, d.caller, options_text, caller));
  if (d.state.curve.back().step != sim.step_count())
    throw CheckpointError(
        detail::format("{}: checkpoint refused: its curve ends at step {}, its state at step {}",
                       file.string(), d.state.curve.back().step, sim.step_count()));
  result.resumed_from = file;
  if (restored->newer_refused) result.resume_note = restored->newer_refused->what();
  return std::move(d.state);
}

}  // namespace

void check_options(const LabOptions& o) {
  auto bad = [](const std::string& what) { throw DemInputError("run_lab_test: " + what); };
  if (!(std::isfinite(o.velocity) && o.velocity > 0.0))
    bad(detail::format("velocity is {} m/s, but must be finite and > 0", o.velocity));
  if (!(o.stop_fraction > 0.0 && o.stop_fraction < 1.0))
    bad(detail::format("stop_fraction is {}, but must be in (0, 1)", o.stop_fraction));
  if (o.record_every == 0) bad("record_every is 0, but must be >= 1");
  if (o.confirm_records == 0) bad("confirm_records is 0, but must be >= 1");
  if (!(o.confirm_fraction >= 0.0 && o.confirm_fraction < 1.0))
    bad(detail::format("confirm_fraction is {}, but must be in [0, 1)", o.confirm_fraction));
  if (o.max_steps == 0) bad("max_steps is 0, but must be >= 1");
  if (!(o.damping >= 0.0 && o.damping < 1.0))
    bad(detail::format("damping is {}, but must be in [0, 1)", o.damping));
  if (!(o.safety > 0.0 && o.safety <= 1.0))
    bad(detail::format("safety is {}, but must be in (0, 1]", o.safety));
  if (!(o.case_III_load > 0.0))
    bad(detail::format("case_III_load is {} N, but must be > 0", o.case_III_load));
  if (!(o.time_step >= 0.0 && std::isfinite(o.time_step)))
    bad(detail::format("time_step is {} s, but must be >= 0", o.time_step));
  if (!(o.fast_velocity == 0.0 || (std::isfinite(o.fast_velocity) && o.fast_velocity > o.velocity)))
    bad(detail::format("fast_velocity is {} m/s, but must be 0 (off) or above the velocity {} m/s",
                       o.fast_velocity, o.velocity));
  if (o.quiet_steps == 0) bad("quiet_steps is 0, but must be >= 1");
  if (!(std::isfinite(o.max_displacement) && o.max_displacement >= 0.0))
    bad(detail::format("max_displacement is {} m, but must be finite and >= 0 (0 = off)",
                       o.max_displacement));
}

std::string_view to_string(LabTest test) {
  switch (test) {
    case LabTest::ucs:
      return "ucs";
    case LabTest::brazilian:
      return "brazilian";
    case LabTest::idt:
      return "idt";
  }
  return "?";
}

LabTest parse_lab_test(std::string_view text) {
  if (text == "ucs") return LabTest::ucs;
  if (text == "brazilian") return LabTest::brazilian;
  if (text == "idt") return LabTest::idt;
  throw DemInputError(detail::format("lab test is '{}', but must be ucs, brazilian or idt", text));
}

std::string_view to_string(LoadStage stage) {
  switch (stage) {
    case LoadStage::case_I_peak:
      return "case_I_peak";
    case LoadStage::case_II_half_peak:
      return "case_II_half_peak";
    case LoadStage::case_III_2kN:
      return "case_III_2kN";
  }
  return "?";
}

std::string_view to_string(Outcome outcome) {
  switch (outcome) {
    case Outcome::post_peak_drop:
      return "post_peak_drop";
    case Outcome::max_steps:
      return "max_steps";
    case Outcome::max_displacement:
      return "max_displacement";
  }
  return "?";
}

std::string_view to_string(StripFace face) {
  return face == StripFace::flat ? "flat" : "arc";
}

StripFace parse_strip_face(std::string_view text) {
  if (text == "arc") return StripFace::arc;
  if (text == "flat") return StripFace::flat;
  throw DemInputError(detail::format("strip face is '{}', but must be arc or flat", text));
}

void add_loading_walls(Model& model, LabTest test, const Materials& materials, double strip_width_m,
                       StripFace strip_face) {
  if (model.disks.empty()) throw DemInputError("add_loading_walls: the model has no disk");
  if (!materials.has_wall)
    throw DemInputError(materials.source +
                        ": the lab tests need a [wall] table (kn_N_per_m, ks_N_per_m)");
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin, ymin = xmin, ymax = -xmin;
  for (const Disk& d : model.disks) {
    xmin = std::min(xmin, d.position.x - d.radius), xmax = std::max(xmax, d.position.x + d.radius);
    ymin = std::min(ymin, d.position.y - d.radius), ymax = std::max(ymax, d.position.y + d.radius);
  }
  Wall bottom, top;
  if (test == LabTest::idt) {
    const double R = 0.5 * std::max(xmax - xmin, ymax - ymin);
    if (!(strip_width_m > 0.0 && strip_width_m < 2.0 * R))
      throw DemInputError(detail::format(
          "add_loading_walls: strip width is {} m, but must be > 0 and below the diameter {} m",
          strip_width_m, 2.0 * R));
    if (strip_face == StripFace::flat) {
      // Flat faces strip_width wide on the highest / lowest disks under them.
      const double hw = 0.5 * strip_width_m;
      double yt = -std::numeric_limits<double>::infinity(), yb = -yt;
      for (const Disk& d : model.disks) {
        if (std::abs(d.position.x) >= hw + d.radius) continue;
        yt = std::max(yt, d.position.y + d.radius);
        yb = std::min(yb, d.position.y - d.radius);
      }
      bottom = Wall::segment({-hw, yb}, {hw, yb}, "bottom");
      top = Wall::segment({-hw, yt}, {hw, yt}, "top");
    } else {
      const double half = std::asin(0.5 * strip_width_m / R);
      const double rt = touching_arc_radius(model, 0.5 * pi - half, 0.5 * pi + half);
      const double rb = touching_arc_radius(model, 1.5 * pi - half, 1.5 * pi + half);
      bottom = Wall::arc({0.0, 0.0}, rb, 1.5 * pi - half, 1.5 * pi + half, "bottom");
      top = Wall::arc({0.0, 0.0}, rt, 0.5 * pi - half, 0.5 * pi + half, "top");
    }
  } else {
    const double margin = 0.5 * (xmax - xmin);
    bottom = Wall::segment({xmin - margin, ymin}, {xmax + margin, ymin}, "bottom");
    top = Wall::segment({xmin - margin, ymax}, {xmax + margin, ymax}, "top");
  }
  for (Wall* w : {&bottom, &top}) {
    w->kn = materials.wall_kn;
    w->ks = materials.wall_ks;
  }
  model.walls.push_back(bottom);
  model.walls.push_back(top);
}

PlatenSchedule::PlatenSchedule(const LabOptions& options)
    : slow_(options.velocity), fast_(options.fast_velocity), quiet_(options.quiet_steps) {}

double PlatenSchedule::next(const LoadPoint& point) {
  const std::size_t broken = point.broken[0] + point.broken[1] + point.broken[2];
  if (broken != broken_) any_break_ = true, last_break_step_ = point.step;
  broken_ = broken;
  if (!(fast_ > slow_)) return slow_;
  if (any_break_ && point.step - last_break_step_ < quiet_) return slow_;
  return fast_;
}

double platen_imbalance(const LoadPoint& point) {
  if (!(point.load > 0.0)) return 0.0;
  return std::abs(point.load_top - point.load_bottom) / point.load;
}

double strength_from_load(LabTest test, double load_n, double size_m, double width_m,
                          double thickness_m) {
  if (test == LabTest::ucs) return load_n / (width_m * thickness_m);
  return 2.0 * load_n / (pi * size_m * thickness_m);
}

double median_critical_time_step(const Model& model, double safety) {
  const std::size_t n = model.disks.size();
  // Per disk, the translational and (divided by r^2) rotational stiffness of its bonds.
  std::vector<double> kt(n, 0.0), kr(n, 0.0);
  for (const Bond& b : model.bonds) {
    const ContactLaw::Params p = contact_law_params(model.contacts[model.type_of(b.i, b.j)]);
    for (std::size_t k : {b.i, b.j}) {
      kt[k] += ContactLaw::translational_stiffness(p);
      kr[k] += ContactLaw::rotational_stiffness(p, 1.0);
    }
  }
  std::vector<double> crit;
  crit.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (model.disks[k].fixity != Fixity::free || kt[k] <= 0.0) continue;
    const double m = model.disks[k].mass;
    // Rotation with I = m r^2 / 2 (simulation.h), I and Ks r^2 both divided by r^2.
    crit.push_back(disk_critical_step(m, kt[k], 0.5 * m, kr[k]));
  }
  if (crit.empty())
    throw DemInputError("median_critical_time_step: no free disk has a bond to estimate it from");
  // The median, not the minimum: density scaling follows (time_step.h says why).
  return safety * critical_time_step(std::move(crit), StepReduction::median);
}

namespace {

void check_loading_model(const Model& model, const char* who) {
  if (model.walls.size() != 2)
    throw DemInputError(
        detail::format("{}: the model has {} walls, but needs the 2 of add_loading_walls", who,
                       model.walls.size()));
}

// The loading run's simulation: the options' damping, time step and density scaling, the bottom
// platen fixed, the top one moving down at the loading velocity.
Simulation loading_simulation(const Model& model, const LabOptions& options) {
  SimulationOptions so;
  so.damping = options.damping;
  so.safety = options.safety;
  so.threads = options.threads;
  so.density_scaling = options.density_scaling;
  so.time_step = options.time_step > 0.0 ? options.time_step
                                         : median_critical_time_step(model, options.safety);
  if (!options.density_scaling && options.time_step == 0.0) so.time_step = 0.0;
  Simulation sim(model, so);
  sim.set_wall_velocity(0, {0.0, 0.0});
  sim.set_wall_velocity(1, {0.0, -options.velocity});
  return sim;
}

LoadPoint read_point(const Simulation& sim,
                     const std::array<std::size_t, contact_type_count>& init) {
  const LoadReading b = sim.wall_load(0), t = sim.wall_load(1);
  LoadPoint p;
  p.step = sim.step_count();
  p.time = sim.time();
  p.displacement = -(t.displacement.y - b.displacement.y);
  p.load_top = t.force.y;      // the disks push the top platen up
  p.load_bottom = -b.force.y;  // and the bottom one down
  p.load = 0.5 * (p.load_top + p.load_bottom);
  p.broken = broken_bonds(sim, init);
  return p;
}

// Steps a fresh loading simulation to `target` with the platen speeds of the recorded `curve`
// and the loading run's chunks (record_every), so it reaches the recorded states bit for bit.
// next_point is the record that ends the current interval (start at 1 for a fresh simulation).
// `after_chunk` runs after every chunk; returning true stops the replay (false is returned).
bool replay_loading(Simulation& sim, const std::vector<LoadPoint>& curve, std::size_t target,
                    std::size_t record_every, std::size_t& next_point,
                    const std::function<bool()>& after_chunk) {
  while (sim.step_count() < target) {
    while (curve[next_point].step <= sim.step_count()) ++next_point;
    sim.set_wall_velocity(1, {0.0, -curve[next_point].velocity});
    sim.step(std::min(record_every, target - sim.step_count()), false);
    if (after_chunk && after_chunk()) return false;
  }
  return true;
}

void check_replayed(const LoadPoint& replayed, const LoadPoint& recorded, const char* what) {
  if (replayed.load != recorded.load)
    throw LabError(detail::format("{} is not deterministic (load {} N at step {}, first run {} N)",
                                  what, replayed.load, recorded.step, recorded.load));
}

// The loading run's scalar results from its curve: the peak, the strength and the linear
// stiffness between 10 and 50 % of the peak.
void summarise_loading(LabResult& result, std::size_t peak_index, double thickness) {
  result.peak_index = peak_index;
  result.peak_load = result.curve[peak_index].load;
  result.displacement_at_peak = result.curve[peak_index].displacement;
  result.strength =
      strength_from_load(result.test, result.peak_load, result.size, result.width, thickness);
  result.stiffness = linear_stiffness(result.curve, peak_index, 0.1, 0.5);
  result.modulus = result.stiffness * result.size / (result.width * thickness);
}

// The stage re-run: the loading replayed from the start to each stage's recorded step, a
// snapshot taken there (Case I, II, III), and the failure classified at the peak. A stop request
// between chunks pauses it (result.paused) with the loading results kept.
void take_stage_snapshots(const Model& model, const LabOptions& options,
                          const std::array<std::size_t, contact_type_count>& initial,
                          bool checkpointing, const FailureRegions& regions, LabResult& result) {
  const LabCheckpoints& ck = options.checkpoints;
  // Stage steps from the recorded curve (first recorded step at or above the level).
  struct Stage {
    LoadStage stage;
    std::size_t index;
  };
  std::vector<Stage> stages;
  auto first_at = [&](double level) -> std::optional<std::size_t> {
    for (std::size_t k = 0; k <= result.peak_index; ++k)
      if (result.curve[k].load >= level) return k;
    return std::nullopt;
  };
  stages.push_back({LoadStage::case_I_peak, result.peak_index});
  if (auto k = first_at(0.5 * result.peak_load))
    stages.push_back({LoadStage::case_II_half_peak, *k});
  if (auto k = first_at(options.case_III_load)) stages.push_back({LoadStage::case_III_2kN, *k});
  std::vector<Stage> by_step = stages;
  std::stable_sort(by_step.begin(), by_step.end(),
                   [&](const Stage& a, const Stage& b) { return a.index < b.index; });

  const auto rerun_start = std::chrono::steady_clock::now();
  Simulation again = loading_simulation(model, options);
  std::vector<StageSnapshot> taken;
  std::size_t next_point = 1;  // the record that ends the re-run's current interval
  const auto after_chunk = [&] {
    if (options.progress) {
      Progress pr;
      pr.step = again.step_count();
      pr.rerun = true;
      pr.target_step = result.curve[result.peak_index].step;
      // The platens' closure as well as the load: the re-run replays the loading's path.
      const LoadPoint now = read_point(again, initial);
      pr.load = now.load, pr.displacement = now.displacement, pr.peak = result.peak_load;
      options.progress(pr);
    }
    return checkpointing && ck.stop && ck.stop();
  };
  for (const Stage& s : by_step) {
    const std::size_t target = result.curve[s.index].step;
    if (!replay_loading(again, result.curve, target, options.record_every, next_point,
                        after_chunk)) {
      result.paused = true;  // the loading results are set, the stages are not
      result.rerun_seconds = seconds_since(rerun_start);
      return;
    }
    const LoadPoint check = read_point(again, initial);
    check_replayed(check, result.curve[s.index], "run_lab_test: the stage re-run");
    taken.push_back({s.stage, target, check.load, check.displacement,
                     again.snapshot(options.max_force_definition)});
  }
  result.rerun_seconds = seconds_since(rerun_start);
  std::sort(taken.begin(), taken.end(), [](const StageSnapshot& a, const StageSnapshot& b) {
    return static_cast<int>(a.stage) < static_cast<int>(b.stage);
  });
  result.stages = std::move(taken);
  result.failure_at_peak = classify_failure(model, result.stages.front().snapshot, regions);
}

}  // namespace

LabResult run_lab_test(const Model& model, LabTest test, double size_m, double width_m,
                       const LabOptions& options) {
  check_options(options);
  check_loading_model(model, "run_lab_test");

  LabResult result;
  result.test = test;
  result.size = size_m;
  result.width = width_m;
  result.thickness = model.thickness;
  result.pixel = 2.0 * model.disks.front().radius;
  result.disks = model.disks.size();
  result.bonds = model.bonds.size();
  result.velocity = options.velocity;

  const auto start = std::chrono::steady_clock::now();
  Simulation sim = loading_simulation(model, options);
  result.time_step = sim.time_step();
  const auto initial = sim.initial_bonds();
  const LabCheckpoints& ck = options.checkpoints;
  const std::string options_text = loading_options_text(test, options);
  LoadingState st;
  if (!ck.resume.empty()) {
    st = resume_loading(ck.resume, sim, options_text, ck.context, result);
  } else {
    st.curve.push_back(read_point(sim, initial));
  }
  std::vector<LoadPoint>& curve = st.curve;
  double& peak = st.peak;
  std::size_t& peak_index = st.peak_index;
  std::size_t& below = st.below;
  const bool checkpointing =
      !ck.dir.empty() && (ck.every_steps > 0 || ck.every_seconds > 0.0 || ck.stop);
  std::size_t last_saved_step = sim.step_count();
  auto last_saved_time = std::chrono::steady_clock::now();
  auto save = [&] {
    CheckpointData data;
    data.context = encode_context(options_text, ck.context, st);
    result.last_checkpoint = save_checkpoint(ck.dir, sim, data);
    last_saved_step = sim.step_count();
    last_saved_time = std::chrono::steady_clock::now();
  };
  // The platen speed of the next interval from the records so far (replayed after a resume, whose
  // decoded curve does not hold the speeds).
  PlatenSchedule schedule(options);
  double speed = options.velocity;
  for (std::size_t k = 0; k < curve.size(); ++k) {
    if (k > 0) curve[k].velocity = speed;
    speed = schedule.next(curve[k]);
  }
  const bool resumed_done = st.done;
  const auto loop_start = std::chrono::steady_clock::now();
  const std::size_t loop_first_step = sim.step_count();
  const auto end_loop = [&] {
    result.loop_seconds = seconds_since(loop_start);
    result.loop_steps = sim.step_count() - loop_first_step;
  };
  bool came_apart = false;
  while (!st.done && sim.step_count() < options.max_steps) {
    sim.set_wall_velocity(1, {0.0, -speed});
    // Unmeasured chunks: a LoadPoint reads loads and bonds, not energies (the replays step the same
    // way, and the motion does not depend on it).
    if (!step_unless_came_apart(sim, options, below)) {
      came_apart = true;
      break;
    }
    LoadPoint p = read_point(sim, initial);
    p.velocity = speed;
    speed = schedule.next(p);
    curve.push_back(p);
    if (p.load > peak) peak = p.load, peak_index = curve.size() - 1;
    const bool damaged = p.broken[0] + p.broken[1] + p.broken[2] > 0;
    const bool post_peak = damaged && p.load < peak;
    if (options.progress) {
      Progress pr;
      pr.step = p.step, pr.load = p.load, pr.peak = peak, pr.displacement = p.displacement;
      pr.post_peak = post_peak;
      options.progress(pr);
    }
    // The drop must persist: a bond breaking under a platen can make the load dip for a wave
    // transit and recover, which is not the post-peak branch.
    below = (damaged && peak > 0.0 && p.load < options.stop_fraction * peak) ? below + 1 : 0;
    if (drop_confirmed(options, below, peak_index) || at_max_displacement(options, p)) break;
    if (!checkpointing) continue;
    const bool stop = ck.stop && ck.stop();
    const std::size_t n = ck.every_steps;
    const bool due = (n > 0 && sim.step_count() / n > last_saved_step / n) ||
                     (ck.every_seconds > 0.0 && seconds_since(last_saved_time) >= ck.every_seconds);
    if (due || (stop && last_saved_step != sim.step_count())) save();
    if (stop) {
      end_loop();
      result.paused = true;
      result.steps = sim.step_count();
      result.run_seconds = seconds_since(start);
      result.curve = std::move(curve);
      return result;
    }
  }
  end_loop();
  result.outcome = came_apart || drop_confirmed(options, below, peak_index)
                       ? Outcome::post_peak_drop
                   : at_max_displacement(options, curve.back()) ? Outcome::max_displacement
                                                                : Outcome::max_steps;
  // A checkpoint of the ended loading run, so that a stop during the stage re-run (which can take
  // as long as the loading up to the peak) resumes with the re-run only.
  st.done = true;
  if (checkpointing && !resumed_done) save();
  if (resumed_done) result.last_checkpoint = result.resumed_from;
  result.curve = std::move(curve);
  result.steps = sim.step_count();
  result.run_seconds = seconds_since(start);
  result.final_snapshot = sim.snapshot(options.max_force_definition);
  const FailureRegions regions = regions_for(0.5 * size_m);  // R, or H/2 of the rectangle
  result.failure_at_end = classify_failure(model, result.final_snapshot, regions);
  summarise_loading(result, peak_index, model.thickness);
  if (!options.stage_snapshots || result.peak_load <= 0.0) return result;
  take_stage_snapshots(model, options, initial, checkpointing, regions, result);
  return result;
}

HoldCheck hold_check(const Model& model, const LabResult& result, const LabOptions& options,
                     const HoldOptions& hold) {
  check_options(options);
  check_loading_model(model, "hold_check");
  if (!(hold.fraction > 0.0 && hold.fraction <= 1.0))
    throw DemInputError(
        detail::format("hold_check: fraction is {}, but must be in (0, 1]", hold.fraction));
  if (hold.steps == 0) throw DemInputError("hold_check: steps is 0, but must be >= 1");
  if (!(hold.tolerance >= 0.0 && hold.tolerance < 1.0))
    throw DemInputError(
        detail::format("hold_check: tolerance is {}, but must be in [0, 1)", hold.tolerance));
  if (result.curve.empty() || result.peak_index >= result.curve.size() || !(result.peak_load > 0.0))
    throw DemInputError("hold_check: the result has no peak (run_lab_test first)");
  const std::vector<LoadPoint>& curve = result.curve;
  std::size_t start = 0;  // the first record on the rising branch at or above the held level
  while (start < result.peak_index && curve[start].load < hold.fraction * result.peak_load) ++start;

  const auto t0 = std::chrono::steady_clock::now();
  Simulation sim = loading_simulation(model, options);
  const auto initial = sim.initial_bonds();
  const std::size_t end = curve[start].step + hold.steps;
  const auto report = [&](const LoadPoint& p) {
    if (!options.progress) return;
    Progress pr;
    pr.step = p.step, pr.load = p.load, pr.peak = result.peak_load;
    pr.displacement = p.displacement, pr.hold = true, pr.target_step = end;
    options.progress(pr);
  };
  std::size_t next_point = 1;
  replay_loading(sim, curve, curve[start].step, options.record_every, next_point, [&] {
    report(read_point(sim, initial));
    return false;
  });
  const LoadPoint first = read_point(sim, initial);
  check_replayed(first, curve[start], "hold_check: the replay to the held level");

  HoldCheck out;
  out.fraction = hold.fraction;
  out.tolerance = hold.tolerance;
  out.start = first;
  out.min_load = first.load;
  out.curve.push_back(first);
  sim.set_wall_velocity(1, {0.0, 0.0});
  while (sim.step_count() < end) {
    sim.step(std::min(options.record_every, end - sim.step_count()), false);
    LoadPoint p = read_point(sim, initial);
    p.velocity = 0.0;
    out.min_load = std::min(out.min_load, p.load);
    out.curve.push_back(p);
    report(p);
  }
  out.end = out.curve.back();
  const auto total = [](const LoadPoint& p) { return p.broken[0] + p.broken[1] + p.broken[2]; };
  out.broken_during = total(out.end) - total(first);
  out.change = first.load > 0.0 ? out.end.load / first.load - 1.0 : 0.0;
  out.holds = out.change >= -hold.tolerance;
  out.seconds = seconds_since(t0);
  return out;
}

std::vector<RatePoint> rate_study(const Model& model_without_walls, const Materials& materials,
                                  LabTest test, double size_m, double width_m,
                                  const std::vector<double>& velocities,
                                  const LabOptions& options) {
  if (velocities.empty()) throw DemInputError("rate_study: no velocity given");
  Model model = model_without_walls;
  add_loading_walls(model, test, materials, options.strip_width, options.strip_face);
  std::vector<RatePoint> points;
  for (const double v : velocities) {
    LabOptions o = options;
    o.velocity = v;
    o.stage_snapshots = false;
    const LabResult r = run_lab_test(model, test, size_m, width_m, o);
    points.push_back({v, r.peak_load, r.strength, r.displacement_at_peak,
                      platen_imbalance(r.curve[r.peak_index]), r.steps, r.outcome, r.run_seconds});
  }
  return points;
}

RateReading read_rate_study(const std::vector<RatePoint>& points,
                            const RateReadingOptions& options) {
  if (!(options.tolerance > 0.0)) throw DemInputError("read_rate_study: tolerance must be > 0");
  std::vector<RatePoint> usable;
  for (const RatePoint& p : points) {
    if (!(p.velocity > 0.0)) throw DemInputError("read_rate_study: velocities must be > 0");
    if (p.outcome == Outcome::post_peak_drop) usable.push_back(p);
  }
  std::stable_sort(usable.begin(), usable.end(),
                   [](const RatePoint& a, const RatePoint& b) { return a.velocity > b.velocity; });
  RateReading reading;
  reading.usable_points = usable.size();
  for (std::size_t k = 0; k < usable.size(); ++k) {
    if (usable.size() - 1 - k < options.min_slower) break;
    double spread = 0.0;
    for (std::size_t j = k + 1; j < usable.size(); ++j)
      spread = std::max(spread, std::abs(usable[j].peak_load / usable[k].peak_load - 1.0));
    if (spread < options.tolerance) {
      reading.converged_velocity = usable[k].velocity;
      reading.slower_points = usable.size() - 1 - k;
      reading.spread_below = spread;
      break;
    }
  }
  return reading;
}

}  // namespace mixlab::dem::lab
