// The DEM engine's time loop. Layout for speed (docs/dem.md "Determinism and performance"):
//  - disks and contacts are structures of arrays in an internal order: disks sorted by cell
//    (row-major) then by position, so neighbours are close in memory and the order does not
//    depend on the Model's numbering; contacts sorted by their internal (i, j) with i < j;
//  - the contact loop writes one (Fx, Fy, Fs) per contact and nothing else shared; the disk loop
//    gathers its contacts through a CSR list in a fixed order, so the sums are the same bits for
//    any number of threads (no atomics, no reductions over doubles);
//  - the contact model is a template parameter (laws.h): no virtual call in the inner loop;
//  - the neighbour list is rebuilt only when something moved more than half the Verlet skin.
#include "mixlab/dem/simulation.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <numeric>
#include <type_traits>
#include <utility>

#if defined(__SSE2__)
#include <immintrin.h>  // SSE2 everywhere; AVX only inside target("avx") functions
#endif

#include "mixlab/dem/checkpoint.h"
#include "mixlab/dem/errors.h"
#include "mixlab/dem/laws.h"
#include "mixlab/dem/time_step.h"
#include "text.h"

namespace mixlab::dem {
namespace {

using Laws = ContactLaw;
using LawParams = Laws::Params;
using BondState = laws::ContactBond::State;

// Contact flag bits.
constexpr std::uint8_t bonded_bit = 1;
constexpr std::uint8_t initially_bonded_bit = 2;
constexpr int outcome_shift = 2;  // bits 2..3: BondOutcome of a bond that broke
// The stored overlap is not that of the previous step (the contact is new or was skipped as open
// and unloaded), so the contact loop must take the previous distance from the positions.
constexpr std::uint8_t stale_bit = 16;

// The per-disk state the force and integration loops touch, one cache line per disk, so that a
// contact gathers its two disks with two line reads instead of twelve scattered ones.
struct alignas(64) DiskState {
  double x, y;    // m, position x(n)
  double vx, vy;  // m/s, velocity v(n-1/2)
  double w;       // rad/s, angular velocity
  double r;       // m, radius
  double inv_m;   // 1/kg (0 for prescribed disks)
  double inv_i;   // 1/(kg m^2)
};

struct ContactForce {
  double fx, fy, fs;  // force on j (the disk, for wall contacts) and the signed shear force
};

// The disks binned in a grid of square cells of side `cell` (m) from (x0, y0), ncx by ncy, row
// major: the disks of cell c are cell_disks[cell_start[c] .. cell_start[c + 1]), in disk order,
// and disk k is in cell disk_cell[k].
struct CellGrid {
  double x0, y0, cell;
  std::size_t ncx, ncy;
  std::vector<std::uint32_t> cell_start, cell_disks, disk_cell;
};

std::uint64_t pair_key(std::uint32_t i, std::uint32_t j) {
  return (static_cast<std::uint64_t>(i) << 32) | j;
}

#if !defined(__SSE2__)
// 1, -1 or 0 (also for NaN), without branches: the signs of vibrating disks' velocities are
// unpredictable, and the damped disk loop takes three per disk.
double sign_of(double v) {
  return static_cast<double>(static_cast<int>(v > 0.0) - static_cast<int>(v < 0.0));
}
#else
// The signs 1, -1 or 0 (also for NaN) of two lanes at once, without branches (the signs of
// vibrating disks' velocities are unpredictable): 1.0 - 0.0, 0.0 - 1.0 or 0.0 - 0.0, the same
// bits as the int difference converted to double (the non-SSE2 sign_of).
__m128d sign_of2(__m128d v) {
  const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
  return _mm_sub_pd(_mm_and_pd(_mm_cmpgt_pd(v, zero), one), _mm_and_pd(_mm_cmplt_pd(v, zero), one));
}

// The local damping forces -alpha |F| sign(v) of (fx, fy) with velocity (vx, vy) at v, and of the
// torque tq with spin w: the scalar expressions lane by lane (fewer instructions than three
// scalar signs).
void damping_forces(double alpha, double fx, double fy, double tq, const double* v, double w,
                    double& dfx, double& dfy, double& dtq) {
  const __m128d na = _mm_set1_pd(-alpha), mag = _mm_set1_pd(-0.0);
  const __m128d d =
      _mm_mul_pd(_mm_mul_pd(na, _mm_andnot_pd(mag, _mm_set_pd(fy, fx))), sign_of2(_mm_load_pd(v)));
  dfx = _mm_cvtsd_f64(d);
  dfy = _mm_cvtsd_f64(_mm_unpackhi_pd(d, d));
  dtq = -alpha * std::abs(tq) * _mm_cvtsd_f64(sign_of2(_mm_set_sd(w)));
}

// The widest fast path the options allow and the CPU has.
Simd simd_level(Simd wanted) {
  Simd have = Simd::sse2;
  if (__builtin_cpu_supports("avx")) have = Simd::avx;
  if (wanted == Simd::best) return have;
  return static_cast<std::uint8_t>(wanted) < static_cast<std::uint8_t>(have) ? have : wanted;
}
#endif

}  // namespace

struct Simulation::State {
  Model model;
  SimulationOptions opt;
  int threads = 1;
  bool parallel = false;   // n >= options.min_parallel_disks
  Simd simd = Simd::none;  // the fast path in use: options.simd capped by the CPU (setup)

  // Disks, internal order.
  std::size_t n = 0;
  std::vector<std::uint32_t> to_model, to_internal;
  std::vector<DiskState> ds;
  std::vector<double> theta, m, inertia;
  std::vector<std::uint8_t> fixity, phase;
  std::vector<double> xb, yb;    // positions at the last neighbour build
  std::vector<double> damp_acc;  // J, per disk, midpoint-rule damping dissipation
  std::vector<double> pfx, pfy;  // N, contact force on prescribed disks at the last step
  std::vector<std::uint32_t> prescribed;
  std::vector<double> meas_ke, meas_kh, meas_dc;  // per disk, filled on measured steps

  // Ball-ball contacts (candidate pairs within the skin plus intact bonds), sorted by (i, j).
  std::vector<std::uint32_t> ci, cj;
  std::vector<std::uint8_t> ctype, cflags;
  std::vector<double> cov, cfs, cnb, csb, cfric, crel;
  std::vector<ContactForce> cforce;
  std::vector<std::uint32_t> adj_off, adj;  // per disk: (contact << 1) | (disk is i)
  // The disk loop's view of the contact list, rebuilt after each neighbour build (index_contacts):
  // contacts [row_off[k], row_off[k+1]) have i == k (the list is sorted by i); in_adj[in_off[k] ..
  // in_off[k+1]) are those with j == k, in contact order. adj lists the same contacts for a disk in
  // the same order (its j-contacts have smaller indices than its i-contacts), so summing through
  // these two gives the same bits without the sign and the index decoding.
  std::vector<std::uint32_t> row_off, in_off, in_adj;
  // The contact list the three above index: its build count, and the address of its storage,
  // which changes whenever the list is replaced (build_neighbours swaps in new vectors; a restore
  // assigns new ones), so advance() re-indexes after either.
  std::size_t indexed_build = 0;
  const std::uint32_t* indexed_list = nullptr;
  // Upper bound on any disk's distance from its position at the last build (m), grown each step by
  // dt * max speed, so the disk loop need not compare every disk with xb, yb; the exact check runs
  // only once the bound reaches half the skin (advance()). move_ulp: rounding allowance per step
  // (m).
  double move_bound = 0.0, move_ulp = 0.0;

  // Wall contacts (candidates), sorted by (disk, wall).
  std::vector<std::uint32_t> wdisk, wwall;
  std::vector<double> wov, wfs, wfric;
  std::vector<ContactForce> wforce;
  std::vector<std::uint32_t> wall_off;  // per disk CSR into the wall contacts

  // Walls.
  std::vector<Vec2> wall_disp, wall_vel, wall_force, wall_prev_move, wall_disp_build;
  std::vector<std::array<LawParams, 2>> wall_params;  // per wall, per disk phase

  std::array<LawParams, contact_type_count> params{};
  double dt = 0.0, skin = 0.0;
  std::size_t steps = 0;
  std::size_t builds = 0;
  bool rebuild_due = false;

  // Energy bookkeeping.
  double boundary_acc = 0.0;  // J, midpoint-rule work of walls and prescribed disks
  double retired_friction = 0.0, retired_breakage = 0.0;
  double initial_energy = 0.0;
  double energy_floor = 0.0;  // J, see check_stability
  Energies last{};
  std::size_t last_measured = 0;
  std::array<std::size_t, contact_type_count> initial_bonds{};

  void setup();
  // The steps of setup(), in order (see there).
  void apply_options();
  void order_disks(double cell);
  void load_disks();
  void load_laws();
  void load_bonds();
  // Per disk, the translational (N/m) and rotational (N m) stiffness of its touching or bonded
  // contacts (time_step.h).
  void contact_stiffness(std::vector<double>& kt, std::vector<double>& kr) const;
  // kmax_type: N/m, the stiffest contact type's larger spring (a disk without contacts gets one).
  void set_time_step(double kmax_type);
  void scale_density(const std::vector<double>& kt, const std::vector<double>& kr,
                     double kmax_type);
  void set_initial_energies(double kmax_type, double rmax);  // rmax: m, largest radius
  void advance(std::size_t count, bool measure_last);
  void build_neighbours();
  // The steps of build_neighbours(), in order.
  CellGrid bin_disks() const;
  std::vector<std::uint64_t> candidate_keys(const CellGrid& grid) const;
  void merge_contacts(const std::vector<std::uint64_t>& keys);
  void index_adjacency();
  void update_wall_contacts();
  void contact_forces();  // inside a parallel region
  void index_contacts();  // after a neighbour build: row_off, in_off, in_adj, move bound
  void wall_contact_forces();
  template <bool Damped, bool Measure>
  void integrate(double& max_shared);  // inside a parallel region
  template <bool Damped, bool Measure>
  double forces_and_motion();
  void finish_step(bool measure);
  void measure_energies();
  void check_stability() const;
  Vec2 wall_closest(std::size_t wall, double px, double py) const;
  double elastic_energy() const;
  int nthreads() const { return threads; }
};

// ---------------------------------------------------------------------------------------------
// Set-up: options, the internal disk order, disks, laws and bonds, the first neighbour build,
// the time step (and density scaling) and the initial energies, in that order.

namespace {

[[noreturn]] void bad_input(const std::string& what) {
  throw DemInputError("Simulation: " + what);
}

// The smallest and largest disk radius (m); +inf and 0 without disks.
std::pair<double, double> radius_range(const std::vector<Disk>& disks) {
  double rmin = std::numeric_limits<double>::infinity(), rmax = 0.0;
  for (const Disk& d : disks) {
    rmin = std::min(rmin, d.radius);
    rmax = std::max(rmax, d.radius);
  }
  return {rmin, rmax};
}

}  // namespace

void Simulation::State::setup() {
  model.validate();
  apply_options();
  const auto [rmin, rmax] = radius_range(model.disks);
  skin = opt.skin > 0.0 ? opt.skin : 0.2 * rmin;
  order_disks(2.0 * rmax + skin);
  load_disks();
  load_laws();
  load_bonds();
  build_neighbours();
  double kmax_type = 0.0;  // fallback for a disk without contacts: one contact of the stiffest type
  for (const LawParams& p : params)
    kmax_type = std::max(kmax_type, Laws::translational_stiffness(p));
  set_time_step(kmax_type);
  set_initial_energies(kmax_type, rmax);
}

void Simulation::State::apply_options() {
  if (!(opt.damping >= 0.0 && opt.damping < 1.0))
    bad_input(detail::format("options.damping is {}, but must be in [0, 1)", opt.damping));
  if (!(opt.safety > 0.0 && opt.safety <= 1.0))
    bad_input(detail::format("options.safety is {}, but must be in (0, 1]", opt.safety));
  if (!(opt.time_step >= 0.0) || !std::isfinite(opt.time_step))
    bad_input(detail::format("options.time_step is {} s, but must be >= 0", opt.time_step));
  if (opt.density_scaling && !(opt.time_step > 0.0))
    bad_input("options.density_scaling needs options.time_step > 0");
  if (!(opt.skin >= 0.0) || !std::isfinite(opt.skin))
    bad_input(detail::format("options.skin is {} m, but must be >= 0", opt.skin));
  if (opt.threads < 0)
    bad_input(detail::format("options.threads is {}, but must be >= 0", opt.threads));
  if (opt.check_every == 0) bad_input("options.check_every is 0, but must be >= 1");
  threads = opt.threads > 0 ? opt.threads : omp_get_max_threads();
#if defined(__SSE2__)
  simd = simd_level(opt.simd);
#endif
  n = model.disks.size();
  parallel = n >= opt.min_parallel_disks;
  if (n >= (1u << 31)) bad_input("too many disks for 32-bit indices");
}

void Simulation::State::order_disks(double cell) {
  // Internal order: by cell (row-major) then by y, x; ties (coincident disks) by model index.
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0;
  for (const Disk& d : model.disks) {
    x0 = std::min(x0, d.position.x);
    y0 = std::min(y0, d.position.y);
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  auto cell_of = [&](const Disk& d) {
    return std::pair<long long, long long>{
        static_cast<long long>(std::floor((d.position.y - y0) / cell)),
        static_cast<long long>(std::floor((d.position.x - x0) / cell))};
  };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const Disk& da = model.disks[a];
    const Disk& db = model.disks[b];
    const auto ca = cell_of(da), cb = cell_of(db);
    if (ca != cb) return ca < cb;
    if (da.position.y != db.position.y) return da.position.y < db.position.y;
    if (da.position.x != db.position.x) return da.position.x < db.position.x;
    return a < b;
  });
  to_model = order;
  to_internal.assign(n, 0);
  for (std::uint32_t k = 0; k < n; ++k) to_internal[order[k]] = k;
}

