// The lab protocols: loading geometry, the elastic check of the IDT, the splitting crack, stage
// snapshots, the rate study, and a synthetic Superpave-C IDT at 0.5 mm ([slow]).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <fstream>
#include <sstream>

#include "mixlab/dem/errors.h"
#include "mixlab/dem/lab/failure.h"
#include "mixlab/dem/lab/protocol.h"
#include "mixlab/dem/lab/specimen_model.h"
#include "mixlab/dem/materials.h"
#include "mixlab/dem/specimen/geometry.h"
#include "mixlab/dem/specimen/gradation.h"
#include "mixlab/dem/specimen/synthetic.h"

namespace lab = mixlab::dem::lab;
namespace sp = mixlab::dem::specimen;
using mixlab::dem::Materials;
using mixlab::dem::Model;

namespace {

const std::string data = std::string(MIXLAB_SOURCE_DIR) + "/data/";

// A homogeneous matrix disk of the test's geometry at pixel size p.
sp::Raster uniform_disk(sp::Geometry g, double p) {
  const int n = sp::geometry_box_pixels(g, p);
  const auto mask = sp::geometry_mask(g, n, n);
  std::vector<sp::Phase> phases;
  for (bool in : mask) phases.push_back(in ? sp::Phase::matrix : sp::Phase::outside);
  return sp::Raster(n, n, p, phases);
}

struct Setup {
  Materials materials;
  Model model;
};

// matrix.toml at pixel p, thickness 50 mm, shear/normal bond strength ratio `ratio`, IDT strips
// with the given face (the default: flat).
Setup homogeneous_idt(double p, double ratio, double strength_scale,
                      lab::StripFace face = lab::StripFace::flat) {
  Materials m = mixlab::dem::load_materials(data + "materials/presets/matrix.toml");
  auto& mm = m.contacts[mixlab::dem::ContactType::matrix_matrix];
  mm.bond_shear = ratio * mm.bond_normal;
  m = lab::at_resolution(m, p, 0.05);
  lab::SpecimenModelOptions o;
  o.strength_scale = strength_scale;
  Model model = lab::specimen_model(uniform_disk(sp::Geometry::disk100, p), m, o);
  lab::add_loading_walls(model, lab::LabTest::idt, m, lab::idt_strip_width_m, face);
  return {m, model};
}

}  // namespace

TEST_CASE("Arc IDT strips are 12.7 mm wide and touch the specimen without overlap", "[dem]") {
  const Setup s = homogeneous_idt(2e-3, 2.0, 1.0, lab::StripFace::arc);
  REQUIRE(s.model.walls.size() == 2);
  for (const auto& w : s.model.walls) {
    REQUIRE(w.shape == mixlab::dem::Wall::Shape::arc);
    // AASHTO T 322: chord 12.7 mm on the specimen radius R = 50 mm.
    const double half = 0.5 * (w.angle_end - w.angle_begin);
    CHECK(2.0 * 0.05 * std::sin(half) == Approx(12.7e-3).epsilon(1e-9));
    // The strip's radius is the specimen's outer radius: between R and R + one pixel.
    CHECK(w.radius >= 0.05);
    CHECK(w.radius <= 0.05 + 2e-3);
    double gap = 1e9;
    for (const auto& d : s.model.disks) {
      const double a = std::atan2(d.position.y, d.position.x);
      if (a < w.angle_begin - 2 * M_PI) continue;
      const double rho = std::hypot(d.position.x, d.position.y);
      const bool in = (a >= w.angle_begin && a <= w.angle_end) ||
                      (a + 2 * M_PI >= w.angle_begin && a + 2 * M_PI <= w.angle_end);
      if (in) gap = std::min(gap, w.radius - rho - d.radius);
    }
    // Touching (gap 0 to round-off) and never overlapping.
    CHECK(gap >= -1e-12);
    CHECK(gap < 1e-6);
  }
}

TEST_CASE("Flat IDT strips seat on every disk of the pixel row under them", "[dem]") {
  // The default strip face (protocol.h StripFace): a segment 12.7 mm wide whose face lies on the
  // top (bottom) of the outermost row, so that it bears on the whole row as a lab strip bears on
  // its specimen. At 0.5 mm that row is x = -5 ... 5 mm (20 disks: a 100 mm disk's pixel rows
  // end where x^2 + (R - d/2)^2 = R^2, i.e. |x| < 4.99 mm); the arc face touches only two of them.
  for (const double p : {2e-3, 0.5e-3}) {
    CAPTURE(p);
    const Setup s = homogeneous_idt(p, 2.0, 1.0);
    REQUIRE(s.model.walls.size() == 2);
    for (const auto& w : s.model.walls) {
      REQUIRE(w.shape == mixlab::dem::Wall::Shape::segment);
      CHECK(std::abs(w.b.x - w.a.x) == Approx(12.7e-3).epsilon(1e-12));
      CHECK(w.a.y == Approx(w.b.y).epsilon(1e-12));
      const bool top = w.a.y > 0.0;
      std::size_t touching = 0, under = 0;
      double worst = 0.0;
      for (const auto& d : s.model.disks) {
        if (std::abs(d.position.x) > 6.35e-3) continue;
        const double gap =
            top ? w.a.y - (d.position.y + d.radius) : (d.position.y - d.radius) - w.a.y;
        worst = std::min(worst, gap);  // overlap is a negative gap
        ++under;
        if (std::abs(gap) < 1e-12) ++touching;
      }
      CHECK(worst >= -1e-12);
      CAPTURE(under);
      // 2 mm: the row (x = -9 ... 9 mm) spans the whole strip, whose 12.7 mm hold the disks
      // centred at +-1, +-3, +-5 mm; 0.5 mm: the 20 disks of the row.
      CHECK(touching == (p > 1e-3 ? 6u : 20u));
    }
  }
}

