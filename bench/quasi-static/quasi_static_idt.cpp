// quasi_static_idt: an event-driven quasi-static IDT of mixlab's contact-bond model, without
// inertia, as a reference check against the explicit engine (docs/lab.md "Bench", "Nor dropping
// the dynamics"). A prototype kept to reproduce the figures quoted there; not part of mixlab and
// not built by CMake (run.sh builds it against build/release's libmixlab_dem.a).
//
//   quasi_static_idt homogeneous PIXEL_MM [CURVE.csv]        (matrix.toml, MM bond_shear = 10 x
//   normal) quasi_static_idt PRESET.toml PIXEL_MM [CURVE.csv]        (synthetic Superpave-C, seed
//   7)
//
// The model is the one `mixlab lab idt` builds (lab::specimen_model + lab::add_loading_walls with
// flat strips); only segment walls, free disks and contacts that exist at set-up (the bonds and
// the disks touching a strip) are handled: at the strains of an IDT (0.1 %) no new disk pair comes
// into contact.
//
// Mechanics (small displacements; SI units). Unknowns: (ux, uy, theta) per disk; the bottom strip
// is fixed and the top one is displaced by (0, -U). A contact between disks i and j (unit normal n
// from i to j, t = (-n_y, n_x)) has the separation delta_n = Bn.u and the shear displacement
// delta_s = Bs.u with
//   Bn = [-n, 0 | n, 0],   Bs = [-t, -r_i | t, -r_j]       (docs/dem.md's shear kinematics),
// and a strip contact the disk half of these with the strip's displacement subtracted. Forces:
// Fn = Kn * overlap (compression positive, the overlap tracked from its set-up value), Fs
// incremental, Fs' = Fs - Ks * d(delta_s) while the shear spring is on; the generalised force of a
// contact is Fn Bn + Fs Bs. Each contact is in one state:
//   bonded  normal and shear springs; breaks when -Fn >= n_strength (tension, tested first) or
//           |Fs| >= s_strength, then follows the unbonded rules from the same state (laws.h)
//   stick   unbonded, closed: both springs, |Fs| <= mu Fn
//   slip    unbonded, closed, |Fs| = mu Fn: the normal spring only, the shear force sign * mu * Fn
//           (handled by a fixed-point iteration on the right-hand side: CHOLMOD's factor is
//           symmetric)
//   open    no force
// Between events everything is linear in U. Each loop solves K w = r for the response w to a unit
// platen displacement, advances U exactly to the next event (a bond reaching its strength, a
// contact opening, closing or reaching its Coulomb limit), and then, at that fixed U, releases the
// forces that changed (K du = the change of the contact's generalised force) and repeats with the
// worst violation (the most overstressed bond first, then contacts in the wrong state) until none
// is left. Every state change is a rank-1 or rank-2 up/downdate of the LDL' factor
// (cholmod_updown), not a new factorisation. A contact that closes does so at zero normal force,
// hence slipping in the direction of its trial shear; one that keeps closing and opening at the
// same U (a contact whose closed state would open and whose open state would close) stays open
// until U moves on, and one that keeps switching between slip and stick at the same U (friction's
// non-uniqueness) keeps slipping until U moves on; more than 10 loops per contact at one U stop the
// run. A slip contact's force is re-projected onto mu * Fn after a release without a further solve
// (a residual of the order of mu times the release's change of Fn at the few slipping strip
// contacts).
//
// Output: one summary line (stdout) and, when CURVE.csv is given, U_mm, P_N, top_N, bottom_N,
// broken at every event. P is the mean of the two strips' loads. The run stops when the load after
// a release falls below 70 % of the peak (after at least one break), as `lab idt` does.
#include <cholmod.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "mixlab/dem/lab/protocol.h"
#include "mixlab/dem/lab/specimen_model.h"
#include "mixlab/dem/materials.h"
#include "mixlab/dem/model.h"
#include "mixlab/dem/specimen/geometry.h"
#include "mixlab/dem/specimen/gradation.h"
#include "mixlab/dem/specimen/raster.h"
#include "mixlab/dem/specimen/synthetic.h"