void Simulation::State::load_disks() {
  ds.assign(n, DiskState{});
  theta.assign(n, 0.0), m.resize(n), inertia.resize(n);
  fixity.resize(n), phase.resize(n);
  damp_acc.assign(n, 0.0), pfx.assign(n, 0.0), pfy.assign(n, 0.0);
  for (std::uint32_t k = 0; k < n; ++k) {
    const Disk& d = model.disks[to_model[k]];
    ds[k].x = d.position.x, ds[k].y = d.position.y;
    ds[k].vx = d.velocity.x, ds[k].vy = d.velocity.y;
    ds[k].w = d.fixity == Fixity::free ? d.spin : 0.0;
    ds[k].r = d.radius;
    m[k] = d.mass;
    inertia[k] = 0.5 * d.mass * d.radius * d.radius;
    fixity[k] = static_cast<std::uint8_t>(d.fixity);
    phase[k] = static_cast<std::uint8_t>(d.phase);
    if (d.fixity == Fixity::prescribed) prescribed.push_back(k);
  }
}

void Simulation::State::load_laws() {
  for (ContactType t : all_contact_types) {
    params[static_cast<std::size_t>(t)] = contact_law_params(model.contacts[t]);
  }
  const std::size_t nw = model.walls.size();
  wall_disp.assign(nw, {}), wall_force.assign(nw, {}), wall_prev_move.assign(nw, {});
  wall_disp_build.assign(nw, {});
  wall_vel.resize(nw);
  wall_params.resize(nw);
  for (std::size_t wi = 0; wi < nw; ++wi) {
    const Wall& wall = model.walls[wi];
    wall_vel[wi] = wall.velocity;
    for (Phase p : {Phase::aggregate, Phase::matrix}) {
      const BallStiffness& b = model.ball[static_cast<std::size_t>(p)];
      LawParams lp{{1.0}, {1.0, 0.0}};
      if (b.kn > 0.0 && b.ks > 0.0)
        lp = LawParams{
            {series_stiffness(b.kn, wall.kn)},
            {series_stiffness(b.ks, wall.ks), model.contacts[ball_wall_type(p)].friction}};
      wall_params[wi][static_cast<std::size_t>(p)] = lp;
    }
  }
}

void Simulation::State::load_bonds() {
  // Bonds become the initial contact list (sorted), merged into the first neighbour build.
  std::vector<std::pair<std::uint64_t, std::size_t>> bond_keys;
  for (std::size_t b = 0; b < model.bonds.size(); ++b) {
    std::uint32_t i = to_internal[model.bonds[b].i], j = to_internal[model.bonds[b].j];
    if (i > j) std::swap(i, j);
    bond_keys.emplace_back(pair_key(i, j), b);
  }
  std::sort(bond_keys.begin(), bond_keys.end());
  for (const auto& [key, b] : bond_keys) {
    const auto i = static_cast<std::uint32_t>(key >> 32);
    const auto j = static_cast<std::uint32_t>(key & 0xffffffffu);
    const ContactType t =
        ball_ball_type(static_cast<Phase>(phase[i]), static_cast<Phase>(phase[j]));
    ci.push_back(i), cj.push_back(j);
    ctype.push_back(static_cast<std::uint8_t>(t));
    cflags.push_back(bonded_bit | initially_bonded_bit | stale_bit);
    const double ov = ds[i].r + ds[j].r - std::hypot(ds[j].x - ds[i].x, ds[j].y - ds[i].y);
    cov.push_back(ov), cfs.push_back(0.0);
    cnb.push_back(model.bonds[b].n_strength), csb.push_back(model.bonds[b].s_strength);
    cfric.push_back(0.0), crel.push_back(0.0);
    cforce.push_back({0.0, 0.0, 0.0});
    ++initial_bonds[static_cast<std::size_t>(t)];
  }
}

void Simulation::State::contact_stiffness(std::vector<double>& kt, std::vector<double>& kr) const {
  kt.assign(n, 0.0), kr.assign(n, 0.0);
  for (std::size_t c = 0; c < ci.size(); ++c) {
    if (!((cflags[c] & bonded_bit) || cov[c] > 0.0)) continue;
    const LawParams& p = params[ctype[c]];
    for (std::uint32_t k : {ci[c], cj[c]}) {
      kt[k] += Laws::translational_stiffness(p);
      kr[k] += Laws::rotational_stiffness(p, ds[k].r);
    }
  }
  for (std::size_t c = 0; c < wdisk.size(); ++c) {
    if (!(wov[c] > 0.0)) continue;
    const LawParams& p = wall_params[wwall[c]][phase[wdisk[c]]];
    const std::uint32_t k = wdisk[c];
    kt[k] += Laws::translational_stiffness(p);
    kr[k] += Laws::rotational_stiffness(p, ds[k].r);
  }
}

void Simulation::State::set_time_step(double kmax_type) {
  // Stable time step from the contacts present at set-up (touching or bonded).
  std::vector<double> kt, kr;
  contact_stiffness(kt, kr);
  std::vector<double> disk_steps;
  disk_steps.reserve(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    if (fixity[k] != static_cast<std::uint8_t>(Fixity::free)) continue;
    double ktk = kt[k], krk = kr[k];
    if (ktk == 0.0 && kmax_type > 0.0) ktk = kmax_type, krk = kmax_type * ds[k].r * ds[k].r;
    disk_steps.push_back(disk_critical_step(m[k], ktk, inertia[k], krk));
  }
  // The minimum: every disk is stable with its real mass (time_step.h).
  const double crit = critical_time_step(std::move(disk_steps), StepReduction::minimum);
  if (opt.time_step > 0.0) {
    dt = opt.time_step;
  } else {
    if (!std::isfinite(crit))
      bad_input(
          "cannot estimate a stable time step (no free disk with a stiffness); give "
          "options.time_step");
    dt = opt.safety * crit;
  }
  if (opt.density_scaling) scale_density(kt, kr, kmax_type);
  for (std::uint32_t k = 0; k < n; ++k) {
    const bool free = fixity[k] == static_cast<std::uint8_t>(Fixity::free);
    ds[k].inv_m = free ? 1.0 / m[k] : 0.0;
    ds[k].inv_i = free ? 1.0 / inertia[k] : 0.0;
  }
}

void Simulation::State::scale_density(const std::vector<double>& kt, const std::vector<double>& kr,
                                      double kmax_type) {
  // m' such that safety*sqrt(m'/k) = dt; the inertia rotational_inertia_margin times the one
  // that would make the rotational step equal dt. Why the margin: a shear spring moves the
  // contact point through both translation and rotation (v_t + r w), so with I' = sum(ks r^2)
  // (dt/safety)^2 the coupled mode is twice as stiff as either estimate, and local damping, which
  // opposes the sign of v(n-1/2), makes a mode that reverses every step (1 + alpha) times
  // stiffer. Gershgorin's bound on the mass-normalised stiffness of a disk with equal kn and ks
  // is (1 + sqrt 2 + 2/sqrt(margin)) (safety/dt)^2, so margin 4 keeps omega^2 dt^2 (1 + alpha)
  // below the leapfrog limit 4 for alpha <= 0.8 at safety 0.8 (without it a two-bond aggregate
  // disk of a 2.5 mm IDT grew 1.19x per step). Static results do not depend on the inertia.
  constexpr double rotational_inertia_margin = 4.0;
  const double s = (dt / opt.safety) * (dt / opt.safety);
  for (std::uint32_t k = 0; k < n; ++k) {
    if (fixity[k] != static_cast<std::uint8_t>(Fixity::free)) continue;
    double ktk = kt[k] > 0.0 ? kt[k] : kmax_type;
    double krk = kr[k] > 0.0 ? kr[k] : kmax_type * ds[k].r * ds[k].r;
    m[k] = ktk * s;
    inertia[k] = std::max(rotational_inertia_margin * krk * s, 0.5 * m[k] * ds[k].r * ds[k].r);
  }
}

void Simulation::State::set_initial_energies(double kmax_type, double rmax) {
  // Initial energy: kinetic of free disks plus what the initial overlaps store.
  double e0 = 0.0;
  for (std::uint32_t k = 0; k < n; ++k)
    if (fixity[k] == static_cast<std::uint8_t>(Fixity::free))
      e0 += 0.5 * m[k] * (ds[k].vx * ds[k].vx + ds[k].vy * ds[k].vy) +
            0.5 * inertia[k] * ds[k].w * ds[k].w;
  e0 += elastic_energy();
  initial_energy = e0;
  energy_floor = 1e-12 * kmax_type * rmax * rmax;
  for (const auto& wp : wall_params)
    for (const LawParams& p : wp)
      energy_floor =
          std::max(energy_floor, 1e-12 * Laws::NormalLaw::stiffness(p.normal) * rmax * rmax);
  last.initial = e0;
  last.kinetic = e0 - elastic_energy();
  last.elastic = elastic_energy();
  meas_ke.assign(n, 0.0), meas_kh.assign(n, 0.0), meas_dc.assign(n, 0.0);
}

// ---------------------------------------------------------------------------------------------
// Neighbour search: cell grid of size 2*r_max + skin; a pair is a candidate when its gap is below
// the skin. State (shear force, overlap, bond, dissipation) is carried over by merging the sorted
// old and new lists; intact bonds stay whatever their gap.

Vec2 Simulation::State::wall_closest(std::size_t wi, double px, double py) const {
  const Wall& wall = model.walls[wi];
  const Vec2 d = wall_disp[wi];
  if (wall.shape == Wall::Shape::segment) {
    const double ax = wall.a.x + d.x, ay = wall.a.y + d.y;
    const double ex = wall.b.x - wall.a.x, ey = wall.b.y - wall.a.y;
    double s = ((px - ax) * ex + (py - ay) * ey) / (ex * ex + ey * ey);
    s = std::clamp(s, 0.0, 1.0);
    return {ax + s * ex, ay + s * ey};
  }
  const double cx = wall.centre.x + d.x, cy = wall.centre.y + d.y;
  double phi = std::atan2(py - cy, px - cx);
  // Bring phi into [begin, begin + 2 pi), then clamp to the nearer end if outside the arc.
  const double two_pi = 2.0 * std::numbers::pi;
  phi = wall.angle_begin + std::fmod(std::fmod(phi - wall.angle_begin, two_pi) + two_pi, two_pi);
  if (phi > wall.angle_end) {
    const double to_end = phi - wall.angle_end;
    const double to_begin = wall.angle_begin + two_pi - phi;
    phi = to_end <= to_begin ? wall.angle_end : wall.angle_begin;
  }
  return {cx + wall.radius * std::cos(phi), cy + wall.radius * std::sin(phi)};
}