TEST_CASE("An elastic homogeneous IDT disk carries 2P/(pi D t) across its centre", "[dem]") {
  // Unbreakable bonds (strengths x 1e6): the disk stays elastic. Load to about 5 kN at a slow rate
  // and compare the mean bond tension across x = 0 near the centre, divided by (d t), with
  // Hondros' (1959) solution for a disk loaded over an arc of half-angle alpha,
  //   sigma_x(centre) = 2P/(pi D t) * (sin 2 alpha - alpha) / alpha,
  // which is 0.978 * 2P/(pi D t) for the 12.7 mm strip on D = 100 mm. The required tolerance is
  // 10 %: the square lattice is not isotropic (nu = 0, docs/design.md: YADE gives 95 % of the
  // isotropic value), and the pixel boundary is a staircase.
  const double p = 2e-3;
  Setup s = homogeneous_idt(p, 2.0, 1e6);
  lab::LabOptions o;
  o.velocity = 0.02;
  o.max_steps = 16000;
  o.stage_snapshots = false;
  const lab::LabResult r = lab::run_lab_test(s.model, lab::LabTest::idt, 0.1, 0.1, o);
  const double P = r.curve.back().load;
  REQUIRE(P > 1000.0);
  const double alpha = std::asin(6.35e-3 / 0.05);
  const double hondros = 2.0 * P / (M_PI * 0.1 * 0.05) * (std::sin(2 * alpha) - alpha) / alpha;
  const double sigma = lab::central_horizontal_stress(r.final_snapshot, p, 0.05, 0.25 * 0.05);
  CAPTURE(P, sigma, hondros);
  CHECK(sigma == Approx(hondros).epsilon(0.10));
  // Top and bottom platens carry the same load (quasi-static): within 2 %.
  CHECK(r.curve.back().load_top == Approx(r.curve.back().load_bottom).epsilon(0.02));
}

// Shear/normal bond strength ratio of the splitting runs. The contact bond's shear strength does
// not grow with compression, a material's does (Mohr-Coulomb), and under the strips the lattice
// fails in shear on planes under compression (docs/design.md "Known behaviour of pixel lattices").
// On arc strips at 2 mm, s/n = 3 / 5 / 8 crush under the strips (peaks 4.02 / 5.08 / 7.90 kN) and
// s/n = 10 and 15 split at the same 8.49 kN, i.e. the shear strength no longer matters; the flat
// strips (the default) split at s/n = 10 too, at 8.43 kN (docs/lab.md "Splitting"). Quasi-brittle
// materials have compressive/tensile strength ratios of 7 to 13 (seed table 3.2), so 10 is within
// the material's range, not a tuning knob.
constexpr double split_ratio = 10.0;

// The tensile strength of a square lattice: across the loaded diameter one horizontal bond per row
// of height d (the pixel) carries sigma_x * d * t, so the bonds break at sigma_x = n_bond / (d t)
// (the same per-bond stress as central_horizontal_stress, docs/design.md "Units and conventions").
// The IDT's first break is at the centre, where sigma_x = 2P/(pi D t) * (sin 2a - a)/a (Hondros
// 1959, 0.978 for the 12.7 mm strip), so the reported strength 2P/(pi D t) should be n_bond / (d t)
// / 0.978.
double lattice_tensile_strength(const Setup& s, double p) {
  return s.materials.contacts[mixlab::dem::ContactType::matrix_matrix].bond_normal / (p * 0.05);
}

TEST_CASE("A homogeneous IDT disk splits along the loaded diameter", "[dem]") {
  const double p = 2e-3;
  Setup s = homogeneous_idt(p, split_ratio, 1.0);
  lab::LabOptions o;
  o.velocity = 0.1;  // converged to 0.9 % (rate test below)
  const lab::LabResult r = lab::run_lab_test(s.model, lab::LabTest::idt, 0.1, 0.1, o);
  REQUIRE(r.outcome == lab::Outcome::post_peak_drop);
  REQUIRE(r.failure_at_peak.has_value());
  // The breaks up to the peak (Case I snapshot) are where the failure started; after it the
  // halves are crushed by the strips and wedges form beside them, as in a lab IDT.
  const auto& f = *r.failure_at_peak;
  CAPTURE(f.all.total(), f.all.tension, f.all.shear, f.all.separated, f.axial_band.total(),
          f.near_platens.total(), f.central.total(), r.peak_load, r.strength);
  CHECK(f.pattern == lab::FailurePattern::axial_split);
  CHECK(f.all.total() >= 10);
  // The band |x| < R/10 is 13 % of the disk's area; a split puts nearly all breaks in it.
  CHECK(static_cast<double>(f.axial_band.total()) >= 0.8 * static_cast<double>(f.all.total()));
  CHECK(f.near_platens.total() == 0);
  // Broken in tension: a bond that breaks in tension leaves its disks apart, so the snapshot, which
  // lists touching contacts only, counts it as separated; a shear break under compression stays
  // listed as shear while the disks touch. None may be shear.
  CHECK(f.all.shear == 0);
  // Strength: within 10 % of n_bond/(d t)/0.978, the required tolerance for the lattice's elastic
  // centre stress (the elastic test above: the lattice is not isotropic, nu = 0).
  const double expected = lattice_tensile_strength(s, p) / 0.978;
  CHECK(r.strength == Approx(expected).epsilon(0.10));
}

TEST_CASE("The three load stages are snapshot at their steps by a deterministic re-run", "[dem]") {
  Setup s = homogeneous_idt(2e-3, 3.0, 1.0);
  lab::LabOptions o;
  o.velocity = 0.1;
  const lab::LabResult r = lab::run_lab_test(s.model, lab::LabTest::idt, 0.1, 0.1, o);
  REQUIRE(r.outcome == lab::Outcome::post_peak_drop);
  REQUIRE(r.peak_load > 2000.0);
  REQUIRE(r.stages.size() == 3);
  CHECK(r.stages[0].stage == lab::LoadStage::case_I_peak);
  CHECK(r.stages[0].load == r.peak_load);  // the re-run reproduces the first run's bits
  CHECK(r.stages[1].stage == lab::LoadStage::case_II_half_peak);
  CHECK(r.stages[1].load >= 0.5 * r.peak_load);
  CHECK(r.stages[1].step < r.stages[0].step);
  CHECK(r.stages[2].stage == lab::LoadStage::case_III_2kN);
  CHECK(r.stages[2].load >= 2000.0);
  // The first recorded point at or above the level: the point before it is below.
  for (const auto& st : r.stages) {
    CHECK(st.snapshot.step == st.step);
  }
  CHECK(r.strength == Approx(2.0 * r.peak_load / (M_PI * 0.1 * 0.05)));
}