namespace {

namespace dem = mixlab::dem;
namespace sp = mixlab::dem::specimen;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

enum class State : unsigned char { bonded, open, stick, slip };

struct Contact {
  int i = -1;                                     // first disk, -1 for a strip contact
  int j = 0;                                      // second disk (the disk of a strip contact)
  int wall = -1;                                  // strip index of a strip contact
  double nx = 0, ny = 0, ri = 0, rj = 0;          // unit normal i -> j (strip -> disk); radii (m)
  double kn = 0, ks = 0, mu = 0, ns = 0, ss = 0;  // N/m, N/m, -, N, N
  double overlap = 0;                             // m
  double fs = 0;                                  // N
  State state = State::bonded;
  double slip_sign = 0;
  double closed_at = -1;  // U of the last closing (m) and the closings at it
  int closings = 0;
  double stuck_at = -1;  // U of the last slip -> stick switch and the switches at it
  int sticks = 0;
  double overlap_rate = 0, shear_rate = 0;  // d(overlap)/d(load parameter), d(delta_s)/d(...)
};

// The contacts' states, the LDL' factor of their stiffness and the operations on both.
class QuasiStatic {
 public:
  explicit QuasiStatic(const dem::Model& model)
      : model_(model), unknowns_(3 * static_cast<int>(model.disks.size())) {
    cholmod_start(&common_);
    common_.supernodal = CHOLMOD_SIMPLICIAL;  // cholmod_updown needs the simplicial LDL' form
    common_.final_ll = 0;
    for (const dem::Disk& d : model.disks)
      if (d.fixity != dem::Fixity::free) throw std::invalid_argument("only free disks are handled");
    build_contacts();
    factorize();
  }
  ~QuasiStatic() {
    if (factor_) cholmod_free_factor(&factor_, &common_);
    cholmod_finish(&common_);
  }
  QuasiStatic(const QuasiStatic&) = delete;
  QuasiStatic& operator=(const QuasiStatic&) = delete;

  std::vector<Contact>& contacts() { return contacts_; }
  int unknowns() const { return unknowns_; }
  std::size_t solves() const { return solves_; }
  std::size_t updowns() const { return updowns_; }
  double solve_seconds() const { return solve_s_; }
  double updown_seconds() const { return updown_s_; }

  static bool normal_on(const Contact& c) { return c.state != State::open; }
  static bool shear_on(const Contact& c) {
    return c.state == State::bonded || c.state == State::stick;
  }
  static double fn(const Contact& c) { return normal_on(c) ? c.kn * c.overlap : 0.0; }
  static double fn_rate(const Contact& c) { return normal_on(c) ? c.kn * c.overlap_rate : 0.0; }
  static double fs_rate(const Contact& c) {
    if (shear_on(c)) return -c.ks * c.shear_rate;
    if (c.state == State::slip) return c.slip_sign * c.mu * fn_rate(c);
    return 0.0;
  }

  // Adds the generalised force fn Bn + fs Bs of contact c to f.
  void add_force(const Contact& c, double fn_value, double fs_value, std::vector<double>& f) const {
    Rows r;
    const int k = rows(c, r);
    for (int a = 0; a < k; ++a) f[r.dof[a]] += fn_value * r.bn[a] + fs_value * r.bs[a];
  }

  // The load of a unit top-strip displacement (0, -1): Kn (n.d) Bn + Ks (t.d) Bs of its contacts.
  void unit_load(std::vector<double>& f) const {
    for (const Contact& c : contacts_) {
      if (c.wall != top_wall) continue;
      const double nd = -c.ny, td = -c.nx;  // n.(0,-1), t.(0,-1) with t = (-n_y, n_x)
      add_force(c, normal_on(c) ? c.kn * nd : 0.0, shear_on(c) ? c.ks * td : 0.0, f);
    }
  }

  // Sets every contact's overlap and shear rates from the displacement field x (per unit of the
  // load parameter) and the top strip's displacement (0, -strip) per unit.
  void set_rates(const std::vector<double>& x, double strip) {
    for (Contact& c : contacts_) {
      Rows r;
      const int k = rows(c, r);
      double dn = 0, ds = 0;
      for (int a = 0; a < k; ++a) dn += r.bn[a] * x[r.dof[a]], ds += r.bs[a] * x[r.dof[a]];
      if (c.wall == top_wall) dn -= strip * -c.ny, ds -= strip * -c.nx;
      c.overlap_rate = -dn;
      c.shear_rate = ds;
    }
  }