void Simulation::State::build_neighbours() {
  merge_contacts(candidate_keys(bin_disks()));
  index_adjacency();
  update_wall_contacts();
  xb.resize(n), yb.resize(n);
  for (std::size_t k = 0; k < n; ++k) xb[k] = ds[k].x, yb[k] = ds[k].y;
  wall_disp_build = wall_disp;
  ++builds;
  rebuild_due = false;
}

// The disks binned in cells of side 2 r_max + skin. Throws DemInstabilityError when a position is
// not finite or the disks spread over far more cells than there are disks (the model exploded).
CellGrid Simulation::State::bin_disks() const {
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0, rmax = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    x0 = std::min(x0, ds[k].x), x1 = std::max(x1, ds[k].x);
    y0 = std::min(y0, ds[k].y), y1 = std::max(y1, ds[k].y);
    rmax = std::max(rmax, ds[k].r);
  }
  if (!(std::isfinite(x0) && std::isfinite(x1) && std::isfinite(y0) && std::isfinite(y1)))
    throw DemInstabilityError(detail::format(
        "Simulation: non-finite disk position at step {} (time step {} s too large?)", steps, dt));
  const double cell = 2.0 * rmax + skin;
  const auto ncx = static_cast<std::size_t>((x1 - x0) / cell) + 1;
  const auto ncy = static_cast<std::size_t>((y1 - y0) / cell) + 1;
  if (ncx * ncy > 64 * n + 1024)
    throw DemInstabilityError(detail::format(
        "Simulation: the disks spread over {} x {} cells at step {}; the model has exploded", ncx,
        ncy, steps));
  CellGrid g{x0, y0, cell, ncx, ncy, {}, {}, {}};
  g.cell_start.assign(ncx * ncy + 1, 0), g.cell_disks.resize(n), g.disk_cell.resize(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    const auto cx = static_cast<std::size_t>((ds[k].x - x0) / cell);
    const auto cy = static_cast<std::size_t>((ds[k].y - y0) / cell);
    g.disk_cell[k] = static_cast<std::uint32_t>(cy * ncx + cx);
    ++g.cell_start[g.disk_cell[k] + 1];
  }
  for (std::size_t c = 0; c < ncx * ncy; ++c) g.cell_start[c + 1] += g.cell_start[c];
  {
    std::vector<std::uint32_t> fill(g.cell_start.begin(), g.cell_start.end() - 1);
    for (std::uint32_t k = 0; k < n; ++k) g.cell_disks[fill[g.disk_cell[k]]++] = k;
  }
  return g;
}

// The candidate pairs (i < j) whose gap is below the skin, as pair keys sorted by (i, j).
std::vector<std::uint64_t> Simulation::State::candidate_keys(const CellGrid& g) const {
  std::vector<std::uint64_t> keys;
  keys.reserve(3 * n);
  std::vector<std::uint32_t> js;
  for (std::uint32_t i = 0; i < n; ++i) {
    js.clear();
    const long long cx = static_cast<long long>(g.disk_cell[i] % g.ncx);
    const long long cy = static_cast<long long>(g.disk_cell[i] / g.ncx);
    for (long long oy = -1; oy <= 1; ++oy) {
      const long long yy = cy + oy;
      if (yy < 0 || yy >= static_cast<long long>(g.ncy)) continue;
      for (long long ox = -1; ox <= 1; ++ox) {
        const long long xx = cx + ox;
        if (xx < 0 || xx >= static_cast<long long>(g.ncx)) continue;
        const auto cc = static_cast<std::size_t>(yy) * g.ncx + static_cast<std::size_t>(xx);
        for (std::uint32_t p = g.cell_start[cc]; p < g.cell_start[cc + 1]; ++p) {
          const std::uint32_t j = g.cell_disks[p];
          if (j <= i) continue;
          const double dx = ds[j].x - ds[i].x, dy = ds[j].y - ds[i].y,
                       reach = ds[i].r + ds[j].r + skin;
          if (dx * dx + dy * dy < reach * reach) js.push_back(j);
        }
      }
    }
    std::sort(js.begin(), js.end());
    for (std::uint32_t j : js) keys.push_back(pair_key(i, j));
  }
  return keys;
}

// The new contact list: the candidates `keys` merged with the old list, whose contacts keep
// their state; an intact bond stays whatever its gap, an open contact that left retires its
// dissipation.
void Simulation::State::merge_contacts(const std::vector<std::uint64_t>& keys) {
  const std::size_t old_count = ci.size();
  std::vector<std::uint32_t> nci, ncj;
  std::vector<std::uint8_t> nctype, ncflags;
  std::vector<double> ncov, ncfs, ncnb, ncsb, ncfric, ncrel;
  std::vector<ContactForce> ncforce;
  const std::size_t cap = keys.size() + 16;
  for (auto* v : {&nci, &ncj}) v->reserve(cap);
  for (auto* v : {&ncov, &ncfs, &ncnb, &ncsb, &ncfric, &ncrel}) v->reserve(cap);
  nctype.reserve(cap), ncflags.reserve(cap), ncforce.reserve(cap);
  auto copy_old = [&](std::size_t c) {
    nci.push_back(ci[c]), ncj.push_back(cj[c]), nctype.push_back(ctype[c]);
    ncflags.push_back(cflags[c]), ncov.push_back(cov[c]), ncfs.push_back(cfs[c]);
    ncnb.push_back(cnb[c]), ncsb.push_back(csb[c]), ncfric.push_back(cfric[c]);
    ncrel.push_back(crel[c]), ncforce.push_back(cforce[c]);
  };
  auto add_new = [&](std::uint64_t key) {
    const auto i = static_cast<std::uint32_t>(key >> 32);
    const auto j = static_cast<std::uint32_t>(key & 0xffffffffu);
    nci.push_back(i), ncj.push_back(j);
    nctype.push_back(static_cast<std::uint8_t>(
        ball_ball_type(static_cast<Phase>(phase[i]), static_cast<Phase>(phase[j]))));
    ncflags.push_back(stale_bit);
    ncov.push_back(ds[i].r + ds[j].r -
                   std::sqrt((ds[j].x - ds[i].x) * (ds[j].x - ds[i].x) +
                             (ds[j].y - ds[i].y) * (ds[j].y - ds[i].y)));
    ncfs.push_back(0.0), ncnb.push_back(0.0), ncsb.push_back(0.0);
    ncfric.push_back(0.0), ncrel.push_back(0.0), ncforce.push_back({0.0, 0.0, 0.0});
  };
  std::size_t a = 0, b = 0;
  while (a < keys.size() || b < old_count) {
    const std::uint64_t ka = a < keys.size() ? keys[a] : std::numeric_limits<std::uint64_t>::max();
    const std::uint64_t kb =
        b < old_count ? pair_key(ci[b], cj[b]) : std::numeric_limits<std::uint64_t>::max();
    if (ka == kb) {
      copy_old(b);
      ++a, ++b;
    } else if (ka < kb) {
      add_new(ka);
      ++a;
    } else {
      if (cflags[b] & bonded_bit) {
        copy_old(b);  // an intact bond stays in the list however far it has stretched
      } else {
        retired_friction += cfric[b];
        retired_breakage += crel[b];
      }
      ++b;
    }
  }
  ci.swap(nci), cj.swap(ncj), ctype.swap(nctype), cflags.swap(ncflags), cov.swap(ncov);
  cfs.swap(ncfs), cnb.swap(ncnb), csb.swap(ncsb), cfric.swap(ncfric), crel.swap(ncrel);
  cforce.swap(ncforce);
}

// The per-disk CSR (adj_off, adj) of the contact list, in contact order.
void Simulation::State::index_adjacency() {
  adj_off.assign(n + 1, 0);
  for (std::size_t c = 0; c < ci.size(); ++c) ++adj_off[ci[c] + 1], ++adj_off[cj[c] + 1];
  for (std::size_t k = 0; k < n; ++k) adj_off[k + 1] += adj_off[k];
  adj.assign(adj_off[n], 0);
  {
    std::vector<std::uint32_t> fill(adj_off.begin(), adj_off.end() - 1);
    for (std::size_t c = 0; c < ci.size(); ++c) {
      const auto cc = static_cast<std::uint32_t>(c);
      adj[fill[ci[c]]++] = (cc << 1) | 1u;
      adj[fill[cj[c]]++] = cc << 1;
    }
  }
}

// Wall candidates, sorted by (disk, wall); all walls against all disks (walls are few). A
// contact kept keeps its state; one that left retires its dissipation.
void Simulation::State::update_wall_contacts() {
  std::vector<std::uint32_t> nwd, nww;
  std::vector<double> nwov, nwfs, nwfric;
  std::vector<ContactForce> nwforce;
  std::size_t old_w = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    for (std::uint32_t wi = 0; wi < model.walls.size(); ++wi) {
      const Vec2 q = wall_closest(wi, ds[k].x, ds[k].y);
      const double gap = std::hypot(ds[k].x - q.x, ds[k].y - q.y) - ds[k].r;
      while (old_w < wdisk.size() && pair_key(wdisk[old_w], wwall[old_w]) < pair_key(k, wi)) {
        retired_friction += wfric[old_w];
        ++old_w;
      }
      const bool had = old_w < wdisk.size() && wdisk[old_w] == k && wwall[old_w] == wi;
      if (gap < skin) {
        nwd.push_back(k), nww.push_back(wi);
        if (had) {
          nwov.push_back(wov[old_w]), nwfs.push_back(wfs[old_w]), nwfric.push_back(wfric[old_w]);
          nwforce.push_back(wforce[old_w]);
        } else {
          nwov.push_back(-gap), nwfs.push_back(0.0), nwfric.push_back(0.0);
          nwforce.push_back({0.0, 0.0, 0.0});
        }
      } else if (had) {
        retired_friction += wfric[old_w];
      }
      if (had) ++old_w;
    }
  }
  for (; old_w < wdisk.size(); ++old_w) retired_friction += wfric[old_w];
  wdisk.swap(nwd), wwall.swap(nww), wov.swap(nwov), wfs.swap(nwfs), wfric.swap(nwfric);
  wforce.swap(nwforce);
  wall_off.assign(n + 1, 0);
  for (std::uint32_t k : wdisk) ++wall_off[k + 1];
  for (std::size_t k = 0; k < n; ++k) wall_off[k + 1] += wall_off[k];
}

// ---------------------------------------------------------------------------------------------
// Forces

void Simulation::State::index_contacts() {
  const std::size_t nc = ci.size();
  row_off.assign(n + 1, 0);
  in_off.assign(n + 1, 0);
  for (std::size_t c = 0; c < nc; ++c) ++row_off[ci[c] + 1], ++in_off[cj[c] + 1];
  for (std::size_t k = 0; k < n; ++k) row_off[k + 1] += row_off[k], in_off[k + 1] += in_off[k];
  in_adj.resize(nc);
  std::vector<std::uint32_t> fill(in_off.begin(), in_off.end() - 1);
  for (std::size_t c = 0; c < nc; ++c) in_adj[fill[cj[c]]++] = static_cast<std::uint32_t>(c);
  // The bound starts from the exact distance (zero right after a build). Rounding: each step moves
  // a coordinate by fl(x + fl(dt v)), off the exact sum by at most an ulp of coordinates of size
  // <= xmax (they stay within half the skin of where they were); move_ulp allows two of those.
  double xmax = 0.0, d2 = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    xmax = std::max({xmax, std::abs(ds[k].x), std::abs(ds[k].y)});
    const double ex = ds[k].x - xb[k], ey = ds[k].y - yb[k];
    d2 = std::max(d2, ex * ex + ey * ey);
  }
  move_ulp = 2.0 * (xmax + skin) * std::numeric_limits<double>::epsilon();
  move_bound = std::sqrt(d2);
  indexed_build = builds;
  indexed_list = ci.data();
}