TEST_CASE("The stage re-run's progress reports the platen closure of the replayed loading",
          "[dem]") {
  Setup s = homogeneous_idt(2e-3, 3.0, 1.0);
  lab::LabOptions o;
  o.velocity = 0.1;
  double rerun_closure = 0.0;
  std::size_t rerun_reports = 0;
  o.progress = [&](const lab::Progress& p) {
    if (!p.rerun) return;
    ++rerun_reports;
    rerun_closure = std::max(rerun_closure, p.displacement);
  };
  const lab::LabResult r = lab::run_lab_test(s.model, lab::LabTest::idt, 0.1, 0.1, o);
  REQUIRE(r.stages.size() == 3);
  REQUIRE(rerun_reports > 0);
  // The re-run ends at the peak's step on the loading run's path, so its last closure is the
  // loading run's displacement at the peak.
  CHECK(rerun_closure == Approx(r.displacement_at_peak).epsilon(1e-12));
}

TEST_CASE(
    "The platen schedule is fast until a break, slow for quiet_steps after each break, then "
    "fast again",
    "[dem]") {
  // LabOptions::fast_velocity: the rule of PlatenSchedule, record by record (steps 20 apart).
  lab::LabOptions o;
  o.velocity = 0.00625;
  o.fast_velocity = 0.05;
  o.quiet_steps = 60;
  lab::PlatenSchedule s(o);
  auto at = [](std::size_t step, std::size_t broken_mm) {
    lab::LoadPoint p;
    p.step = step;
    p.broken = {0, broken_mm, 0};
    return p;
  };
  CHECK(s.next(at(0, 0)) == 0.05);  // no break yet
  CHECK(s.next(at(20, 0)) == 0.05);
  CHECK(s.next(at(40, 2)) == 0.00625);   // a break shows at step 40
  CHECK(s.next(at(60, 2)) == 0.00625);   // 20 steps since it
  CHECK(s.next(at(80, 2)) == 0.00625);   // 40
  CHECK(s.next(at(100, 2)) == 0.05);     // 60 = quiet_steps without a break
  CHECK(s.next(at(120, 3)) == 0.00625);  // the next break restarts the count
  CHECK(s.next(at(180, 3)) == 0.05);
  // Off (fast_velocity 0): always the velocity, breaks or not.
  lab::PlatenSchedule off(lab::LabOptions{});
  CHECK(off.next(at(0, 0)) == lab::LabOptions{}.velocity);
  CHECK(off.next(at(20, 5)) == lab::LabOptions{}.velocity);
}

TEST_CASE("A quiet-interval IDT records both platen speeds and its stage re-run replays them",
          "[dem]") {
  // The re-run of the stages throws LabError unless it reproduces the first run's loads bit for
  // bit, which it can only do by moving the platen at the same speeds on the same steps.
  Setup s = homogeneous_idt(2e-3, 3.0, 1.0);
  lab::LabOptions o;
  o.velocity = 0.05;
  o.fast_velocity = 0.2;
  o.quiet_steps = 200;
  const lab::LabResult r = lab::run_lab_test(s.model, lab::LabTest::idt, 0.1, 0.1, o);
  REQUIRE(r.outcome == lab::Outcome::post_peak_drop);
  REQUIRE(r.stages.size() == 3);
  CHECK(r.stages[0].load == r.peak_load);
  std::size_t fast = 0, slow = 0;
  for (std::size_t k = 1; k < r.curve.size(); ++k) {
    const double v = r.curve[k].velocity;
    REQUIRE((v == 0.05 || v == 0.2));
    (v == 0.2 ? fast : slow) += 1;
    // The interval after a record that shows a new break is slow.
    const auto total = [&](std::size_t i) {
      return r.curve[i].broken[0] + r.curve[i].broken[1] + r.curve[i].broken[2];
    };
    if (k >= 2 && total(k - 1) != total(k - 2)) CHECK(v == 0.05);
    if (total(k - 1) == 0) CHECK(v == 0.2);
  }
  CHECK(fast > 0);
  CHECK(slow > 0);
  // The platen has closed by the sum of speed x interval.
  double closed = 0.0;
  for (std::size_t k = 1; k < r.curve.size(); ++k)
    closed += r.curve[k].velocity * (r.curve[k].time - r.curve[k - 1].time);
  CHECK(r.curve.back().displacement == Approx(closed).epsilon(1e-9));
}

TEST_CASE("The peak load converges as the loading rate falls", "[dem]") {
  // Seed figure 3.2 on the splitting disk above (2 mm, s/n = 10, flat strips). Measured with
  // `mixlab lab idt --specimen uniform:pixel_mm=2,phase=matrix --materials <matrix.toml with
  // bond_shear_N = 250> --rate-study 400,200,100,50,25`: 10.89, 9.63, 8.43, 8.36, 8.28 kN (changes
  // 13.1, 14.2, 0.9, 0.9 %; docs/lab.md). The peak must fall monotonically as the velocity halves,
  // and the last halving (100 -> 50 mm/s) must change it by less than 3 % and by less than the
  // largest earlier change: the curve flattens at the slow end. (A strictly shrinking change at
  // every halving is not required: one dynamic run's peak carries about a percent of noise.)
  // The runs stop at a 10 % drop (stop_fraction 0.9), so each peak is the split's: past the split
  // the strips crush into the halves and that re-rise can pass the split load under a
  // rounding-level change (100 mm/s x (1 + 1e-9) peaks at 8.75 kN, 22 % platen imbalance, when
  // run to 70 %; docs/lab.md "Path scatter at one rate"). On these four rates the split is the
  // maximum of the 70 % run too (the same four peaks, measured).
  Setup s = homogeneous_idt(2e-3, split_ratio, 1.0);
  Model bare = s.model;
  bare.walls.clear();
  lab::LabOptions o;
  o.stop_fraction = 0.9;
  const auto pts =
      lab::rate_study(bare, s.materials, lab::LabTest::idt, 0.1, 0.1, {0.4, 0.2, 0.1, 0.05}, o);
  REQUIRE(pts.size() == 4);
  for (const auto& p : pts) REQUIRE(p.outcome == lab::Outcome::post_peak_drop);
  CAPTURE(pts[0].peak_load, pts[1].peak_load, pts[2].peak_load, pts[3].peak_load);
  double largest_earlier = 0.0, last_change = 1.0;
  for (std::size_t k = 1; k < pts.size(); ++k) {
    CHECK(pts[k].peak_load < pts[k - 1].peak_load);
    const double change = (pts[k - 1].peak_load - pts[k].peak_load) / pts[k].peak_load;
    if (k + 1 < pts.size()) largest_earlier = std::max(largest_earlier, change);
    last_change = change;
  }
  CHECK(last_change < 0.03);
  CHECK(last_change < largest_earlier);
}