  // Solves K x = b in place.
  void solve(std::vector<double>& b) {
    const double t0 = now_s();
    cholmod_dense rhs{};
    rhs.nrow = rhs.d = static_cast<size_t>(unknowns_);
    rhs.ncol = 1;
    rhs.nzmax = rhs.nrow;
    rhs.x = b.data();
    rhs.xtype = CHOLMOD_REAL;
    rhs.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, factor_, &rhs, &common_);
    if (!x) throw std::runtime_error("cholmod_solve failed");
    std::copy_n(static_cast<const double*>(x->x), unknowns_, b.begin());
    cholmod_free_dense(&x, &common_);
    ++solves_;
    solve_s_ += now_s() - t0;
  }

  // Moves contact c to state `to`, adds the change of its generalised force to `release` and
  // updates the factor for the springs it gains or loses.
  void change(Contact& c, State to, std::vector<double>& release) {
    const double fn0 = fn(c), fs0 = c.fs;
    const bool n0 = normal_on(c), s0 = shear_on(c);
    c.state = to;
    const bool n1 = normal_on(c), s1 = shear_on(c);
    if (to == State::open) c.fs = 0.0;
    if (to == State::slip) c.fs = c.slip_sign * c.mu * fn(c);
    add_force(c, fn(c) - fn0, c.fs - fs0, release);
    const int lost = (n0 && !n1 ? 1 : 0) | (s0 && !s1 ? 2 : 0);
    const int gained = (!n0 && n1 ? 1 : 0) | (!s0 && s1 ? 2 : 0);
    if (lost) updown(c, lost, false);
    if (gained) updown(c, gained, true);
  }

  static constexpr int top_wall = 1;  // lab::add_loading_walls: wall 0 bottom, wall 1 top

 private:
  struct Rows {
    int dof[6];
    double bn[6], bs[6];
  };
  int rows(const Contact& c, Rows& r) const {
    const double tx = -c.ny, ty = c.nx;
    int k = 0;
    if (c.i >= 0) {
      for (int a = 0; a < 3; ++a) r.dof[a] = 3 * c.i + a;
      r.bn[0] = -c.nx, r.bn[1] = -c.ny, r.bn[2] = 0;
      r.bs[0] = -tx, r.bs[1] = -ty, r.bs[2] = -c.ri;
      k = 3;
    }
    for (int a = 0; a < 3; ++a) r.dof[k + a] = 3 * c.j + a;
    r.bn[k] = c.nx, r.bn[k + 1] = c.ny, r.bn[k + 2] = 0;
    r.bs[k] = tx, r.bs[k + 1] = ty, r.bs[k + 2] = -c.rj;
    return k + 3;
  }

  void build_contacts() {
    for (const dem::Bond& b : model_.bonds) {
      const dem::Disk &a = model_.disks[b.i], &d = model_.disks[b.j];
      const double dx = d.position.x - a.position.x, dy = d.position.y - a.position.y;
      const double length = std::hypot(dx, dy);
      const dem::ContactParams& p = model_.contacts[model_.type_of(b.i, b.j)];
      Contact c;
      c.i = static_cast<int>(b.i), c.j = static_cast<int>(b.j);
      c.nx = dx / length, c.ny = dy / length, c.ri = a.radius, c.rj = d.radius;
      c.kn = p.kn, c.ks = p.ks, c.mu = p.friction, c.ns = b.n_strength, c.ss = b.s_strength;
      c.overlap = a.radius + d.radius - length;
      contacts_.push_back(c);
    }
    if (model_.walls.size() != 2) throw std::invalid_argument("expected the two loading strips");
    for (std::size_t w = 0; w < model_.walls.size(); ++w) {
      const dem::Wall& wall = model_.walls[w];
      if (wall.shape != dem::Wall::Shape::segment) throw std::invalid_argument("flat strips only");
      const double ex = wall.b.x - wall.a.x, ey = wall.b.y - wall.a.y, e2 = ex * ex + ey * ey;
      for (std::size_t k = 0; k < model_.disks.size(); ++k) {
        const dem::Disk& d = model_.disks[k];
        const double s = std::clamp(
            ((d.position.x - wall.a.x) * ex + (d.position.y - wall.a.y) * ey) / e2, 0.0, 1.0);
        const double gx = d.position.x - (wall.a.x + s * ex),
                     gy = d.position.y - (wall.a.y + s * ey);
        const double distance = std::hypot(gx, gy);
        if (distance > d.radius * (1.0 + 1e-9)) continue;
        const dem::BallStiffness& ball = model_.ball[static_cast<std::size_t>(d.phase)];
        Contact c;
        c.wall = static_cast<int>(w), c.j = static_cast<int>(k);
        c.nx = gx / distance, c.ny = gy / distance, c.rj = d.radius;
        c.kn = dem::series_stiffness(ball.kn, wall.kn),
        c.ks = dem::series_stiffness(ball.ks, wall.ks);
        c.mu = model_.contacts[dem::ball_wall_type(d.phase)].friction;
        c.overlap = d.radius - distance;
        c.state = State::stick;
        contacts_.push_back(c);
      }
    }
  }