namespace {

// The contact arrays of State the contact loop's fast path reads and writes (see contact_forces).
struct ContactSpan {
  const std::uint32_t *i, *j;
  const DiskState* disk;
  const std::uint8_t *type, *flags;
  double *overlap, *fs;
  const double *n_strength, *s_strength;
  ContactForce* force;
  const LawParams* params;
  double h;  // s, time step
};

constexpr std::uint32_t each_byte(unsigned bits) {
  return static_cast<std::uint32_t>(bits) * 0x01010101u;
}

// The fast path: contacts evaluated several at a time, one per SIMD lane, when all of them are
// bonded with a current stored overlap (not stale) and all bonds hold this step. Then
// Laws::evaluate returns the trial forces Fn = Kn overlap, Fs = Fs_old - Ks dus with nothing cut,
// dissipated or released, and the flags stay as they are. The lanes do the operations of
// contact_forces' `one` and of that branch in the same order (no FMA: nothing is contracted), so
// they give its bits. Any other group goes through `slow` (= `one`) contact by contact, having had
// nothing written. [begin, end) holds whole groups.
static_assert(std::is_same_v<Laws, laws::PfcContactBondModel>,
              "the fast path spells out the intact-bond branch of PfcContactBondModel");
static_assert(sizeof(ContactForce) == 3 * sizeof(double));
static_assert(offsetof(DiskState, y) == offsetof(DiskState, x) + 8 &&
                  offsetof(DiskState, vx) == offsetof(DiskState, x) + 16 &&
                  offsetof(DiskState, vy) == offsetof(DiskState, x) + 24 &&
                  offsetof(DiskState, r) == offsetof(DiskState, w) + 8,
              "the lanes load (x, y, vx, vy) and (w, r) as runs");

#if defined(__SSE2__)
// SIMD lanes as numbers, so that the fast path's arithmetic is written once (fast_contact) for
// both widths. Each operation is the one instruction of its name, lane by lane (no FMA: nothing
// is contracted); negation and |x| flip or clear the sign bit, as the scalar - and std::abs do.
// The AVX ones are target("avx") functions: fast_contact is always inlined, so that inside the
// AVX loop they inline too.
struct Lanes2 {
  __m128d v;
  static Lanes2 all(double x) { return {_mm_set1_pd(x)}; }
};
inline Lanes2 operator+(const Lanes2& a, const Lanes2& b) {
  return {_mm_add_pd(a.v, b.v)};
}
inline Lanes2 operator-(const Lanes2& a, const Lanes2& b) {
  return {_mm_sub_pd(a.v, b.v)};
}
inline Lanes2 operator*(const Lanes2& a, const Lanes2& b) {
  return {_mm_mul_pd(a.v, b.v)};
}
inline Lanes2 operator/(const Lanes2& a, const Lanes2& b) {
  return {_mm_div_pd(a.v, b.v)};
}
inline Lanes2 operator-(const Lanes2& a) {
  return {_mm_xor_pd(a.v, _mm_set1_pd(-0.0))};
}
inline Lanes2 lane_abs(const Lanes2& a) {
  return {_mm_andnot_pd(_mm_set1_pd(-0.0), a.v)};
}
inline Lanes2 lane_sqrt(const Lanes2& a) {
  return {_mm_sqrt_pd(a.v)};
}
// Whether a >= b or c >= d in some lane.
inline bool any_at_least(const Lanes2& a, const Lanes2& b, const Lanes2& c, const Lanes2& d) {
  return _mm_movemask_pd(_mm_or_pd(_mm_cmpge_pd(a.v, b.v), _mm_cmpge_pd(c.v, d.v))) != 0;
}

struct Lanes4 {
  __m256d v;
  __attribute__((target("avx"))) static Lanes4 all(double x) { return {_mm256_set1_pd(x)}; }
};
__attribute__((target("avx"))) inline Lanes4 operator+(const Lanes4& a, const Lanes4& b) {
  return {_mm256_add_pd(a.v, b.v)};
}
__attribute__((target("avx"))) inline Lanes4 operator-(const Lanes4& a, const Lanes4& b) {
  return {_mm256_sub_pd(a.v, b.v)};
}
__attribute__((target("avx"))) inline Lanes4 operator*(const Lanes4& a, const Lanes4& b) {
  return {_mm256_mul_pd(a.v, b.v)};
}
__attribute__((target("avx"))) inline Lanes4 operator/(const Lanes4& a, const Lanes4& b) {
  return {_mm256_div_pd(a.v, b.v)};
}
__attribute__((target("avx"))) inline Lanes4 operator-(const Lanes4& a) {
  return {_mm256_xor_pd(a.v, _mm256_set1_pd(-0.0))};
}
__attribute__((target("avx"))) inline Lanes4 lane_abs(const Lanes4& a) {
  return {_mm256_andnot_pd(_mm256_set1_pd(-0.0), a.v)};
}
__attribute__((target("avx"))) inline Lanes4 lane_sqrt(const Lanes4& a) {
  return {_mm256_sqrt_pd(a.v)};
}
__attribute__((target("avx"))) inline bool any_at_least(const Lanes4& a, const Lanes4& b,
                                                        const Lanes4& c, const Lanes4& d) {
  return _mm256_movemask_pd(_mm256_or_pd(_mm256_cmp_pd(a.v, b.v, _CMP_GE_OQ),
                                         _mm256_cmp_pd(c.v, d.v, _CMP_GE_OQ))) != 0;
}

// The law's stiffnesses of a contact type (N/m), as the lanes load them.
inline double kn_of(const LawParams& p) {
  return Laws::NormalLaw::stiffness(p.normal);
}
inline double ks_of(const LawParams& p) {
  return Laws::ShearLaw::stiffness(p.shear);
}

// One fast-path step for a group of contacts, one per lane: what a loop gathered for them, and
// what fast_contact computes from it.
template <class V>
struct LaneInput {
  V dx, dy;                  // m, x_j - x_i
  V ddx, ddy;                // m, h (v_j - v_i)
  V wa, ra;                  // rad/s and m: spin and radius of disk i
  V wb, rb;                  // of disk j
  V overlap;                 // m, the stored overlap of the previous step
  V fs;                      // N, the stored shear force
  V kn, ks;                  // N/m, the contact type's stiffnesses
  V n_strength, s_strength;  // N, the bond's
};
template <class V>
struct LaneResult {
  V overlap, fs, fx, fy;  // m, N, N, N: to store when no bond broke
  bool broken;            // some lane's bond breaks this step: the group goes through `slow`
};

// The kinematics of contact_forces' `one` for a bonded contact with a current stored overlap, and
// the intact-bond branch of Laws::evaluate, lane by lane and in their order.
template <class V>
__attribute__((always_inline)) inline void fast_contact(const LaneInput<V>& in, const V& h,
                                                        LaneResult<V>& out) {
  const V reach = in.ra + in.rb;
  const V d = lane_sqrt(in.dx * in.dx + in.dy * in.dy);
  const V cross = in.dx * in.ddy - in.dy * in.ddx;
  const V d_old = reach - in.overlap;
  const V q = V::all(1.0) / (d * d_old);
  const V inv = d_old * q, inv_old = d * q;
  const V nx = in.dx * inv, ny = in.dy * inv;
  const V tx = -ny, ty = nx;
  const V dus = V::all(0.5) * cross * (inv + inv_old) - h * (in.wa * in.ra + in.wb * in.rb);
  out.overlap = reach - d;
  const V fn = in.kn * out.overlap;  // LinearNormal
  out.fs = in.fs - in.ks * dus;      // CoulombShear::trial
  // ContactBond::evaluate: broken when -Fn >= n_strength or |Fs| >= s_strength.
  out.broken = any_at_least(-fn, in.n_strength, lane_abs(out.fs), in.s_strength);
  out.fx = fn * nx + out.fs * tx;
  out.fy = fn * ny + out.fs * ty;
}

// Two contacts per step of the loop (SSE2, the x86-64 baseline).
template <class Slow>
void fast_contacts_sse2(const ContactSpan& s, std::ptrdiff_t begin, std::ptrdiff_t end,
                        const Slow& slow) {
  const Lanes2 h = Lanes2::all(s.h);
  for (std::ptrdiff_t c = begin; c < end; c += 2) {
    std::uint16_t f2;
    std::memcpy(&f2, s.flags + c, sizeof f2);
    if ((f2 & (each_byte(bonded_bit | stale_bit) & 0xffffu)) == (each_byte(bonded_bit) & 0xffffu)) {
      const DiskState& a0 = s.disk[s.i[c]];
      const DiskState& b0 = s.disk[s.j[c]];
      const DiskState& a1 = s.disk[s.i[c + 1]];
      const DiskState& b1 = s.disk[s.j[c + 1]];
      // Subtract per disk pair, then transpose to one contact per lane.
      const __m128d d0 = _mm_sub_pd(_mm_load_pd(&b0.x), _mm_load_pd(&a0.x));
      const __m128d d1 = _mm_sub_pd(_mm_load_pd(&b1.x), _mm_load_pd(&a1.x));
      const __m128d v0 = _mm_mul_pd(h.v, _mm_sub_pd(_mm_load_pd(&b0.vx), _mm_load_pd(&a0.vx)));
      const __m128d v1 = _mm_mul_pd(h.v, _mm_sub_pd(_mm_load_pd(&b1.vx), _mm_load_pd(&a1.vx)));
      const __m128d wra0 = _mm_load_pd(&a0.w), wra1 = _mm_load_pd(&a1.w);
      const __m128d wrb0 = _mm_load_pd(&b0.w), wrb1 = _mm_load_pd(&b1.w);
      const LawParams& p0 = s.params[s.type[c]];
      const LawParams& p1 = s.params[s.type[c + 1]];
      const LaneInput<Lanes2> in{
          {_mm_unpacklo_pd(d0, d1)},          {_mm_unpackhi_pd(d0, d1)},
          {_mm_unpacklo_pd(v0, v1)},          {_mm_unpackhi_pd(v0, v1)},
          {_mm_unpacklo_pd(wra0, wra1)},      {_mm_unpackhi_pd(wra0, wra1)},
          {_mm_unpacklo_pd(wrb0, wrb1)},      {_mm_unpackhi_pd(wrb0, wrb1)},
          {_mm_loadu_pd(s.overlap + c)},      {_mm_loadu_pd(s.fs + c)},
          {_mm_set_pd(kn_of(p1), kn_of(p0))}, {_mm_set_pd(ks_of(p1), ks_of(p0))},
          {_mm_loadu_pd(s.n_strength + c)},   {_mm_loadu_pd(s.s_strength + c)}};
      LaneResult<Lanes2> r;
      fast_contact(in, h, r);
      if (!r.broken) [[likely]] {
        _mm_storeu_pd(s.overlap + c, r.overlap.v);
        _mm_storeu_pd(s.fs + c, r.fs.v);
        double* out = &s.force[c].fx;  // (fx, fy, fs) of c, then of c + 1
        _mm_storeu_pd(out, _mm_unpacklo_pd(r.fx.v, r.fy.v));
        _mm_storeu_pd(out + 2, _mm_move_sd(r.fx.v, r.fs.v));
        _mm_storeu_pd(out + 4, _mm_unpackhi_pd(r.fy.v, r.fs.v));
        continue;
      }
    }
    slow(c);
    slow(c + 1);
  }
}

// (w, r) of contacts k and k + 2 in one register.
__attribute__((target("avx"))) inline __m256d spin_radius(const DiskState* k, const DiskState* k2) {
  return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_load_pd(&k->w)), _mm_load_pd(&k2->w), 1);
}