TEST_CASE("A ninth-digit change of the velocity moves the split peak by less than half a percent",
          "[dem]") {
  // The same splitting disk at 100 mm/s and 100 x (1 + 1e-9) mm/s, each stopped at a 10 % drop
  // from its peak (stop_fraction 0.9, confirmed over 10 records), so the peak is the split's.
  // Measured (`mixlab lab idt --specimen uniform:pixel_mm=2,phase=matrix --materials <matrix.toml
  // with bond_shear_N = 250> --velocity-mm-s V --stop-fraction 0.9 --threads 1`):
  // 8431.6 and 8436.2 N (+0.05 %). The 0.5 % band is ten times that gap and well inside the
  // +3.8 % by which the two runs' maxima differ when they run on to 70 % (the second's is then the
  // crushing re-rise after the split). Both must have dropped past their peaks.
  const Setup s = homogeneous_idt(2e-3, split_ratio, 1.0);
  lab::LabOptions a, b;
  a.velocity = 0.1;
  b.velocity = 0.1 * (1.0 + 1e-9);
  a.stop_fraction = b.stop_fraction = 0.9;
  // The 10 records alone, not a quarter of the loading as well: longer, the run goes on into the
  // crushing re-rise, whose maximum is the second run's peak.
  a.confirm_fraction = b.confirm_fraction = 0.0;
  a.stage_snapshots = b.stage_snapshots = false;
  const lab::LabResult ra = lab::run_lab_test(s.model, lab::LabTest::idt, 0.1, 0.1, a);
  const lab::LabResult rb = lab::run_lab_test(s.model, lab::LabTest::idt, 0.1, 0.1, b);
  REQUIRE(ra.outcome == lab::Outcome::post_peak_drop);
  REQUIRE(rb.outcome == lab::Outcome::post_peak_drop);
  CAPTURE(ra.peak_load, rb.peak_load, ra.steps, rb.steps);
  CHECK(rb.peak_load == Approx(ra.peak_load).epsilon(0.005));
  // The split itself: 8431.6 N measured; 2 % is the rate test's convergence band (the 50 mm/s
  // split is 0.9 % lower).
  CHECK(ra.peak_load == Approx(8431.6).epsilon(0.02));
}

TEST_CASE("Bonds s times stronger loaded at v peak near s times the plain bonds at v/s", "[dem]") {
  // The force laws are homogeneous of degree 1 in (displacement, force): the linear springs, the
  // bond strengths, Coulomb friction and local damping (alpha |F|). Scale every bond strength by s
  // and the run at v is, to first order in the displacements, s times the plain run at v/s, step
  // for step: "does the peak scale with the bonds at this rate?" is a rate-study point at v/s, not
  // a separate check (docs/lab.md "Stronger bonds are a slower rate"). Not exactly: the positions
  // are not scaled, only the displacements, so contact normals and overlaps differ at second order
  // (displacement / radius), and once bonds break that difference moves the order of the breaks.
  // Measured on the splitting disk of the rate test above, s = 2 at 0.4 m/s against 0.2 m/s
  // (`mixlab lab idt --specimen uniform:pixel_mm=2,phase=matrix --threads 1` with matrix.toml's MM
  // bonds 50 / 500 N at 400 mm/s and 25 / 250 N at 200 mm/s): loads within 0.15 % of
  // s x at every record from step 400 to the first break (both at step 2400), peaks 18.82 kN
  // against 2 x 9.627 = 19.25 kN (-2.3 %). The assertions allow 0.3 % and 5 %: twice the measured
  // gaps, and the peak band still excludes 2 x the 0.4 m/s peak (2 x 10.89 kN, 13 % above), what a
  // peak that merely scaled with the bonds at one rate would give.
  const double s = 2.0, v = 0.4;
  Setup strong = homogeneous_idt(2e-3, split_ratio, s);
  Setup plain = homogeneous_idt(2e-3, split_ratio, 1.0);
  lab::LabOptions fast, slow;
  fast.velocity = v;
  slow.velocity = v / s;
  const lab::LabResult a = lab::run_lab_test(strong.model, lab::LabTest::idt, 0.1, 0.1, fast);
  const lab::LabResult b = lab::run_lab_test(plain.model, lab::LabTest::idt, 0.1, 0.1, slow);
  REQUIRE(a.outcome == lab::Outcome::post_peak_drop);
  REQUIRE(b.outcome == lab::Outcome::post_peak_drop);
  // The same time step: it follows the stiffnesses and masses, not the strengths.
  REQUIRE(a.time_step == b.time_step);
  std::size_t elastic_records = 0;
  for (std::size_t k = 0; k < std::min(a.curve.size(), b.curve.size()); ++k) {
    const lab::LoadPoint &pa = a.curve[k], &pb = b.curve[k];
    REQUIRE(pa.step == pb.step);
    const bool intact = pa.broken[1] == 0 && pb.broken[1] == 0;  // MM, the only type here
    if (!intact) break;
    if (pa.step < 400) continue;  // the start-up transient of the platen
    CAPTURE(pa.step, pa.load, pb.load);
    CHECK(pa.displacement == Approx(s * pb.displacement).epsilon(1e-9));
    CHECK(pa.load == Approx(s * pb.load).epsilon(3e-3));
    ++elastic_records;
  }
  CHECK(elastic_records >= 50);
  CAPTURE(a.peak_load, b.peak_load);
  CHECK(a.peak_load == Approx(s * b.peak_load).epsilon(0.05));
}

namespace {

// A rate study as lab::rate_study returns it, from (mm/s, N) pairs; every point past its peak.
std::vector<lab::RatePoint> rate_points(
    const std::vector<std::pair<double, double>>& mm_s_and_peak) {
  std::vector<lab::RatePoint> pts;
  for (const auto& [v, peak] : mm_s_and_peak) {
    lab::RatePoint p;
    p.velocity = v * 1e-3;
    p.peak_load = peak;
    p.outcome = lab::Outcome::post_peak_drop;
    pts.push_back(p);
  }
  return pts;
}

}  // namespace