  void factorize() {
    std::vector<int> ri, ci;
    std::vector<double> v;
    auto put = [&](int a, int b, double x) {
      if (a < b) std::swap(a, b);
      ri.push_back(a), ci.push_back(b), v.push_back(x);
    };
    double kmin = INFINITY;
    for (const Contact& c : contacts_) kmin = std::min({kmin, c.kn, c.ks});
    // A diagonal 1e-8 of the softest spring keeps the factor positive definite when a disk loses
    // its last contact (a floating disk carries no load, so this changes no force by more than
    // about 1e-8 relative).
    const double eps = 1e-8 * kmin;
    for (const Contact& c : contacts_) {
      Rows r;
      const int k = rows(c, r);
      const double kn = normal_on(c) ? c.kn : 0.0, ks = shear_on(c) ? c.ks : 0.0;
      for (int a = 0; a < k; ++a)
        for (int b = 0; b <= a; ++b) {
          const double x = kn * r.bn[a] * r.bn[b] + ks * r.bs[a] * r.bs[b];
          if (x != 0.0) put(r.dof[a], r.dof[b], x);
        }
    }
    for (int k = 0; k < unknowns_; ++k) {
      const double radius = model_.disks[static_cast<std::size_t>(k / 3)].radius;
      put(k, k, k % 3 == 2 ? eps * radius * radius : eps);
    }
    cholmod_triplet* t =
        cholmod_allocate_triplet(unknowns_, unknowns_, v.size(), -1, CHOLMOD_REAL, &common_);
    for (std::size_t z = 0; z < v.size(); ++z) {
      static_cast<int*>(t->i)[z] = ri[z];
      static_cast<int*>(t->j)[z] = ci[z];
      static_cast<double*>(t->x)[z] = v[z];
    }
    t->nnz = v.size();
    cholmod_sparse* k = cholmod_triplet_to_sparse(t, v.size(), &common_);
    cholmod_free_triplet(&t, &common_);
    factor_ = cholmod_analyze(k, &common_);
    cholmod_factorize(k, factor_, &common_);
    cholmod_free_sparse(&k, &common_);
    if (common_.status != CHOLMOD_OK) throw std::runtime_error("cholmod_factorize failed");
    permuted_.assign(static_cast<std::size_t>(unknowns_), 0);
    const int* perm = static_cast<const int*>(factor_->Perm);
    for (int k2 = 0; k2 < unknowns_; ++k2) permuted_[static_cast<std::size_t>(perm[k2])] = k2;
  }

  // Adds (or removes) the normal (which & 1) and shear (which & 2) springs of c: K +- sum k B B'.
  void updown(const Contact& c, int which, bool add) {
    const double t0 = now_s();
    Rows r;
    const int k = rows(c, r);
    std::vector<std::pair<int, int>> order;  // (row in the factor's permutation, local index)
    for (int a = 0; a < k; ++a) order.push_back({permuted_[static_cast<std::size_t>(r.dof[a])], a});
    std::sort(order.begin(), order.end());
    const int columns = (which & 1) + ((which & 2) >> 1);
    cholmod_sparse* m =
        cholmod_allocate_sparse(unknowns_, columns, k * columns, 1, 1, 0, CHOLMOD_REAL, &common_);
    int* p = static_cast<int*>(m->p);
    int* rowi = static_cast<int*>(m->i);
    double* x = static_cast<double*>(m->x);
    int z = 0, col = 0;
    p[0] = 0;
    for (int spring = 1; spring <= 2; spring <<= 1) {
      if (!(which & spring)) continue;
      const double root = std::sqrt(spring == 1 ? c.kn : c.ks);
      const double* b = spring == 1 ? r.bn : r.bs;
      for (const auto& [row, a] : order)
        if (b[a] != 0.0) rowi[z] = row, x[z] = root * b[a], ++z;
      p[++col] = z;
    }
    const int ok = cholmod_updown(add ? 1 : 0, m, factor_, &common_);
    cholmod_free_sparse(&m, &common_);
    if (!ok) throw std::runtime_error("cholmod_updown failed");
    ++updowns_;
    updown_s_ += now_s() - t0;
  }