// Four contacts per step (AVX, chosen at run time). The same operations as the SSE2 version
// (fast_contact); only the loads, the transposes and the stores differ.
template <class Slow>
__attribute__((target("avx"))) void fast_contacts_avx(const ContactSpan& s, std::ptrdiff_t begin,
                                                      std::ptrdiff_t end, const Slow& slow) {
  const Lanes4 h = Lanes4::all(s.h);
  for (std::ptrdiff_t c = begin; c < end; c += 4) {
    std::uint32_t f4;
    std::memcpy(&f4, s.flags + c, sizeof f4);
    if ((f4 & each_byte(bonded_bit | stale_bit)) == each_byte(bonded_bit)) {
      const DiskState* a[4] = {&s.disk[s.i[c]], &s.disk[s.i[c + 1]], &s.disk[s.i[c + 2]],
                               &s.disk[s.i[c + 3]]};
      const DiskState* b[4] = {&s.disk[s.j[c]], &s.disk[s.j[c + 1]], &s.disk[s.j[c + 2]],
                               &s.disk[s.j[c + 3]]};
      // (dx, dy, dvx, dvy) per contact, transposed to one contact per lane.
      const __m256d e0 = _mm256_sub_pd(_mm256_load_pd(&b[0]->x), _mm256_load_pd(&a[0]->x));
      const __m256d e1 = _mm256_sub_pd(_mm256_load_pd(&b[1]->x), _mm256_load_pd(&a[1]->x));
      const __m256d e2 = _mm256_sub_pd(_mm256_load_pd(&b[2]->x), _mm256_load_pd(&a[2]->x));
      const __m256d e3 = _mm256_sub_pd(_mm256_load_pd(&b[3]->x), _mm256_load_pd(&a[3]->x));
      const __m256d t0 = _mm256_unpacklo_pd(e0, e1), t1 = _mm256_unpackhi_pd(e0, e1);
      const __m256d t2 = _mm256_unpacklo_pd(e2, e3), t3 = _mm256_unpackhi_pd(e2, e3);
      // (w, r) of contacts 0 and 2 in one register, 1 and 3 in another: unpack gives lane order.
      const __m256d wa02 = spin_radius(a[0], a[2]), wa13 = spin_radius(a[1], a[3]);
      const __m256d wb02 = spin_radius(b[0], b[2]), wb13 = spin_radius(b[1], b[3]);
      std::uint32_t t4;
      std::memcpy(&t4, s.type + c, sizeof t4);
      __m256d kn, ks;
      if (t4 == each_byte(s.type[c])) {  // one contact type in the group (the usual case)
        kn = _mm256_set1_pd(kn_of(s.params[s.type[c]]));
        ks = _mm256_set1_pd(ks_of(s.params[s.type[c]]));
      } else {
        const LawParams* p[4] = {&s.params[s.type[c]], &s.params[s.type[c + 1]],
                                 &s.params[s.type[c + 2]], &s.params[s.type[c + 3]]};
        kn = _mm256_set_pd(kn_of(*p[3]), kn_of(*p[2]), kn_of(*p[1]), kn_of(*p[0]));
        ks = _mm256_set_pd(ks_of(*p[3]), ks_of(*p[2]), ks_of(*p[1]), ks_of(*p[0]));
      }
      const LaneInput<Lanes4> in{{_mm256_permute2f128_pd(t0, t2, 0x20)},
                                 {_mm256_permute2f128_pd(t1, t3, 0x20)},
                                 {_mm256_mul_pd(h.v, _mm256_permute2f128_pd(t0, t2, 0x31))},
                                 {_mm256_mul_pd(h.v, _mm256_permute2f128_pd(t1, t3, 0x31))},
                                 {_mm256_unpacklo_pd(wa02, wa13)},
                                 {_mm256_unpackhi_pd(wa02, wa13)},
                                 {_mm256_unpacklo_pd(wb02, wb13)},
                                 {_mm256_unpackhi_pd(wb02, wb13)},
                                 {_mm256_loadu_pd(s.overlap + c)},
                                 {_mm256_loadu_pd(s.fs + c)},
                                 {kn},
                                 {ks},
                                 {_mm256_loadu_pd(s.n_strength + c)},
                                 {_mm256_loadu_pd(s.s_strength + c)}};
      LaneResult<Lanes4> r;
      fast_contact(in, h, r);
      if (!r.broken) [[likely]] {
        _mm256_storeu_pd(s.overlap + c, r.overlap.v);
        _mm256_storeu_pd(s.fs + c, r.fs.v);
        double* out = &s.force[c].fx;  // (fx, fy, fs) of c, c + 1, c + 2, c + 3
        const __m128d fx01 = _mm256_castpd256_pd128(r.fx.v),
                      fx23 = _mm256_extractf128_pd(r.fx.v, 1);
        const __m128d fy01 = _mm256_castpd256_pd128(r.fy.v),
                      fy23 = _mm256_extractf128_pd(r.fy.v, 1);
        const __m128d fs01 = _mm256_castpd256_pd128(r.fs.v),
                      fs23 = _mm256_extractf128_pd(r.fs.v, 1);
        _mm_storeu_pd(out, _mm_unpacklo_pd(fx01, fy01));
        _mm_storeu_pd(out + 2, _mm_move_sd(fx01, fs01));
        _mm_storeu_pd(out + 4, _mm_unpackhi_pd(fy01, fs01));
        _mm_storeu_pd(out + 6, _mm_unpacklo_pd(fx23, fy23));
        _mm_storeu_pd(out + 8, _mm_move_sd(fx23, fs23));
        _mm_storeu_pd(out + 10, _mm_unpackhi_pd(fy23, fs23));
        continue;
      }
    }
    slow(c);
    slow(c + 1);
    slow(c + 2);
    slow(c + 3);
  }
}
#endif

}  // namespace

void Simulation::State::contact_forces() {
  const auto count = static_cast<std::ptrdiff_t>(ci.size());
  const double h = dt;
  const std::uint32_t* pi = ci.data();
  const std::uint32_t* pj = cj.data();
  const DiskState* pd = ds.data();
  const std::uint8_t* ptype = ctype.data();
  std::uint8_t* pflags = cflags.data();
  double *pov = cov.data(), *pfs = cfs.data(), *pfric = cfric.data(), *prel = crel.data();
  const double *pnb = cnb.data(), *psb = csb.data();
  ContactForce* pf = cforce.data();
  const LawParams* table = params.data();
  // Any contact, through the contact law (the general path).
  const auto one = [=](std::ptrdiff_t c) {
    const std::uint32_t i = pi[c], j = pj[c];
    const DiskState& a = pd[i];
    const DiskState& b = pd[j];
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double ri = a.r, rj = b.r;
    const double reach = ri + rj;
    const double d2 = dx * dx + dy * dy;
    const std::uint8_t flags = pflags[c];
    const bool bonded = (flags & bonded_bit) != 0;
    // Open, unbonded and unloaded: its force is already zero and stays so.
    if (!bonded && d2 >= reach * reach && pov[c] <= 0.0 && pfs[c] == 0.0) {
      if (!(flags & stale_bit)) pflags[c] = static_cast<std::uint8_t>(flags | stale_bit);
      return;
    }
    const double d = std::sqrt(d2);
    // Tangential displacement of j's contact point relative to i's over the step from x(n-1) to
    // x(n) = x(n-1) + dt v(n-1/2). Its translational part is projected on the mean of the old and
    // new tangents: with the cross product C = dx*ddy - dy*ddx (the same for both ends of the step)
    // t_old.dd = C/d_old and t_new.dd = C/d. Using the mean makes the shear spring's energy change
    // match the trapezoid work of the rotating force to third order (docs/dem.md "Energy").
    // d_old is the distance at x(n-1): the stored overlap gives it (reach - overlap(n-1)) unless
    // the stored overlap is stale; then x(n-1) = x(n) - dt v(n-1/2) gives it. One division serves
    // both reciprocals: 1/d = d_old q and 1/d_old = d q with q = 1/(d d_old).
    const double ddx = h * (b.vx - a.vx), ddy = h * (b.vy - a.vy);
    const double cross = dx * ddy - dy * ddx;
    double d_old;
    if (flags & stale_bit) [[unlikely]] {
      const double ox = dx - ddx, oy = dy - ddy;
      d_old = std::sqrt(ox * ox + oy * oy);
    } else {
      d_old = reach - pov[c];
    }
    const double q = 1.0 / (d * d_old);
    const double inv = d_old * q, inv_old = d * q;
    const double nx = dx * inv, ny = dy * inv;
    const double tx = -ny, ty = nx;
    const double dus = 0.5 * cross * (inv + inv_old) - h * (a.w * ri + b.w * rj);
    const laws::Kinematics k{reach - d, pov[c], d_old - d, dus};
    const auto res = Laws::evaluate(table[ptype[c]], BondState{pnb[c], psb[c]}, bonded, pfs[c], k);
    pov[c] = k.overlap;
    pfs[c] = res.fs;
    pf[c] = {res.fn * nx + res.fs * tx, res.fn * ny + res.fs * ty, res.fs};
    if (flags & stale_bit) [[unlikely]]
      pflags[c] = static_cast<std::uint8_t>(flags & ~stale_bit);
    if (res.broken != BondOutcome::intact) {
      pflags[c] =
          static_cast<std::uint8_t>((flags & ~(bonded_bit | stale_bit)) |
                                    (static_cast<std::uint8_t>(res.broken) << outcome_shift));
      prel[c] += res.released;
    }
    if (res.dissipated != 0.0) pfric[c] += res.dissipated;
  };
#if defined(__SSE2__)
  // Blocks of contacts through the fast path (fast_contacts_*), whose lanes hand anything but an
  // intact bond that holds to `one`; options.simd capped by the CPU (the choice cannot change the
  // bits: test_determinism.cpp).
  const ContactSpan span{pi, pj, pd, ptype, pflags, pov, pfs, pnb, psb, pf, table, h};
  constexpr std::ptrdiff_t block = 256;  // contacts per call; a multiple of 4
  const std::ptrdiff_t blocks = count / block, whole = blocks * block;
#pragma omp for schedule(static) nowait
  for (std::ptrdiff_t q = 0; q < blocks; ++q) {
    const std::ptrdiff_t b = q * block, e = b + block;
    switch (simd) {
      case Simd::avx:
        fast_contacts_avx(span, b, e, one);
        break;
      case Simd::sse2:
        fast_contacts_sse2(span, b, e, one);
        break;
      default:
        for (std::ptrdiff_t c = b; c < e; ++c) one(c);
    }
  }
  // The rest (fewer than a block); the single's barrier is the one the disk loop needs.
#pragma omp single
  {
    const std::ptrdiff_t even = simd == Simd::none ? whole : whole + (count - whole) / 2 * 2;
    fast_contacts_sse2(span, whole, even, one);
    for (std::ptrdiff_t c = even; c < count; ++c) one(c);
  }
#else
#pragma omp for schedule(static)
  for (std::ptrdiff_t c = 0; c < count; ++c) one(c);
#endif
}

void Simulation::State::wall_contact_forces() {
  for (auto& f : wall_force) f = {};
  for (std::size_t c = 0; c < wdisk.size(); ++c) {
    const std::uint32_t k = wdisk[c], wi = wwall[c];
    const Vec2 q = wall_closest(wi, ds[k].x, ds[k].y);
    const double dx = ds[k].x - q.x, dy = ds[k].y - q.y;
    const double d = std::sqrt(dx * dx + dy * dy);
    const double ov = ds[k].r - d;
    if (ov <= 0.0 && wov[c] <= 0.0 && wfs[c] == 0.0) {
      wov[c] = ov;
      continue;
    }
    const double nx = dx / d, ny = dy / d, tx = -ny, ty = nx;
    const double vs =
        (ds[k].vx - wall_vel[wi].x) * tx + (ds[k].vy - wall_vel[wi].y) * ty - ds[k].w * ds[k].r;
    const laws::Kinematics kin{ov, wov[c], ov - wov[c], vs * dt};
    const auto res =
        Laws::evaluate(wall_params[wi][phase[k]], BondState{0.0, 0.0}, false, wfs[c], kin);
    wov[c] = ov;
    wfs[c] = res.fs;
    wforce[c] = {res.fn * nx + res.fs * tx, res.fn * ny + res.fs * ty, res.fs};
    wfric[c] += res.dissipated;
    wall_force[wi].x -= wforce[c].fx;  // force on the wall = minus the force on the disk
    wall_force[wi].y -= wforce[c].fy;
  }
}