TEST_CASE("A rate study that stops one halving below a plateau reports no converged velocity",
          "[dem]") {
  // The 0.5 mm Superpave-C preset calibrated at 6.25 mm/s, on the bench's specimen (docs/lab.md
  // "Rate studies"; `mixlab lab idt --specimen
  // synthetic:gradation=data/gradations/superpave-c.csv,pixel_mm=0.5, seed=7 --materials
  // data/materials/presets/mixture-hard_limestone-Superpave-C-0.5mm-at-6.25mms.toml
  // --rate-study 12.5,6.25,3.125,1.5625`, then 0.78125): peaks in N.
  const auto first_three = rate_points({{12.5, 6345.4}, {6.25, 6528.9}, {3.125, 6605.3}});
  // 6.25 mm/s is within 1.2 % of 3.125 mm/s, which alone made 6.25 mm/s look converged; with one
  // slower point it is not enough.
  CHECK(lab::read_rate_study(first_three).converged_velocity == 0.0);
  lab::RateReadingOptions one;
  one.min_slower = 1;
  CHECK(lab::read_rate_study(first_three, one).converged_velocity == Approx(6.25e-3));
  // With the two slower rates, 1.5625 mm/s is 4.4 % below 6.25 mm/s, and only 1.5625 mm/s agrees
  // with what is below it (-0.11 %), by one point: still none with two required.
  const auto all = rate_points(
      {{12.5, 6345.4}, {6.25, 6528.9}, {3.125, 6605.3}, {1.5625, 6243.1}, {0.78125, 6236.0}});
  CHECK(lab::read_rate_study(all).converged_velocity == 0.0);
  const lab::RateReading r1 = lab::read_rate_study(all, one);
  CHECK(r1.converged_velocity == Approx(1.5625e-3));
  CHECK(r1.slower_points == 1);
  CHECK(r1.spread_below == Approx(1.0 - 6236.0 / 6243.1));
}

TEST_CASE("A rate study reads the fastest velocity that every slower one matches within 2 %",
          "[dem]") {
  // The shipped 2 mm Superpave-C preset on seed 7, flat strips (docs/lab.md rate table, kN at
  // 50-6.25 mm/s; 6564.2, 6559.6 and 6542.8 N at 3.125, 1.5625 and 0.78125 mm/s).
  // 6.25 mm/s is 3.0 % below 3.125 mm/s; 3.125 mm/s has two slower points within 0.33 %.
  auto pts = rate_points({{50, 8630},
                          {25, 6610},
                          {12.5, 6550},
                          {6.25, 6370},
                          {3.125, 6564.2},
                          {1.5625, 6559.6},
                          {0.78125, 6542.8}});
  const lab::RateReading r = lab::read_rate_study(pts);
  CHECK(r.converged_velocity == Approx(3.125e-3));
  CHECK(r.slower_points == 2);
  CHECK(r.spread_below == Approx(1.0 - 6542.8 / 6564.2));
  CHECK(r.usable_points == 7);
  // The order given does not matter.
  std::reverse(pts.begin(), pts.end());
  std::swap(pts[1], pts[4]);
  CHECK(lab::read_rate_study(pts).converged_velocity == Approx(3.125e-3));
  // A point that stopped at max_steps has no peak: it neither agrees nor disagrees.
  auto stopped = rate_points({{3.125, 6564.2}, {1.5625, 6559.6}, {0.78125, 1000.0}});
  stopped[2].outcome = lab::Outcome::max_steps;
  const lab::RateReading rs = lab::read_rate_study(stopped);
  CHECK(rs.usable_points == 2);
  CHECK(rs.converged_velocity == 0.0);
  // A tighter tolerance than the 0.33 % spread moves the reading to none.
  lab::RateReadingOptions tight;
  tight.tolerance = 0.003;
  CHECK(lab::read_rate_study(rate_points({{3.125, 6564.2}, {1.5625, 6559.6}, {0.78125, 6542.8}}),
                             tight)
            .converged_velocity == 0.0);
}

TEST_CASE("Reading a rate study with a non-positive tolerance or velocity is an input error",
          "[dem]") {
  lab::RateReadingOptions zero;
  zero.tolerance = 0.0;
  CHECK_THROWS_AS(lab::read_rate_study(rate_points({{1.0, 1.0}}), zero),
                  mixlab::dem::DemInputError);
  CHECK_THROWS_AS(lab::read_rate_study(rate_points({{0.0, 1.0}})), mixlab::dem::DemInputError);
}

namespace {

// The homogeneous 50 mm Brazilian disk at 2 mm of `mixlab lab brazilian --specimen
// uniform:pixel_mm=2,phase=matrix --materials data/materials/presets/mixture-hard_limestone.toml`
// (its 0.5 mm forces converted to 2 mm, as the command does), run at v (m/s) without stages.
struct BrazilianRun {
  Setup setup;
  lab::LabOptions options;
  lab::LabResult result;
};
BrazilianRun homogeneous_brazilian(double v) {
  const double p = 2e-3;
  Materials m = mixlab::dem::load_materials(data + "materials/presets/mixture-hard_limestone.toml");
  m = lab::at_resolution(m, p, 0.05);
  Model model = lab::specimen_model(uniform_disk(sp::Geometry::disk50, p), m, {});
  lab::add_loading_walls(model, lab::LabTest::brazilian, m);
  lab::LabOptions o;
  o.velocity = v;
  o.stage_snapshots = false;
  lab::LabResult r = lab::run_lab_test(model, lab::LabTest::brazilian, 0.05, 0.05, o);
  return {{m, std::move(model)}, o, std::move(r)};
}

// That run (which must reach its post-peak drop) and its hold check at 95 % for 20 000 steps.
struct HeldRun {
  BrazilianRun run;
  lab::HoldOptions hold;
  lab::HoldCheck check;
};
HeldRun held_at_95(double v) {
  BrazilianRun b = homogeneous_brazilian(v);
  REQUIRE(b.result.outcome == lab::Outcome::post_peak_drop);
  lab::HoldOptions h;
  h.steps = 20000;
  lab::HoldCheck c = lab::hold_check(b.setup.model, b.result, b.options, h);
  return {std::move(b), h, std::move(c)};
}

}  // namespace

TEST_CASE("A hold check at 95 % of a Brazilian peak loaded too fast splits the held disk",
          "[dem]") {
  // At 50 mm/s this disk peaks at 13.76 kN, at 12.5 mm/s at 12.86 kN (the CLI command above):
  // the fast run's platen is ahead of the disk. Stopped at 95 % of that peak, the
  // crack that was running keeps running at the standing platen, and the disk splits (measured:
  // the load falls to 0, 214 bonds break, within 20 000 steps), while the 12.5 mm/s run's held
  // disk keeps its load (next test). A split is the unambiguous outcome the check must report.
  const HeldRun held = held_at_95(0.05);
  const lab::HoldCheck& c = held.check;
  CHECK_FALSE(c.holds);
  CHECK(c.change < -0.5);
  CHECK(c.broken_during > 0);
  CHECK(c.min_load <= c.end.load);
  CHECK(c.end.step - c.start.step == held.hold.steps);
}