  const dem::Model& model_;
  int unknowns_;
  std::vector<Contact> contacts_;
  cholmod_common common_{};
  cholmod_factor* factor_ = nullptr;
  std::vector<int> permuted_;
  std::size_t solves_ = 0, updowns_ = 0;
  double solve_s_ = 0, updown_s_ = 0;
};

struct Record {
  double u, load, top, bottom;
  std::size_t broken;
};

dem::Model idt_model(const std::string& what, double pixel, const std::string& data) {
  dem::Materials m;
  dem::Model model;
  if (what == "homogeneous") {
    m = dem::load_materials(data + "materials/presets/matrix.toml");
    auto& mm = m.contacts[dem::ContactType::matrix_matrix];
    mm.bond_shear = 10.0 * mm.bond_normal;
    m = dem::lab::at_resolution(m, pixel, 0.05);
    const int n = sp::geometry_box_pixels(sp::Geometry::disk100, pixel);
    std::vector<sp::Phase> phases;
    for (bool in : sp::geometry_mask(sp::Geometry::disk100, n, n))
      phases.push_back(in ? sp::Phase::matrix : sp::Phase::outside);
    model = dem::lab::specimen_model(sp::Raster(n, n, pixel, phases), m);
  } else {
    std::ifstream in(data + "gradations/superpave-c.csv");
    std::string line;
    std::getline(in, line);  // header
    std::vector<double> sieve, passing;
    while (std::getline(in, line)) {
      const auto comma = line.find(',');
      if (comma == std::string::npos) continue;
      sieve.push_back(std::stod(line.substr(0, comma)) * 1e-3);
      passing.push_back(std::stod(line.substr(comma + 1)));
    }
    sp::SynthesisOptions so;
    so.pixel_size_m = pixel;
    std::mt19937_64 engine(7);
    const auto syn = sp::synthesize_specimen(sp::Gradation(sieve, passing), so, engine);
    m = dem::load_materials(what);
    m = dem::lab::at_resolution(m, pixel, 0.05);
    model = dem::lab::specimen_model(syn.raster, m);
  }
  dem::lab::add_loading_walls(model, dem::lab::LabTest::idt, m);
  return model;
}