// Sums the forces per disk, applies local damping and moves the disks. Returns (through
// max_shared) the largest squared speed of the step, from which advance() bounds the displacement
// since the last neighbour build.
template <bool Damped, bool Measure>
void Simulation::State::integrate(double& max_shared) {
  const double h = dt, alpha = opt.damping;
  double max_v2 = 0.0;
  const auto count = static_cast<std::ptrdiff_t>(n);
  const bool walls = !wdisk.empty();
  const std::uint32_t *prow = row_off.data(), *pin_off = in_off.data(), *pin = in_adj.data();
  const ContactForce* pf = cforce.data();
  // This thread's block of disks, as schedule(static) would give it, so that each disk's list
  // ends where the next one's begins (one offset load per list instead of two). No barrier is
  // needed at the end: the parallel region's own follows.
  const std::ptrdiff_t nt = omp_get_num_threads(), t = omp_get_thread_num();
  const std::ptrdiff_t lo = count / nt * t + std::min(t, count % nt);
  const std::ptrdiff_t hi = lo + count / nt + (t < count % nt ? 1 : 0);
  std::uint32_t in_e = pin_off[lo];
  std::uint32_t out_c = prow[lo];
  for (std::ptrdiff_t kk = lo; kk < hi; ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    // Contacts where k is j (force +f on k) come first in contact order, then those where k is i
    // (force -f), a contiguous run; the torque takes +Fs from both ends.
    double fx = 0.0, fy = 0.0, fs = 0.0;
    for (const std::uint32_t in_end = pin_off[k + 1]; in_e != in_end; ++in_e) {
      const ContactForce& f = pf[pin[in_e]];
      fx += f.fx;
      fy += f.fy;
      fs += f.fs;
    }
    for (const std::uint32_t out_end = prow[k + 1]; out_c != out_end; ++out_c) {
      fx -= pf[out_c].fx;
      fy -= pf[out_c].fy;
      fs += pf[out_c].fs;
    }
    if (walls) {
      for (std::uint32_t e = wall_off[k]; e < wall_off[k + 1]; ++e) {
        fx += wforce[e].fx;
        fy += wforce[e].fy;
        fs += wforce[e].fs;
      }
    }
    const double tq = -ds[k].r * fs;
    double vx, vy;
    if (fixity[k] == static_cast<std::uint8_t>(Fixity::free)) {
      double dfx = 0.0, dfy = 0.0, dtq = 0.0;
      if constexpr (Damped) {
#if defined(__SSE2__)
        damping_forces(alpha, fx, fy, tq, &ds[k].vx, ds[k].w, dfx, dfy, dtq);
#else
        dfx = -alpha * std::abs(fx) * sign_of(ds[k].vx);
        dfy = -alpha * std::abs(fy) * sign_of(ds[k].vy);
        dtq = -alpha * std::abs(tq) * sign_of(ds[k].w);
#endif
      }
      const double vxn = ds[k].vx + h * (fx + dfx) * ds[k].inv_m;
      const double vyn = ds[k].vy + h * (fy + dfy) * ds[k].inv_m;
      const double wn = ds[k].w + h * (tq + dtq) * ds[k].inv_i;
      if constexpr (Damped)
        damp_acc[k] -=
            0.5 * h * (dfx * (ds[k].vx + vxn) + dfy * (ds[k].vy + vyn) + dtq * (ds[k].w + wn));
      if constexpr (Measure) {
        meas_ke[k] =
            0.5 * m[k] * (ds[k].vx * vxn + ds[k].vy * vyn) + 0.5 * inertia[k] * ds[k].w * wn;
        meas_kh[k] = 0.5 * m[k] * (vxn * vxn + vyn * vyn) + 0.5 * inertia[k] * wn * wn;
        meas_dc[k] = 0.5 * h * (dfx * vxn + dfy * vyn + dtq * wn);
      }
      ds[k].vx = vxn, ds[k].vy = vyn, ds[k].w = wn;
      theta[k] += h * wn;
      vx = vxn, vy = vyn;
    } else {
      pfx[k] = fx, pfy[k] = fy;
      vx = ds[k].vx, vy = ds[k].vy;
    }
    ds[k].x += h * vx, ds[k].y += h * vy;
    max_v2 = std::max(max_v2, vx * vx + vy * vy);
  }
  // max is exact and order-free, so merging the threads' maxima keeps the result deterministic.
#pragma omp critical(mixlab_dem_max_speed)
  max_shared = std::max(max_shared, max_v2);
}

// One parallel region per step: the contact loop, its implicit barrier, then the disk loop, so a
// step costs one fork-join and one barrier (each a wait for the slowest thread).
template <bool Damped, bool Measure>
double Simulation::State::forces_and_motion() {
  double max_v2 = 0.0;
#pragma omp parallel num_threads(threads) if (parallel)
  {
    contact_forces();
    integrate<Damped, Measure>(max_v2);
  }
  return max_v2;
}

double Simulation::State::elastic_energy() const {
  double e = 0.0;
  for (std::size_t c = 0; c < ci.size(); ++c) {
    const LawParams& p = params[ctype[c]];
    const double fn = Laws::stored_normal(p, cov[c], (cflags[c] & bonded_bit) != 0);
    e += Laws::spring_energy(p, fn, cfs[c]);
  }
  for (std::size_t c = 0; c < wdisk.size(); ++c) {
    const LawParams& p = wall_params[wwall[c]][phase[wdisk[c]]];
    const double fn = Laws::stored_normal(p, wov[c], false);
    e += Laws::spring_energy(p, fn, wfs[c]);
  }
  return e;
}

void Simulation::State::finish_step(bool measure) {
  // Boundary work of prescribed disks: the force they exert on the system is -F (F = contact
  // force on them); midpoint rule over x(n+1) - x(n-1) = 2 v dt for a constant velocity.
  double corr = 0.0;
  for (std::uint32_t k : prescribed) {
    const double work = -(pfx[k] * ds[k].vx + pfy[k] * ds[k].vy) * dt;
    boundary_acc += work;
    corr += 0.5 * work;
  }
  for (std::size_t wi = 0; wi < model.walls.size(); ++wi) {
    const Wall& wall = model.walls[wi];
    if (wall.servo.enabled) {
      const Servo& s = wall.servo;
      const double compress =
          -(wall_force[wi].x * s.direction.x + wall_force[wi].y * s.direction.y);
      const double speed =
          std::clamp(s.gain * (s.target_force - compress), -s.max_speed, s.max_speed);
      wall_vel[wi] = {speed * s.direction.x, speed * s.direction.y};
    }
    const Vec2 move{wall_vel[wi].x * dt, wall_vel[wi].y * dt};
    // Force on the disks is -wall_force; trapezoid-consistent midpoint rule as for disks.
    const double fxd = -wall_force[wi].x, fyd = -wall_force[wi].y;
    boundary_acc +=
        0.5 * (fxd * (wall_prev_move[wi].x + move.x) + fyd * (wall_prev_move[wi].y + move.y));
    corr += 0.5 * (fxd * move.x + fyd * move.y);
    wall_disp[wi].x += move.x, wall_disp[wi].y += move.y;
    wall_prev_move[wi] = move;
  }
  ++steps;
  if (measure) {
    double ke = 0.0, dc = 0.0, damp = 0.0, fric = retired_friction, brk = retired_breakage;
    for (std::size_t k = 0; k < n; ++k) {
      if (fixity[k] != static_cast<std::uint8_t>(Fixity::free)) continue;
      ke += meas_ke[k];
      dc += meas_dc[k];
      damp += damp_acc[k];
    }
    for (std::size_t c = 0; c < ci.size(); ++c) fric += cfric[c], brk += crel[c];
    for (double f : wfric) fric += f;
    last.kinetic = ke;
    last.elastic = elastic_energy();
    last.boundary_work = boundary_acc - corr;
    last.damping = damp + dc;
    last.friction = fric;
    last.breakage = brk;
    last.initial = initial_energy;
    last_measured = steps;
    check_stability();
  }
}

void Simulation::State::check_stability() const {
  double kh = 0.0;
  bool finite = true;
  for (std::size_t k = 0; k < n; ++k) {
    if (fixity[k] != static_cast<std::uint8_t>(Fixity::free)) continue;
    kh += meas_kh[k];
    finite = finite && std::isfinite(ds[k].x) && std::isfinite(ds[k].y) &&
             std::isfinite(ds[k].vx) && std::isfinite(ds[k].vy) && std::isfinite(ds[k].w);
  }
  if (!finite || !std::isfinite(kh))
    throw DemInstabilityError(detail::format(
        "Simulation: non-finite disk state at step {} (time step {} s; unstable?)", steps, dt));
  // Kinetic energy cannot exceed what the boundaries and the initial state supplied; an unstable
  // integration grows it exponentially past that bound.
  // The floor is the round-off scale: 1e-12 of the energy of an overlap of one radius at the
  // stiffest contact, so a model at rest with round-off forces is not flagged.
  const double supplied = std::max(last.boundary_work + initial_energy, 0.0);
  if (kh > 2.0 * supplied + energy_floor)
    throw DemInstabilityError(detail::format(
        "Simulation: energy growth at step {}: kinetic energy {} J exceeds twice the {} J supplied "
        "(time step {} s too large?)",
        steps, kh, supplied, dt));
}

// ---------------------------------------------------------------------------------------------
// Public interface

Simulation::Simulation(Model model, const SimulationOptions& options)
    : state_(std::make_unique<State>()) {
  state_->model = std::move(model);
  state_->opt = options;
  state_->setup();
}
Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::step(std::size_t count, bool measure_last) {
  state_->advance(count, measure_last);
}

void Simulation::State::advance(std::size_t count, bool measure_last) {
  State& s = *this;
  const bool damped = s.opt.damping > 0.0;
  for (std::size_t q = 0; q < count; ++q) {
    if (s.rebuild_due) s.build_neighbours();
    if (s.indexed_build != s.builds || s.indexed_list != s.ci.data() ||
        s.in_adj.size() != s.ci.size())
      s.index_contacts();
    s.wall_contact_forces();  // serial; reads positions only, so it can go before the contacts
    const bool measure = (measure_last && q + 1 == count) || (s.steps + 1) % s.opt.check_every == 0;
    double v2;
    if (damped)
      v2 = measure ? s.forces_and_motion<true, true>() : s.forces_and_motion<true, false>();
    else
      v2 = measure ? s.forces_and_motion<false, true>() : s.forces_and_motion<false, false>();
    s.finish_step(measure);
    double wall_move = 0.0;
    for (std::size_t wi = 0; wi < s.wall_disp.size(); ++wi)
      wall_move = std::max(wall_move, std::hypot(s.wall_disp[wi].x - s.wall_disp_build[wi].x,
                                                 s.wall_disp[wi].y - s.wall_disp_build[wi].y));
    const double half = 0.5 * s.skin;
    // No disk moved more than dt * (max speed) this step (x += dt v with that v), so while the
    // summed bound stays below half the skin the exact test below cannot fire; once it does not,
    // the exact test decides (the same one as on every step before) and restarts the bound.
    // sqrt(v2) is within an ulp of the true speed: the factor 1 + 1e-12 covers it.
    s.move_bound += s.dt * std::sqrt(v2) * (1.0 + 1e-12) + s.move_ulp;
    if (!(s.move_bound < half * (1.0 - 1e-12))) {
      double d2 = 0.0;
      for (std::size_t k = 0; k < s.n; ++k) {
        const double ex = s.ds[k].x - s.xb[k], ey = s.ds[k].y - s.yb[k];
        d2 = std::max(d2, ex * ex + ey * ey);
      }
      if (!(d2 < half * half)) s.rebuild_due = true;
      s.move_bound = std::sqrt(d2);
    }
    if (wall_move >= half) s.rebuild_due = true;
  }
}

namespace {

// RunOptions::resume: the loop variables of Simulation::run from a saved RunProgress.
void resume_run(const RunProgress& p, RunSummary& summary, std::vector<bool>& fired,
                std::size_t& done) {
  if (p.peak_load.size() != summary.peak_load.size() || p.fired.size() != fired.size())
    throw DemInputError(detail::format(
        "Simulation::run: options.resume has {} peak loads and {} fired flags, but the run has "
        "{} triggers",
        p.peak_load.size(), p.fired.size(), fired.size()));
  summary.peak_load = p.peak_load;
  for (std::size_t t = 0; t < fired.size(); ++t) fired[t] = p.fired[t] != 0;
  done = p.done;
}

RunProgress progress_of(const RunSummary& summary, const std::vector<bool>& fired,
                        std::size_t done) {
  RunProgress p;
  p.done = done;
  p.peak_load = summary.peak_load;
  for (bool f : fired) p.fired.push_back(f ? 1 : 0);
  return p;
}

}  // namespace