TEST_CASE(
    "A hold check at 95 % of a Brazilian peak loaded slowly keeps the load and starts at "
    "the loading run's own record",
    "[dem]") {
  // 12.5 mm/s, held 20 000 steps: the load changed by -0.01 % with no bond broken (measured with
  // the CLI command above). The hold tolerance is 2 %; the assertion allows 0.5 %, a quarter of
  // it, and no break.
  const HeldRun held = held_at_95(0.0125);
  const BrazilianRun& b = held.run;
  const lab::HoldCheck& c = held.check;
  CHECK(c.holds);
  CHECK(std::abs(c.change) < 0.005);
  CHECK(c.broken_during == 0);
  // The replay reaches the first record at or above 95 % of the peak, with the first run's bits.
  const auto& curve = b.result.curve;
  std::size_t k = 0;
  while (curve[k].load < 0.95 * b.result.peak_load) ++k;
  CHECK(c.start.step == curve[k].step);
  CHECK(c.start.load == curve[k].load);
  CHECK(c.curve.front().step == c.start.step);
  CHECK(c.curve.size() == 1 + held.hold.steps / b.options.record_every);
  // Bad hold options are input errors naming the field.
  for (double f : {0.0, 1.5}) {
    lab::HoldOptions bad;
    bad.fraction = f;
    CHECK_THROWS_WITH(lab::hold_check(b.setup.model, b.result, b.options, bad),
                      Catch::Contains("fraction"));
  }
  lab::HoldOptions none;
  none.steps = 0;
  CHECK_THROWS_WITH(lab::hold_check(b.setup.model, b.result, b.options, none),
                    Catch::Contains("steps"));
}

TEST_CASE("Bad lab options and geometry are input errors naming the option", "[dem]") {
  Setup s = homogeneous_idt(4e-3, 2.0, 1.0);
  lab::LabOptions o;
  o.velocity = -1.0;
  CHECK_THROWS_WITH(lab::run_lab_test(s.model, lab::LabTest::idt, 0.1, 0.1, o),
                    Catch::Contains("velocity"));
  o.velocity = 0.1;
  o.stop_fraction = 1.5;
  CHECK_THROWS_WITH(lab::run_lab_test(s.model, lab::LabTest::idt, 0.1, 0.1, o),
                    Catch::Contains("stop_fraction"));
  o.stop_fraction = 0.7;
  o.fast_velocity = 0.05;  // not above the velocity
  CHECK_THROWS_WITH(lab::run_lab_test(s.model, lab::LabTest::idt, 0.1, 0.1, o),
                    Catch::Contains("fast_velocity"));
  o.fast_velocity = 0.2;
  o.quiet_steps = 0;
  CHECK_THROWS_WITH(lab::run_lab_test(s.model, lab::LabTest::idt, 0.1, 0.1, o),
                    Catch::Contains("quiet_steps"));
  o.fast_velocity = 0.0;
  o.quiet_steps = 1000;
  o.max_displacement = -1e-3;
  CHECK_THROWS_WITH(lab::run_lab_test(s.model, lab::LabTest::idt, 0.1, 0.1, o),
                    Catch::Contains("max_displacement"));
  o.max_displacement = 0.0;
  Model m = s.model;
  m.walls.clear();
  CHECK_THROWS_WITH(lab::add_loading_walls(m, lab::LabTest::idt, s.materials, 0.5),
                    Catch::Contains("strip width"));
  CHECK_THROWS_AS(lab::parse_lab_test("triaxial"), mixlab::dem::DemInputError);
}

// The lattice of `mixlab dem ucs` (lattice.toml as given, t = 1 m: Kn/t = 1e8 Pa), 10 x 10 disks of
// 1 mm between the UCS platens, loaded to 2 % of its height: a perfect lattice does not fail
// (nu = 0), so the displacement stop, not the stop rule, ends it.
TEST_CASE("A UCS with max_displacement ends at the first record past it and only there", "[dem]") {
  const Materials m = mixlab::dem::load_materials(data + "materials/lattice.toml");
  lab::SpecimenModelOptions mo;
  mo.thickness_m = 1.0;
  Model model = lab::specimen_model(lab::uniform_raster(10, 10, 1e-3), m, mo);
  lab::add_loading_walls(model, lab::LabTest::ucs, m);
  lab::LabOptions o;
  o.velocity = 0.02;
  o.stage_snapshots = false;
  o.max_displacement = 0.02 * 10e-3;
  const lab::LabResult r = lab::run_lab_test(model, lab::LabTest::ucs, 10e-3, 10e-3, o);
  CHECK(r.outcome == lab::Outcome::max_displacement);
  CHECK(lab::to_string(r.outcome) == "max_displacement");
  REQUIRE(r.curve.size() >= 2);
  CHECK(r.curve.back().displacement >= o.max_displacement);
  CHECK(r.curve[r.curve.size() - 2].displacement < o.max_displacement);
  CHECK(r.curve.back().broken == std::array<std::size_t, 3>{0, 0, 0});
  // E = Kn/t to the engine's 0.5 % (tests/dem/engine/test_analytic.cpp).
  CHECK(r.modulus == Approx(1e8).epsilon(0.005));
  // Without the stop, the same steps to there: the option ends the run and changes nothing else.
  lab::LabOptions off = o;
  off.max_displacement = 0.0;
  off.max_steps = r.steps;
  const lab::LabResult same = lab::run_lab_test(model, lab::LabTest::ucs, 10e-3, 10e-3, off);
  CHECK(same.outcome == lab::Outcome::max_steps);
  REQUIRE(same.curve.size() == r.curve.size());
  CHECK(same.curve.back().load == r.curve.back().load);
  CHECK(same.modulus == r.modulus);
}

// The reference specimen: synthetic Superpave-C 100 mm disk (seed 7) at pixel p with a calibrated
// hard-limestone mixture preset (converted to p by at_resolution when calibrated at another pixel
// size), flat strips.
struct MixtureSetup {
  Materials materials;
  Model model;  // without walls
};