int run(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(
        stderr,
        "usage: quasi_static_idt homogeneous|PRESET.toml PIXEL_MM [CURVE.csv] [DATA_DIR]\n");
    return 2;
  }
  const std::string data = argc > 4 ? std::string(argv[4]) + "/" : "data/";
  const double t0 = now_s();
  const dem::Model model = idt_model(argv[1], std::stod(argv[2]) * 1e-3, data);
  const double t_model = now_s();
  QuasiStatic qs(model);
  const double t_factor = now_s();
  std::vector<Contact>& cs = qs.contacts();
  const int n = qs.unknowns();

  double u = 0.0, peak = 0.0;
  std::size_t broken = 0, events = 0, slip_iterations = 0;
  std::vector<Record> curve;
  auto record = [&] {
    double top = 0, bottom = 0;
    for (const Contact& c : cs)
      if (c.wall == QuasiStatic::top_wall)
        top += QuasiStatic::fn(c);
      else if (c.wall == 0)
        bottom += QuasiStatic::fn(c);
    curve.push_back({u, 0.5 * (top + bottom), top, bottom, broken});
    peak = std::max(peak, curve.back().load);
  };
  record();
  std::vector<double> w(n), base(n), release(n);
  const std::size_t max_events = 1000000;
  double loop_u = -1.0;
  std::size_t loops_at_u = 0;
  while (events < max_events) {
    if (u == loop_u) {
      if (++loops_at_u > 10 * cs.size())
        throw std::runtime_error("no progress: contacts keep switching at one U");
    } else {
      loop_u = u, loops_at_u = 0;
    }
    // 1. The response to a unit platen displacement, with the slipping contacts' shear forces
    //    (sign * mu * Fn) iterated on the right-hand side.
    std::fill(base.begin(), base.end(), 0.0);
    qs.unit_load(base);
    w = base;
    qs.solve(w);
    qs.set_rates(w, 1.0);
    for (int it = 0; it < 100; ++it) {
      std::vector<double> f = base;
      bool any = false;
      for (const Contact& c : cs)
        if (c.state == State::slip)
          qs.add_force(c, 0.0, c.slip_sign * c.mu * QuasiStatic::fn_rate(c), f), any = true;
      if (!any) break;
      qs.solve(f);
      double change = 0, size = 0;
      for (int k = 0; k < n; ++k)
        change = std::max(change, std::abs(f[k] - w[k])), size = std::max(size, std::abs(f[k]));
      w.swap(f);
      qs.set_rates(w, 1.0);
      ++slip_iterations;
      if (change <= 1e-10 * size) break;
      if (it == 99) throw std::runtime_error("slip iteration did not converge");
    }
    // 2. A slipping contact whose trial shear would fall inside the cone sticks again.
    bool restuck = false;
    for (Contact& c : cs) {
      if (c.state != State::slip) continue;
      const double trial = -c.ks * c.shear_rate;
      if (c.stuck_at == u && c.sticks >= 3) continue;  // chatter at this U: it keeps slipping
      if (c.slip_sign * trial < c.slip_sign * QuasiStatic::fs_rate(c) - 1e-12 * std::abs(trial)) {
        if (c.stuck_at == u)
          ++c.sticks;
        else
          c.stuck_at = u, c.sticks = 1;
        std::vector<double> none(n, 0.0);  // no force jump: |Fs| = mu Fn at the switch
        qs.change(c, State::stick, none);
        restuck = true;
      }
    }
    if (restuck) continue;
    // 3. The next event along U.
    double step = INFINITY;
    Contact* hit = nullptr;
    State next = State::open;
    bool is_break = false;
    for (Contact& c : cs) {
      const double f = QuasiStatic::fn(c), a = QuasiStatic::fn_rate(c), s = c.fs,
                   b = QuasiStatic::fs_rate(c);
      auto consider = [&](double d, State to, bool brk) {
        if (d >= 0.0 && d < step) step = d, hit = &c, next = to, is_break = brk;
      };
      switch (c.state) {
        case State::bonded:
          if (a < 0) consider((-c.ns - f) / a, State::open, true);
          if (b > 0) consider((c.ss - s) / b, State::stick, true);
          if (b < 0) consider((-c.ss - s) / b, State::stick, true);
          break;
        case State::open:
          if (c.overlap_rate > 0 && !(c.closed_at == u && c.closings >= 3))
            consider(-c.overlap / c.overlap_rate, State::stick, false);
          break;
        case State::stick:
          if (a < 0) consider(-f / a, State::open, false);
          if (b - c.mu * a > 0) consider((c.mu * f - s) / (b - c.mu * a), State::slip, false);
          if (b + c.mu * a < 0) consider((-c.mu * f - s) / (b + c.mu * a), State::slip, false);
          break;
        case State::slip:
          if (a < 0) consider(-f / a, State::open, false);
          break;
      }
    }
    if (!hit) throw std::runtime_error("no further event: the model carries no more load");
    for (Contact& c : cs) {
      c.overlap += step * c.overlap_rate;
      c.fs += step * QuasiStatic::fs_rate(c);
    }
    u += step;
    record();
    // 4. The event and the releases it causes, at this U.
    for (;;) {
      ++events;
      Contact& c = *hit;
      std::fill(release.begin(), release.end(), 0.0);
      if (is_break) {
        ++broken;
        const double f = QuasiStatic::fn(c);
        if (f <= 0)
          next = State::open;
        else if (std::abs(c.fs) > c.mu * f)
          c.slip_sign = c.fs > 0 ? 1 : -1, next = State::slip;
        else
          next = State::stick;
      } else if (next == State::slip && c.state == State::stick) {
        c.slip_sign = c.fs > 0 ? 1 : -1;
      } else if (c.state == State::open && next == State::stick) {
        // Closing at zero normal force: the Coulomb limit is zero, so it slips in the direction
        // of its trial shear; step 2 decides whether it sticks.
        c.fs = 0.0, c.overlap = 0.0;
        c.slip_sign = -c.ks * c.shear_rate >= 0 ? 1 : -1;
        next = State::slip;
        if (c.closed_at == u)
          ++c.closings;
        else
          c.closed_at = u, c.closings = 0;
      }
      qs.change(c, next, release);
      if (std::any_of(release.begin(), release.end(), [](double x) { return x != 0.0; })) {
        qs.solve(release);
        qs.set_rates(release, 0.0);
        for (Contact& d : cs) {
          d.overlap += d.overlap_rate;
          if (QuasiStatic::shear_on(d))
            d.fs += -d.ks * d.shear_rate;
          else if (d.state == State::slip)
            d.fs = d.slip_sign * d.mu * QuasiStatic::fn(d);
        }
      }
      // The worst violation left: the most overstressed bond, else a contact in the wrong state.
      hit = nullptr;
      double worst = 1.0 + 1e-12;
      for (Contact& d : cs) {
        if (d.state != State::bonded) continue;
        const double tension = -QuasiStatic::fn(d) / d.ns, shear = std::abs(d.fs) / d.ss;
        if (std::max(tension, shear) > worst)
          worst = std::max(tension, shear), hit = &d, is_break = true;
      }
      for (Contact& d : cs) {
        if (hit) break;
        const double f = QuasiStatic::fn(d);
        is_break = false;
        if (d.state == State::open && d.overlap > 1e-15 && !(d.closed_at == u && d.closings >= 3))
          hit = &d, next = State::stick;
        else if ((d.state == State::stick || d.state == State::slip) && d.overlap < -1e-15)
          hit = &d, next = State::open;
        else if (d.state == State::stick && std::abs(d.fs) > d.mu * f * (1 + 1e-12) + 1e-12)
          hit = &d, next = State::slip;
      }
      if (!hit) break;
    }
    record();
    if (broken > 0 && curve.back().load < 0.7 * peak) break;
  }
  const double t_end = now_s();
  std::size_t ip = 0;
  for (std::size_t k = 0; k < curve.size(); ++k)
    if (curve[k].load > curve[ip].load) ip = k;
  std::size_t first_break = 0;
  while (first_break < curve.size() && curve[first_break].broken == 0) ++first_break;
  std::printf(
      "disks %zu contacts %zu unknowns %d | stiffness %.5g N/m | first break at P %.1f N, u %.5f "
      "mm | "
      "peak %.1f N at u %.5f mm (top %.1f, bottom %.1f), %zu broken | end: %zu broken, P %.1f N | "
      "%zu events, %zu solves (%.2f s), %zu up/downdates (%.2f s), %zu slip iterations | model "
      "%.2f s, "
      "factor %.2f s, loading %.2f s\n",
      model.disks.size(), cs.size(), n, curve.size() > 1 ? curve[1].load / curve[1].u : 0.0,
      first_break > 0 && first_break <= curve.size() ? curve[first_break - 1].load : 0.0,
      first_break > 0 && first_break <= curve.size() ? curve[first_break - 1].u * 1e3 : 0.0,
      curve[ip].load, curve[ip].u * 1e3, curve[ip].top, curve[ip].bottom, curve[ip].broken, broken,
      curve.back().load, events, qs.solves(), qs.solve_seconds(), qs.updowns(), qs.updown_seconds(),
      slip_iterations, t_model - t0, t_factor - t_model, t_end - t_factor);
  if (argc > 3) {
    std::FILE* out = std::fopen(argv[3], "w");
    if (!out) throw std::runtime_error(std::string("cannot write ") + argv[3]);
    std::fprintf(out, "U_mm,P_N,top_N,bottom_N,broken\n");
    for (const Record& r : curve)
      std::fprintf(out, "%.9g,%.9g,%.9g,%.9g,%zu\n", r.u * 1e3, r.load, r.top, r.bottom, r.broken);
    std::fclose(out);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quasi_static_idt: %s\n", e.what());
    return 1;
  }
}