RunSummary Simulation::run(const RunOptions& options, TimeSeries* series) {
  if (options.record_every == 0)
    throw DemInputError("Simulation::run: record_every is 0, but must be >= 1");
  for (const Trigger& t : options.triggers) {
    if (t.kind == Trigger::Kind::load_below_peak_fraction && !(t.value > 0.0 && t.value < 1.0))
      throw DemInputError(detail::format(
          "Simulation::run: trigger '{}' fraction is {}, but must be in (0, 1)", t.name, t.value));
    if (t.kind == Trigger::Kind::every_steps && !(t.value >= 1.0))
      throw DemInputError(detail::format(
          "Simulation::run: trigger '{}' interval is {}, but must be >= 1", t.name, t.value));
  }
  RunSummary summary;
  summary.peak_load.assign(options.triggers.size(), -std::numeric_limits<double>::infinity());
  std::vector<bool> fired(options.triggers.size(), false);
  if (series && series->wall_names.empty() && series->group_names.empty()) {
    const TimeSeries names = empty_series();
    series->wall_names = names.wall_names;
    series->group_names = names.group_names;
  }
  std::size_t done = 0;
  if (options.resume) resume_run(*options.resume, summary, fired, done);
  while (done < options.max_steps) {
    const std::size_t to_record = options.record_every - (state_->steps % options.record_every);
    // Step one at a time when triggers need checking, else to the next recorded step.
    const std::size_t chunk =
        options.triggers.empty() ? std::min(to_record, options.max_steps - done) : std::size_t{1};
    const std::size_t after = state_->steps + chunk;
    const bool record_now = after % options.record_every == 0 || done + chunk == options.max_steps;
    bool snapshot_due = false;  // measure the steps an every_steps snapshot will fire on
    for (const Trigger& t : options.triggers)
      snapshot_due = snapshot_due || (t.kind == Trigger::Kind::every_steps &&
                                      after % static_cast<std::size_t>(t.value) == 0);
    state_->advance(chunk, record_now || snapshot_due);
    done += chunk;
    bool stop = false;
    for (std::size_t t = 0; t < options.triggers.size(); ++t) {
      const Trigger& tr = options.triggers[t];
      bool hit = false;
      if (tr.kind == Trigger::Kind::every_steps) {
        hit = state_->steps % static_cast<std::size_t>(tr.value) == 0;
      } else {
        const double f = load(tr.channel);
        summary.peak_load[t] = std::max(summary.peak_load[t], f);
        if (tr.kind == Trigger::Kind::load_reaches)
          hit = f >= tr.value;
        else
          hit = summary.peak_load[t] > 0.0 && f < tr.value * summary.peak_load[t];
        if (tr.once && fired[t]) hit = false;
      }
      if (!hit) continue;
      fired[t] = true;
      if (tr.action == Trigger::Action::stop) {
        stop = true;
        summary.stopped = true;
        summary.stopped_by = tr.name;
      } else if (options.on_snapshot) {
        options.on_snapshot(tr, snapshot());
      }
    }
    if (series && (record_now || stop)) series->rows.push_back(record());
    if (stop) break;
    if (options.on_progress && options.on_progress(progress_of(summary, fired, done))) {
      summary.paused = true;
      break;
    }
  }
  summary.steps = done;
  return summary;
}

std::size_t Simulation::step_count() const {
  return state_->steps;
}
double Simulation::time() const {
  return static_cast<double>(state_->steps) * state_->dt;
}
double Simulation::time_step() const {
  return state_->dt;
}
const Model& Simulation::model() const {
  return state_->model;
}
const SimulationOptions& Simulation::options() const {
  return state_->opt;
}

LoadReading Simulation::wall_load(std::size_t wall) const {
  const State& s = *state_;
  if (wall >= s.wall_disp.size())
    throw DemInputError(detail::format("Simulation::wall_load: wall is {}, but there are {} walls",
                                       wall, s.wall_disp.size()));
  return {s.wall_force[wall], s.wall_disp[wall]};
}

LoadReading Simulation::group_load(std::size_t group) const {
  const State& s = *state_;
  if (group >= s.model.groups.size())
    throw DemInputError(
        detail::format("Simulation::group_load: group is {}, but there are {} groups", group,
                       s.model.groups.size()));
  LoadReading out;
  const auto& disks = s.model.groups[group].disks;
  for (std::size_t md : disks) {
    const std::uint32_t k = s.to_internal[md];
    if (s.fixity[k] == static_cast<std::uint8_t>(Fixity::prescribed)) {
      out.force.x -= s.pfx[k];
      out.force.y -= s.pfy[k];
    }
    const Disk& d = s.model.disks[md];
    out.displacement.x += s.ds[k].x - d.position.x;
    out.displacement.y += s.ds[k].y - d.position.y;
  }
  if (!disks.empty()) {
    out.displacement.x /= static_cast<double>(disks.size());
    out.displacement.y /= static_cast<double>(disks.size());
  }
  return out;
}

double Simulation::load(const LoadChannel& channel) const {
  const LoadReading r = channel.source == LoadChannel::Source::wall ? wall_load(channel.index)
                                                                    : group_load(channel.index);
  return r.force.x * channel.direction.x + r.force.y * channel.direction.y;
}

void Simulation::set_wall_velocity(std::size_t wall, Vec2 velocity) {
  if (wall >= state_->wall_vel.size())
    throw DemInputError(
        detail::format("Simulation::set_wall_velocity: wall is {}, but there are {} walls", wall,
                       state_->wall_vel.size()));
  state_->wall_vel[wall] = velocity;
}

void Simulation::set_group_velocity(std::size_t group, Vec2 velocity) {
  State& s = *state_;
  if (group >= s.model.groups.size())
    throw DemInputError(
        detail::format("Simulation::set_group_velocity: group is {}, but there are {} groups",
                       group, s.model.groups.size()));
  for (std::size_t md : s.model.groups[group].disks) {
    const std::uint32_t k = s.to_internal[md];
    if (s.fixity[k] == static_cast<std::uint8_t>(Fixity::prescribed))
      s.ds[k].vx = velocity.x, s.ds[k].vy = velocity.y;
  }
}

void Simulation::set_damping(double alpha) {
  if (!(alpha >= 0.0 && alpha < 1.0))
    throw DemInputError(
        detail::format("Simulation::set_damping: alpha is {}, but must be in [0, 1)", alpha));
  state_->opt.damping = alpha;
}

Energies Simulation::energies() const {
  return state_->last;
}

std::array<std::size_t, contact_type_count> Simulation::intact_bonds() const {
  std::array<std::size_t, contact_type_count> out{};
  const State& s = *state_;
  for (std::size_t c = 0; c < s.ci.size(); ++c)
    if (s.cflags[c] & bonded_bit) ++out[s.ctype[c]];
  return out;
}

std::array<std::size_t, contact_type_count> Simulation::initial_bonds() const {
  return state_->initial_bonds;
}

Snapshot Simulation::snapshot(MaxForceDefinition definition) const {
  const State& s = *state_;
  Snapshot snap;
  snap.step = s.steps;
  snap.time = time();
  snap.max_force_definition = definition;
  snap.energies = s.last;
  snap.energies_step = s.last_measured;
  snap.disks.resize(s.n);
  for (std::uint32_t k = 0; k < s.n; ++k) {
    DiskSnapshot& d = snap.disks[s.to_model[k]];
    const Disk& md = s.model.disks[s.to_model[k]];
    d.position = {s.ds[k].x, s.ds[k].y};
    d.velocity = {s.ds[k].vx, s.ds[k].vy};
    d.radius = s.ds[k].r;
    d.spin = s.ds[k].w;
    d.rotation = s.theta[k];
    d.phase = md.phase;
    d.grain = md.grain;
  }
  auto max_force = [definition](double fn, double fs, double nb, double sb) {
    switch (definition) {
      case MaxForceDefinition::tension_or_shear:
        return std::max(std::max(-fn, 0.0), std::abs(fs));
      case MaxForceDefinition::magnitude:
        return std::max(std::abs(fn), std::abs(fs));
      case MaxForceDefinition::failure_index: {
        const double mean = 0.5 * (nb + sb);
        if (!(nb > 0.0) || !(sb > 0.0)) return std::max(std::max(-fn, 0.0), std::abs(fs));
        return std::max(-fn / nb, std::abs(fs) / sb) * mean;
      }
    }
    return 0.0;
  };
  for (std::size_t c = 0; c < s.ci.size(); ++c) {
    const std::uint32_t i = s.ci[c], j = s.cj[c];
    const std::uint32_t ki = s.to_model[i], kj = s.to_model[j];
    const ContactForce& f = s.cforce[c];
    const bool bonded = (s.cflags[c] & bonded_bit) != 0;
    const double fn_stored = Laws::stored_normal(s.params[s.ctype[c]], s.cov[c], bonded);
    DiskSnapshot& di = snap.disks[ki];
    DiskSnapshot& dj = snap.disks[kj];
    di.force.x -= f.fx, di.force.y -= f.fy;
    dj.force.x += f.fx, dj.force.y += f.fy;
    if (!bonded && fn_stored == 0.0 && s.cfs[c] == 0.0) continue;
    ContactSnapshot cs;
    const bool flip = ki > kj;  // report with i < j in model numbering
    cs.i = flip ? kj : ki;
    cs.j = flip ? ki : kj;
    cs.type = static_cast<ContactType>(s.ctype[c]);
    cs.fn = fn_stored;
    cs.fs = s.cfs[c];
    cs.bonded = bonded;
    cs.initially_bonded = (s.cflags[c] & initially_bonded_bit) != 0;
    cs.broke = static_cast<BondOutcome>((s.cflags[c] >> outcome_shift) & 3u);
    cs.max_force = max_force(cs.fn, cs.fs, s.cnb[c], s.csb[c]);
    const double dx = s.ds[j].x - s.ds[i].x, dy = s.ds[j].y - s.ds[i].y, d = std::hypot(dx, dy);
    const double nx = dx / d, ny = dy / d;
    const double reach = s.ds[i].r - 0.5 * s.cov[c];
    cs.point = {s.ds[i].x + reach * nx, s.ds[i].y + reach * ny};
    cs.normal = flip ? Vec2{-nx, -ny} : Vec2{nx, ny};
    // Swapping i and j flips n and t together, so Fs (on j along t) keeps its sign.
    snap.contacts.push_back(cs);
  }
  for (std::size_t c = 0; c < s.wdisk.size(); ++c) {
    const std::uint32_t k = s.wdisk[c];
    const ContactForce& f = s.wforce[c];
    DiskSnapshot& dk = snap.disks[s.to_model[k]];
    dk.force.x += f.fx, dk.force.y += f.fy;
    const double fn = Laws::stored_normal(s.wall_params[s.wwall[c]][s.phase[k]], s.wov[c], false);
    if (fn == 0.0 && s.wfs[c] == 0.0) continue;
    ContactSnapshot cs;
    cs.i = s.to_model[k];
    cs.j = s.wwall[c];
    cs.wall = true;
    cs.type = ball_wall_type(static_cast<Phase>(s.phase[k]));
    cs.fn = fn;
    cs.fs = s.wfs[c];
    cs.max_force = max_force(fn, cs.fs, 0.0, 0.0);
    const Vec2 q = s.wall_closest(s.wwall[c], s.ds[k].x, s.ds[k].y);
    cs.point = q;
    const double dx = s.ds[k].x - q.x, dy = s.ds[k].y - q.y, d = std::hypot(dx, dy);
    cs.normal = {dx / d, dy / d};
    snap.contacts.push_back(cs);
  }
  std::sort(snap.contacts.begin(), snap.contacts.end(),
            [](const ContactSnapshot& a, const ContactSnapshot& b) {
              return std::tie(a.wall, a.i, a.j) < std::tie(b.wall, b.i, b.j);
            });
  for (std::size_t wi = 0; wi < s.model.walls.size(); ++wi) {
    WallSnapshot ws;
    ws.wall = s.model.walls[wi];
    const Vec2 d = s.wall_disp[wi];
    ws.wall.a = {ws.wall.a.x + d.x, ws.wall.a.y + d.y};
    ws.wall.b = {ws.wall.b.x + d.x, ws.wall.b.y + d.y};
    ws.wall.centre = {ws.wall.centre.x + d.x, ws.wall.centre.y + d.y};
    ws.wall.velocity = s.wall_vel[wi];
    ws.force = s.wall_force[wi];
    snap.walls.push_back(ws);
  }
  return snap;
}