MixtureSetup superpave_c(double p,
                         const std::string& preset = "mixture-hard_limestone-Superpave-C.toml") {
  std::ifstream in(data + "gradations/superpave-c.csv");
  std::string line;
  std::getline(in, line);  // header: sieve_mm,percent_passing
  std::vector<double> s_m, pp;
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    if (comma == std::string::npos) continue;
    s_m.push_back(std::stod(line.substr(0, comma)) * 1e-3);
    pp.push_back(std::stod(line.substr(comma + 1)));
  }
  sp::SynthesisOptions so;
  so.pixel_size_m = p;
  std::mt19937_64 engine(7);
  const auto syn = sp::synthesize_specimen(sp::Gradation(s_m, pp), so, engine);
  Materials m = mixlab::dem::load_materials(data + "materials/presets/" + preset);
  m = lab::at_resolution(m, p, 0.05);
  return {m, lab::specimen_model(syn.raster, m)};
}

// The IDT peaks of a Superpave-C setup at the mixture presets' calibration rate, 3.125 mm/s, and
// at half of it, both past their peak and quasi-static (the two platens within 5 % at the peak).
std::vector<lab::RatePoint> idt_at_calibration_rate_and_half(const MixtureSetup& s,
                                                             std::size_t max_steps) {
  lab::LabOptions o;
  o.max_steps = max_steps;
  const auto pts =
      lab::rate_study(s.model, s.materials, lab::LabTest::idt, 0.1, 0.1, {0.003125, 0.0015625}, o);
  REQUIRE(pts.size() == 2);
  for (const auto& p : pts) {
    CAPTURE(p.velocity, p.peak_load, p.imbalance_at_peak);
    REQUIRE(p.outcome == lab::Outcome::post_peak_drop);
    CHECK(p.imbalance_at_peak < 0.05);
  }
  return pts;
}

// The same on seed 7 at 1 mm with a 1 mm mixture preset; `mineral_grains` says whether its
// aggregate must carry a [mineral_grains] table.
std::vector<lab::RatePoint> idt_at_half_rate_1mm(const std::string& preset,
                                                 bool mineral_grains = true) {
  const MixtureSetup s = superpave_c(1e-3, preset);
  REQUIRE(s.materials.mineral_grains.has_value() == mineral_grains);
  return idt_at_calibration_rate_and_half(s, 3000000);
}

TEST_CASE("The 2 mm Superpave-C IDT peak converges as the loading rate falls", "[dem][slow]") {
  // The rate at which the mixture preset is calibrated (docs/calibration.md) must be one at which
  // the peak has converged. Measured with `mixlab lab idt --specimen synthetic:gradation=
  // data/gradations/superpave-c.csv,pixel_mm=2,seed=7 --materials data/materials/presets/
  // mixture-hard_limestone-Superpave-C.toml --rate-study 50,25,12.5,6.25,3.125,1.5625`
  // (docs/lab.md "Rate studies"): the peak falls steeply down to 12.5 mm/s, then rises by
  // about 7 % to a plateau at 3.125 mm/s. Below 12.5 mm/s the two platens carry the same load
  // (quasi-static) and what is left is which bond starts the final cascade. Asserted on the slow
  // end: the two platens within 5 % of each other at the peak (at 50 mm/s they differ by 15-40 %
  // after the first breaks), and the last halving (3.125 -> 1.5625 mm/s) changes the peak by less
  // than 2 %, the calibration's tolerance.
  const auto pts = idt_at_calibration_rate_and_half(superpave_c(2e-3), 400000);
  CHECK(std::abs(pts[1].peak_load / pts[0].peak_load - 1.0) < 0.02);
}

TEST_CASE(
    "The 1 mm hard limestone Superpave-C preset gives its recorded IDT strength at a rate "
    "where the peak has converged",
    "[dem][slow]") {
  // data/materials/presets/mixture-hard_limestone-Superpave-C-1mm.toml was calibrated
  // at 3.125 mm/s on this specimen (seed 7, 1 mm, flat strips, no voids) on the 1 mm hard
  // limestone aggregate; its comments record 822.099 kPa (six digits, hence 1e-5), within 2 % of
  // table 3.3's 827 kPa. `mixlab lab idt ... --rate-study 6.25,3.125,1.5625` gave 6.4264 /
  // 6.4568 / 6.4009 kN (docs/calibration.md), so halving the calibration rate moves the peak by
  // -0.9 %, inside the calibration's 2 %. Slower rates scatter about a mean 1.3 % below 3.125
  // mm/s's peak: 6.2913-6.4284 kN over six runs at 0.390625-1.5625 mm/s, three of them velocities
  // changed in their ninth digit (docs/calibration.md). About 2 min.
  const auto pts = idt_at_half_rate_1mm("mixture-hard_limestone-Superpave-C-1mm.toml", false);
  CHECK(pts[0].strength == Approx(822.099e3).epsilon(1e-5));
  CHECK(std::abs(pts[0].strength / 827e3 - 1.0) < 0.02);
  CHECK(std::abs(pts[1].peak_load / pts[0].peak_load - 1.0) < 0.02);
}

TEST_CASE(
    "The 1 mm granite Superpave-C preset gives its recorded IDT strength at a rate where the "
    "peak has converged",
    "[dem][slow]") {
  // data/materials/presets/mixture-granite-Superpave-C-1mm.toml was calibrated at 3.125 mm/s on
  // this specimen (seed 7, 1 mm, flat strips); its comments record 814.206 kPa (six digits, hence
  // 1e-5), within 2 % of table 3.3's 800 kPa. `mixlab lab idt ... --rate-study 6.25,3.125,1.5625`
  // gave 813.9 / 814.2 / 825.8 kPa (docs/calibration.md), so halving the calibration rate moves
  // the peak by +1.4 %, inside the 2 % the calibration allows. About 3 min.
  const auto pts = idt_at_half_rate_1mm("mixture-granite-Superpave-C-1mm.toml");
  CHECK(pts[0].strength == Approx(814.206e3).epsilon(1e-5));
  CHECK(std::abs(pts[0].strength / 800e3 - 1.0) < 0.02);
  CHECK(std::abs(pts[1].peak_load / pts[0].peak_load - 1.0) < 0.02);
}