TimeSeriesRow Simulation::record() const {
  TimeSeriesRow row;
  row.step = state_->steps;
  row.time = time();
  for (std::size_t wi = 0; wi < state_->model.walls.size(); ++wi)
    row.walls.push_back(wall_load(wi));
  for (std::size_t g = 0; g < state_->model.groups.size(); ++g) row.groups.push_back(group_load(g));
  row.intact_bonds = intact_bonds();
  row.energies = state_->last;
  row.energies_step = state_->last_measured;
  return row;
}

TimeSeries Simulation::empty_series() const {
  TimeSeries ts;
  for (std::size_t wi = 0; wi < state_->model.walls.size(); ++wi) {
    const std::string& name = state_->model.walls[wi].name;
    ts.wall_names.push_back(name.empty() ? "wall" + std::to_string(wi) : name);
  }
  for (std::size_t g = 0; g < state_->model.groups.size(); ++g) {
    const std::string& name = state_->model.groups[g].name;
    ts.group_names.push_back(name.empty() ? "group" + std::to_string(g) : name);
  }
  return ts;
}

std::size_t Simulation::contact_count() const {
  const State& s = *state_;
  std::size_t count = 0;
  for (std::size_t c = 0; c < s.ci.size(); ++c)
    if ((s.cflags[c] & bonded_bit) || s.cov[c] > 0.0) ++count;
  return count;
}
std::size_t Simulation::candidate_count() const {
  return state_->ci.size();
}
std::size_t Simulation::neighbour_builds() const {
  return state_->builds;
}

// ---------------------------------------------------------------------------------------------
// Checkpoint state (checkpoint.h). Everything a step reads that is not rebuilt from the Model by
// setup() is written, in the internal order; what setup() derives from the Model (disk order,
// masses, dt, skin) is written too and compared on restore, so a checkpoint of another model or
// other options is refused instead of continuing with mixed state.

namespace {

void put_disks(ByteWriter& w, const std::vector<DiskState>& v) {
  w.u64(v.size());
  for (const DiskState& d : v)
    for (double x : {d.x, d.y, d.vx, d.vy, d.w, d.r, d.inv_m, d.inv_i}) w.f64(x);
}

std::vector<DiskState> get_disks(ByteReader& r) {
  std::vector<DiskState> v(r.count(8 * 8));
  for (DiskState& d : v)
    for (double* x : {&d.x, &d.y, &d.vx, &d.vy, &d.w, &d.r, &d.inv_m, &d.inv_i}) *x = r.f64();
  return v;
}

void put_forces(ByteWriter& w, const std::vector<ContactForce>& v) {
  w.u64(v.size());
  for (const ContactForce& f : v) w.f64(f.fx), w.f64(f.fy), w.f64(f.fs);
}

std::vector<ContactForce> get_forces(ByteReader& r) {
  std::vector<ContactForce> v(r.count(3 * 8));
  for (ContactForce& f : v) f.fx = r.f64(), f.fy = r.f64(), f.fs = r.f64();
  return v;
}

void put_vecs(ByteWriter& w, const std::vector<Vec2>& v) {
  w.u64(v.size());
  for (const Vec2& p : v) w.f64(p.x), w.f64(p.y);
}

std::vector<Vec2> get_vecs(ByteReader& r) {
  std::vector<Vec2> v(r.count(2 * 8));
  for (Vec2& p : v) p.x = r.f64(), p.y = r.f64();
  return v;
}

void put_energies(ByteWriter& w, const Energies& e) {
  for (double x :
       {e.kinetic, e.elastic, e.boundary_work, e.damping, e.friction, e.breakage, e.initial})
    w.f64(x);
}

Energies get_energies(ByteReader& r) {
  Energies e;
  for (double* x :
       {&e.kinetic, &e.elastic, &e.boundary_work, &e.damping, &e.friction, &e.breakage, &e.initial})
    *x = r.f64();
  return e;
}

// True when the offsets are a CSR index of `total` entries over `rows` rows.
bool valid_offsets(const std::vector<std::uint32_t>& off, std::size_t rows, std::size_t total) {
  if (off.size() != rows + 1 || off.front() != 0 || off.back() != total) return false;
  return std::is_sorted(off.begin(), off.end());
}

}  // namespace

std::vector<std::uint8_t> Simulation::save_state() const {
  const State& s = *state_;
  ByteWriter w;
  // Options that setup() used (compared on restore) and the mutable damping coefficient.
  w.f64(s.opt.time_step), w.f64(s.opt.safety), w.u8(s.opt.density_scaling ? 1 : 0);
  w.f64(s.opt.skin), w.u64(s.opt.check_every), w.f64(s.opt.damping);
  w.f64(s.dt), w.f64(s.skin);
  // Disks.
  w.u32s(s.to_model);
  put_disks(w, s.ds);
  for (const auto* v : {&s.theta, &s.m, &s.inertia, &s.xb, &s.yb, &s.damp_acc, &s.pfx, &s.pfy,
                        &s.meas_ke, &s.meas_kh, &s.meas_dc})
    w.f64s(*v);
  // Ball-ball contacts and their CSR.
  w.u32s(s.ci), w.u32s(s.cj), w.u8s(s.ctype), w.u8s(s.cflags);
  for (const auto* v : {&s.cov, &s.cfs, &s.cnb, &s.csb, &s.cfric, &s.crel}) w.f64s(*v);
  put_forces(w, s.cforce);
  w.u32s(s.adj_off), w.u32s(s.adj);
  // Wall contacts.
  w.u32s(s.wdisk), w.u32s(s.wwall);
  for (const auto* v : {&s.wov, &s.wfs, &s.wfric}) w.f64s(*v);
  put_forces(w, s.wforce);
  w.u32s(s.wall_off);
  // Walls.
  for (const auto* v :
       {&s.wall_disp, &s.wall_vel, &s.wall_force, &s.wall_prev_move, &s.wall_disp_build})
    put_vecs(w, *v);
  // Counters and energy bookkeeping.
  w.u64(s.steps), w.u64(s.builds), w.u8(s.rebuild_due ? 1 : 0);
  for (double x :
       {s.boundary_acc, s.retired_friction, s.retired_breakage, s.initial_energy, s.energy_floor})
    w.f64(x);
  put_energies(w, s.last);
  w.u64(s.last_measured);
  for (std::size_t b : s.initial_bonds) w.u64(b);
  return w.data();
}

void Simulation::restore_state(const std::vector<std::uint8_t>& bytes) {
  const State& cur = *state_;
  ByteReader r(bytes, "Simulation::restore_state");
  auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  auto check_option = [&](const char* name, double saved, double here) {
    if (!same_bits(saved, here))
      r.fail(detail::format("the saved run has options.{} = {}, this simulation {}", name, saved,
                            here));
  };
  check_option("time_step", r.f64(), cur.opt.time_step);
  check_option("safety", r.f64(), cur.opt.safety);
  check_option("density_scaling", r.u8(), cur.opt.density_scaling ? 1.0 : 0.0);
  check_option("skin", r.f64(), cur.opt.skin);
  check_option("check_every", static_cast<double>(r.u64()),
               static_cast<double>(cur.opt.check_every));
  const double damping = r.f64();
  if (!(damping >= 0.0 && damping < 1.0))
    r.fail(detail::format("damping is {}, but must be in [0, 1)", damping));
  check_option("time step (s)", r.f64(), cur.dt);
  check_option("skin (m)", r.f64(), cur.skin);

  auto next = std::make_unique<State>(cur);  // the state stays unchanged until all is read
  State& s = *next;
  s.opt.damping = damping;
  const std::size_t n = s.n, nw = s.wall_disp.size();
  auto sized = [&](std::size_t got, std::size_t want, const char* what) {
    if (got != want)
      r.fail(detail::format("{} has {} entries, this simulation {}", what, got, want));
  };
  if (r.u32s() != s.to_model) r.fail("the disk order differs: the state belongs to another model");
  s.ds = get_disks(r);
  sized(s.ds.size(), n, "disks");
  for (auto* v : {&s.theta, &s.m, &s.inertia, &s.xb, &s.yb, &s.damp_acc, &s.pfx, &s.pfy, &s.meas_ke,
                  &s.meas_kh, &s.meas_dc}) {
    *v = r.f64s();
    sized(v->size(), n, "a per-disk array");
  }

  s.ci = r.u32s(), s.cj = r.u32s(), s.ctype = r.u8s(), s.cflags = r.u8s();
  const std::size_t nc = s.ci.size();
  sized(s.cj.size(), nc, "contact j"), sized(s.ctype.size(), nc, "contact types");
  sized(s.cflags.size(), nc, "contact flags");
  for (auto* v : {&s.cov, &s.cfs, &s.cnb, &s.csb, &s.cfric, &s.crel}) {
    *v = r.f64s();
    sized(v->size(), nc, "a per-contact array");
  }
  s.cforce = get_forces(r);
  sized(s.cforce.size(), nc, "contact forces");
  for (std::size_t c = 0; c < nc; ++c)
    if (!(s.ci[c] < s.cj[c] && s.cj[c] < n && s.ctype[c] < contact_type_count))
      r.fail(detail::format("contact {} ({}, {}, type {}) is not a valid pair of this model", c,
                            s.ci[c], s.cj[c], static_cast<int>(s.ctype[c])));
  s.adj_off = r.u32s(), s.adj = r.u32s();
  if (!valid_offsets(s.adj_off, n, s.adj.size()) || s.adj.size() != 2 * nc)
    r.fail("the contact index per disk is inconsistent");
  for (std::uint32_t code : s.adj)
    if ((code >> 1) >= nc) r.fail("the contact index per disk points past the contacts");

  s.wdisk = r.u32s(), s.wwall = r.u32s();
  const std::size_t nwc = s.wdisk.size();
  sized(s.wwall.size(), nwc, "wall contact walls");
  for (auto* v : {&s.wov, &s.wfs, &s.wfric}) {
    *v = r.f64s();
    sized(v->size(), nwc, "a per-wall-contact array");
  }
  s.wforce = get_forces(r);
  sized(s.wforce.size(), nwc, "wall contact forces");
  for (std::size_t c = 0; c < nwc; ++c)
    if (!(s.wdisk[c] < n && s.wwall[c] < nw))
      r.fail(detail::format("wall contact {} (disk {}, wall {}) is not in this model", c,
                            s.wdisk[c], s.wwall[c]));
  s.wall_off = r.u32s();
  if (!valid_offsets(s.wall_off, n, nwc)) r.fail("the wall contact index is inconsistent");

  for (auto* v :
       {&s.wall_disp, &s.wall_vel, &s.wall_force, &s.wall_prev_move, &s.wall_disp_build}) {
    *v = get_vecs(r);
    sized(v->size(), nw, "a per-wall array");
  }

  s.steps = r.u64(), s.builds = r.u64(), s.rebuild_due = r.u8() != 0;
  for (double* x : {&s.boundary_acc, &s.retired_friction, &s.retired_breakage, &s.initial_energy,
                    &s.energy_floor})
    *x = r.f64();
  s.last = get_energies(r);
  s.last_measured = r.u64();
  for (std::size_t& b : s.initial_bonds) b = r.u64();
  if (!r.at_end()) r.fail("unexpected bytes after the state");
  // The disk loop's contact index and displacement bound are derived data, not saved: force
  // advance() to rebuild them from the restored list (the storage-address test would too).
  s.indexed_build = std::numeric_limits<std::size_t>::max();
  state_ = std::move(next);
}

}  // namespace mixlab::dem