TEST_CASE("The 1 mm soft limestone Superpave-C preset gives its recorded IDT strength on seed 7",
          "[dem][slow]") {
  // data/materials/presets/mixture-soft_limestone-Superpave-C-1mm.toml was calibrated at
  // 3.125 mm/s on the mean of specimens 7-9 (851.283 kPa, -1.24 % against table 3.3's 862); its
  // comments record seed 7's strength as 766.257 kPa (six digits, hence 1e-5). The halving of the
  // rate is run (past the peak, quasi-static) but not held to 2 %: `mixlab lab idt ...
  // --rate-study 6.25,3.125,1.5625` gave 844.8 / 766.3 / 784.1 kPa, +2.3 % at the halving, on a
  // specimen whose peak moved by 7.7 % for a 0.1 % change of the bond factor during the
  // single-specimen calibration (docs/calibration.md). About 4 min.
  const auto pts = idt_at_half_rate_1mm("mixture-soft_limestone-Superpave-C-1mm.toml");
  CHECK(pts[0].strength == Approx(766.257e3).epsilon(1e-5));
  CHECK(pts[1].strength == Approx(784.141e3).epsilon(1e-5));  // the rate study's 1.5625 mm/s row
}

// The bench's IDT (apps/cmd_lab_bench.cpp): the 0.5 mm specimen of seed 7 with the preset
// calibrated at 0.5 mm (or another), with its flat strips.
Model bench_idt_model(const std::string& preset = "mixture-hard_limestone-Superpave-C-0.5mm.toml") {
  MixtureSetup s = superpave_c(0.5e-3, preset);
  lab::add_loading_walls(s.model, lab::LabTest::idt, s.materials);
  return s.model;
}

TEST_CASE(
    "A synthetic Superpave-C IDT at 0.5 mm runs past its peak with its stage snapshots, at a "
    "rate where its peak scales with the bond strengths",
    "[dem][slow]") {
  // The bench's specimen with the preset for 0.5 mm, at the bench's default velocity
  // (apps/cmd_lab_bench.cpp), 0.78125 mm/s. The preset's comments record 826.367 kPa there (six
  // digits, hence 1e-5), within 2 % of table 3.3's 827 kPa; the two platens within 5 % at the peak
  // (0.5 % measured). The quasi-static check (docs/lab.md "Rate studies"): its MM and
  // AM bonds are the 6.25 mm/s preset's x 1.0415667, and at fixed stiffness a quasi-static peak
  // scales with them. The 6.25 mm/s preset at this rate: 6236.03 N (`mixlab lab idt ...
  // --materials data/materials/presets/mixture-hard_limestone-Superpave-C-0.5mm-at-6.25mms.toml
  // --velocity-mm-s 0.78125 --max-steps 5000000`), so the ratio of the peaks, 1.04077, is the
  // ratio of the bonds within 0.08 %; asserted within 1 % (at 1.5625 mm/s a 1.25 % weaker file
  // peaked 5.7 % higher: not quasi-static). The rate halved, 0.390625 mm/s, gave 6476.8 N
  // (-0.21 %; not run here, 19 min). About 30 min.
  const Model model = bench_idt_model();
  lab::LabOptions o;
  o.velocity = 0.00078125;
  o.max_steps = 5000000;
  const lab::LabResult r = lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, o);
  CHECK(r.outcome == lab::Outcome::post_peak_drop);
  CHECK(r.curve.back().load < 0.7 * r.peak_load);
  CHECK(r.strength == Approx(2.0 * r.peak_load / (M_PI * 0.1 * 0.05)));
  CHECK(r.strength == Approx(826.367e3).epsilon(1e-5));
  CHECK(std::abs(r.strength / 827e3 - 1.0) < 0.02);
  REQUIRE(r.stages.size() == 3);
  CHECK(r.stages[0].load == r.peak_load);
  CHECK(lab::platen_imbalance(r.curve[r.peak_index]) < 0.05);
  o.stage_snapshots = false;
  const lab::LabResult weaker =
      lab::run_lab_test(bench_idt_model("mixture-hard_limestone-Superpave-C-0.5mm-at-6.25mms.toml"),
                        lab::LabTest::idt, 0.1, 0.1, o);
  CAPTURE(r.peak_load, weaker.peak_load);
  REQUIRE(weaker.outcome == lab::Outcome::post_peak_drop);
  CHECK(std::abs((r.peak_load / weaker.peak_load) / 1.0415666966838166 - 1.0) < 0.01);
}

TEST_CASE(
    "Quiet-interval loading of the 0.5 mm Superpave-C IDT peaks within 2 % of the "
    "constant-rate peaks in fewer steps",
    "[dem][slow]") {
  // docs/lab.md "Quiet-interval loading": 6.25 mm/s after each break for 1000 steps, 25 mm/s
  // otherwise, on the 0.5 mm preset calibrated at 6.25 mm/s (superseded by the 0.78125 mm/s one,
  // kept as mixture-hard_limestone-Superpave-C-0.5mm-at-6.25mms.toml for these figures).
  // Measured: 6583.9 N in 190 660 steps (`mixlab lab idt ... --velocity-mm-s 6.25
  // --fast-velocity-mm-s 25 --quiet-steps 1000`). The references are the constant-rate peaks of
  // the same case, 6528.9 N at 6.25 mm/s (319 940 steps) and 6605.3 N at 3.125 mm/s (docs/lab.md,
  // the rate row of that preset); 2 % is the rate studies' criterion. Fewer steps: at most 0.7 x
  // the constant rate's (1.68 x fewer measured). Both constant rates are above the
  // quasi-static peak (6236.0 N at 0.78125 mm/s), so this compares two loadings at the same
  // non-converged rate; it does not show that quiet-interval loading converges.
  const Model model = bench_idt_model("mixture-hard_limestone-Superpave-C-0.5mm-at-6.25mms.toml");
  lab::LabOptions o;
  o.velocity = 0.00625;
  o.fast_velocity = 0.025;
  o.quiet_steps = 1000;
  o.stage_snapshots = false;
  const lab::LabResult r = lab::run_lab_test(model, lab::LabTest::idt, 0.1, 0.1, o);
  CAPTURE(r.peak_load, r.steps);
  REQUIRE(r.outcome == lab::Outcome::post_peak_drop);
  CHECK(std::abs(r.peak_load / 6528.9 - 1.0) < 0.02);
  CHECK(std::abs(r.peak_load / 6605.3 - 1.0) < 0.02);
  CHECK(r.steps < 319940u * 7 / 10);
}
