// Calibration searches and the DEM calibrations of aggregates and matrix (calibration.h).
#include "mixlab/dem/lab/calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <tuple>
#include <utility>

#include "../text.h"
#include "mixlab/dem/lab/specimen_model.h"
#include "mixlab/dem/specimen/geometry.h"

namespace mixlab::dem::lab {

namespace {

bool positive(double v) {
  return std::isfinite(v) && v > 0.0;
}

void check_positive(const char* function, const char* argument, double v) {
  if (!positive(v))
    throw CalibrationInputError(
        detail::format("{}: {} is {}, but must be finite and > 0", function, argument, v));
}

void check_tolerance(const char* function, double tol) {
  if (!(std::isfinite(tol) && tol > 0.0 && tol < 1.0))
    throw CalibrationInputError(
        detail::format("{}: options.tolerance is {}, but must be in (0, 1)", function, tol));
}

// Points at one x (a noisy response evaluated again where only the level moved) become one point
// with their mean residual.
std::vector<std::pair<double, double>> merge_equal_x(
    std::vector<std::pair<double, double>> points) {
  std::sort(points.begin(), points.end());
  std::vector<std::pair<double, double>> merged;
  std::vector<double> count;
  for (const auto& [x, g] : points) {
    if (!merged.empty() && merged.back().first == x) {
      merged.back().second += g;
      count.back() += 1.0;
    } else {
      merged.emplace_back(x, g);
      count.push_back(1.0);
    }
  }
  for (std::size_t k = 0; k < merged.size(); ++k) merged[k].second /= count[k];
  return merged;
}

// The next point of a root search on g(x) from evaluated points (x, g): inside a sign change the
// secant of the bracketing pair, replaced by bisection when it falls in the outer tenths of the
// bracket (a secant step that hugs one end converges slowly on noisy DEM responses); without a
// sign change a step outward from the end of the evaluated range (see below), limited to
// `max_step_log` in x. Returns the point and whether a bracket exists.
// A sign change between points of one x is not taken as a bracket: where x repeats, pass the
// points through merge_equal_x first (search_strengths does).
std::pair<double, bool> next_root_point(std::vector<std::pair<double, double>> points,
                                        double default_slope, double max_step_log,
                                        double min_step_log) {
  std::sort(points.begin(), points.end());
  for (std::size_t k = 0; k + 1 < points.size(); ++k) {
    const auto [a, ga] = points[k];
    const auto [b, gb] = points[k + 1];
    if ((ga < 0.0) != (gb < 0.0) && b > a) {
      double x = a - ga * (b - a) / (gb - ga);
      if (!(x > a + 0.1 * (b - a) && x < b - 0.1 * (b - a))) x = 0.5 * (a + b);
      return {x, true};
    }
  }
  // No sign change: every residual has one sign. The response is taken to grow with x, so the
  // root lies beyond the largest x evaluated (all g < 0) or below the smallest (all g > 0): step
  // on from that end, by the secant of the two points nearest it when that slope is sane, else by
  // the default slope, and by at least min_step_log, so that a saturated or noisy response walks
  // to the end of the range (and is reported unreachable there) instead of wandering.
  const bool below = points.front().second < 0.0;
  const auto& end = below ? points.back() : points.front();
  const auto& inner = below ? points[points.size() >= 2 ? points.size() - 2 : 0]
                            : points[points.size() >= 2 ? 1 : 0];
  double slope = default_slope;
  if (inner.first != end.first) {
    const double sl = (end.second - inner.second) / (end.first - inner.first);
    if (std::isfinite(sl) && sl * default_slope > 0.0 &&
        std::abs(sl) > 0.05 * std::abs(default_slope))
      slope = sl;
  }
  double step = -end.second / slope;
  step = below ? std::clamp(step, min_step_log, max_step_log)
               : std::clamp(step, -max_step_log, -min_step_log);
  return {end.first + step, false};
}

}  // namespace

std::string_view to_string(SearchStatus status) {
  switch (status) {
    case SearchStatus::converged:
      return "converged";
    case SearchStatus::unreachable:
      return "unreachable";
    case SearchStatus::no_failure:
      return "no_failure";
    case SearchStatus::max_iterations:
      return "max_iterations";
  }
  return "unknown";
}

ScaleSearch search_scale(const std::function<Response(double)>& response, double target,
                         double start, const ScaleSearchOptions& options,
                         const std::function<void(const ScaleStep&)>& on_step) {
  check_positive("search_scale", "target", target);
  check_positive("search_scale", "start", start);
  check_tolerance("search_scale", options.tolerance);
  if (options.max_iterations < 1)
    throw CalibrationInputError("search_scale: options.max_iterations is 0, but must be >= 1");
  const double pmin = options.parameter_min > 0.0 ? options.parameter_min : 0.0;
  const double pmax =
      options.parameter_max > 0.0 ? options.parameter_max : std::numeric_limits<double>::infinity();
  if (!(pmin < pmax) || start < pmin || start > pmax)
    throw CalibrationInputError(
        detail::format("search_scale: start {} must lie in [parameter_min {}, parameter_max {}]",
                       start, pmin, pmax));

  ScaleSearch out;
  std::vector<std::pair<double, double>> points;  // (log p, log y - log y*)
  double p = start;
  double best_abs = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k <= options.max_iterations; ++k) {
    const Response r = response(p);
    if (!r.valid || !positive(r.value)) {
      out.status = SearchStatus::no_failure;
      out.reason = detail::format(
          "the test gave no usable response at parameter {} (it did not reach a peak)", p);
      return out;
    }
    ScaleStep s{k, p, r.value, r.value / target - 1.0};
    out.steps.push_back(s);
    if (on_step) on_step(s);
    if (std::abs(s.relative_error) < best_abs) {
      best_abs = std::abs(s.relative_error);
      out.parameter = p, out.response = r.value, out.relative_error = s.relative_error;
    }
    if (std::abs(s.relative_error) <= options.tolerance) {
      out.status = SearchStatus::converged;
      out.reason =
          detail::format("within {} of the target after {} evaluations", options.tolerance, k);
      return out;
    }
    points.emplace_back(std::log(p), std::log(r.value / target));
    // Unit slope in log-log: y proportional to p (exact for a linear lattice modulus, close for a
    // brittle strength); a factor of at most 10 per step.
    // No minimum step: the modulus response is smooth and a minimum would overshoot near the root.
    auto [x, bracketed] = next_root_point(points, 1.0, std::log(10.0), 0.0);
    double next = std::exp(x);
    if (!bracketed) {
      const bool at_max = p >= pmax && next > pmax;
      const bool at_min = p <= pmin && next < pmin;
      if (at_max || at_min) {
        out.status = SearchStatus::unreachable;
        out.reason = detail::format(
            "the response is {} at the parameter bound {} and the target is {}: out of reach",
            r.value, p, target);
        return out;
      }
    }
    p = std::clamp(next, pmin, pmax);
  }
  out.status = SearchStatus::max_iterations;
  out.reason = detail::format("not within {} after {} evaluations (best relative error {})",
                              options.tolerance, options.max_iterations, out.relative_error);
  return out;
}

StrengthSearch search_strengths(const std::function<StrengthResponse(double, double)>& response,
                                const StrengthTargets& targets, double normal_start,
                                const StrengthSearchOptions& options,
                                const std::function<void(const StrengthStep&)>& on_step) {
  check_positive("search_strengths", "targets.compressive", targets.compressive);
  check_positive("search_strengths", "targets.tensile", targets.tensile);
  check_positive("search_strengths", "normal_start", normal_start);
  check_tolerance("search_strengths", options.tolerance);
  if (options.max_iterations < 1)
    throw CalibrationInputError("search_strengths: options.max_iterations is 0, but must be >= 1");
  if (!(positive(options.ratio_min) && options.ratio_min <= options.ratio_start &&
        options.ratio_start <= options.ratio_max && std::isfinite(options.ratio_max)))
    throw CalibrationInputError(detail::format(
        "search_strengths: shear/normal ratios must satisfy 0 < ratio_min {} <= ratio_start {} <= "
        "ratio_max {}",
        options.ratio_min, options.ratio_start, options.ratio_max));

  StrengthSearch out;
  const double target_ratio = targets.compressive / targets.tensile;
  const double lmin = std::log(options.ratio_min), lmax = std::log(options.ratio_max);
  std::vector<std::pair<double, double>> points;  // (log rho, log(R / R*))
  std::vector<std::pair<double, double>> levels;  // (log rho, log n*), one per evaluation
  double n = normal_start;
  double lrho = std::log(options.ratio_start);
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k <= options.max_iterations; ++k) {
    const double rho = std::exp(lrho);
    StrengthStep s;
    s.iteration = k;
    s.bond_normal = n;
    s.bond_shear = rho * n;
    s.response = response(s.bond_normal, s.bond_shear);
    const StrengthResponse& r = s.response;
    if (!r.compressive_failed || !r.tensile_failed || !positive(r.compressive) ||
        !positive(r.tensile)) {
      out.steps.push_back(s);
      if (on_step) on_step(s);
      out.status = SearchStatus::no_failure;
      out.reason = detail::format(
          "at bond strengths n = {} N, s = {} N the {} test did not reach a peak within its step "
          "budget",
          s.bond_normal, s.bond_shear, !r.compressive_failed ? "compression" : "tensile");
      if (out.steps.size() == 1) out.best = s;
      return out;
    }
    s.compressive_error = r.compressive / targets.compressive - 1.0;
    s.tensile_error = r.tensile / targets.tensile - 1.0;
    out.steps.push_back(s);
    if (on_step) on_step(s);
    const double worst = std::max(std::abs(s.compressive_error), std::abs(s.tensile_error));
    if (worst < best) best = worst, out.best = s;
    if (worst <= options.tolerance) {
      out.status = SearchStatus::converged;
      out.reason =
          detail::format("both strengths within {} after {} evaluations", options.tolerance, k);
      return out;
    }
    // Level: the geometric mean of the two corrections (peak loads scale with all the bond
    // strengths together), so each evaluation estimates the level n* = n * correction at its rho.
    // At a rho evaluated before, the estimates of all its evaluations are averaged (in log): on a
    // noisy response (2 mm single cores: UCS +-10 % for a 1 % change in n) the last correction
    // alone makes the level wander about n* instead of settling on it.
    const double g = std::log(r.compressive / r.tensile / target_ratio);
    points.emplace_back(lrho, g);
    levels.emplace_back(lrho, std::log(n) + 0.5 * std::log(targets.compressive / r.compressive *
                                                           targets.tensile / r.tensile));
    double level_sum = 0.0, level_count = 0.0;
    for (const auto& [lr, ln] : levels)
      if (lr == lrho) level_sum += ln, level_count += 1.0;
    n = std::exp(level_sum / level_count);
    // Ratio already right: after the level correction both errors are about |g|/2.
    if (std::abs(g) <= options.tolerance) continue;
    // UCS/tensile is taken to grow with s/n (shear strength carries compression), unless the
    // evaluated points show otherwise; at most a factor 2 in rho per step before a bracket.
    // At least 5 % in rho per step: the ratio saturates and is noisy, a smaller step stalls.
    // Points at one rho (re-evaluated after a level correction) are merged into their mean
    // residual first: next_root_point looks for sign changes between distinct x only, so residuals
    // of both signs at one rho would hide a bracket with its neighbours (the soft limestone search
    // with mineral grains evaluated s/n 11.376 four times around its ratio and was called
    // unreachable; the granite 1 mm search walked past its root to s/n 16; docs/calibration.md
    // "Strength search").
    const auto [x, bracketed] =
        next_root_point(merge_equal_x(points), 1.0, std::log(2.0), std::log(1.05));
    // Unreachable: no sign change, the next step leaves the range, and the range's end on that
    // side has been evaluated already (within 1 % in rho) without reaching the ratio.
    bool end_evaluated = false;
    for (const auto& [lr, gr] : points)
      end_evaluated =
          end_evaluated || (x > lmax && lr >= lmax - 0.01) || (x < lmin && lr <= lmin + 0.01);
    if (!bracketed && end_evaluated) {
      out.status = SearchStatus::unreachable;
      double rmin = std::numeric_limits<double>::infinity(), rmax = 0.0;
      for (const auto& st : out.steps) {
        const double ratio = st.response.compressive / st.response.tensile;
        rmin = std::min(rmin, ratio), rmax = std::max(rmax, ratio);
      }
      out.reason = detail::format(
          "the target UCS/tensile ratio {} is out of reach: the ratios reached are {} to {} for "
          "shear/normal bond strength ratios in [{}, {}]",
          target_ratio, rmin, rmax, options.ratio_min, options.ratio_max);
      return out;
    }
    lrho = std::clamp(x, lmin, lmax);
  }
  out.status = SearchStatus::max_iterations;
  out.reason = detail::format("not within {} after {} evaluations (best worst-error {})",
                              options.tolerance, options.max_iterations, best);
  return out;
}

specimen::Raster rock_core_raster(LabTest test, double pixel_m, double vacancy_fraction,
                                  std::uint64_t seed, int pore_pixels) {
  if (test == LabTest::idt)
    throw CalibrationInputError(
        "rock_core_raster: test is idt, but rock cores are tested in ucs or brazilian");
  if (!(vacancy_fraction >= 0.0 && vacancy_fraction <= 0.5))
    throw CalibrationInputError(detail::format(
        "rock_core_raster: vacancy_fraction is {}, but must be in [0, 0.5]", vacancy_fraction));
  check_positive("rock_core_raster", "pixel_m", pixel_m);
  if (pore_pixels < 1 || pore_pixels > 8)
    throw CalibrationInputError(
        detail::format("rock_core_raster: pore_pixels is {}, but must be in [1, 8]", pore_pixels));
  const specimen::Geometry geometry =
      test == LabTest::ucs ? specimen::Geometry::rect50 : specimen::Geometry::disk50;
  const int n = specimen::geometry_box_pixels(geometry, pixel_m);
  const std::vector<bool> mask = specimen::geometry_mask(geometry, n, n);
  std::vector<specimen::Phase> phases(mask.size(), specimen::Phase::outside);
  std::mt19937_64 engine(seed);
  const auto idx = [n](int c, int r) {
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(n) + static_cast<std::size_t>(c);
  };
  // Uniforms from the top 53 bits of one engine output: the same bits on every platform (no
  // std::*_distribution).
  const auto uniform = [&engine] { return static_cast<double>(engine() >> 11) * 0x1.0p-53; };
  if (pore_pixels == 1) {
    // One engine output per inside pixel.
    for (std::size_t k = 0; k < mask.size(); ++k) {
      if (!mask[k]) continue;
      phases[k] =
          uniform() < vacancy_fraction ? specimen::Phase::air_void : specimen::Phase::aggregate;
    }
  } else {
    // Pores of k x k pixels anchored at their top-left pixel, one output per box pixel; the
    // anchor probability q makes a pixel's chance of being covered by any of its k^2 anchors f.
    const int k = pore_pixels;
    const double q = 1.0 - std::pow(1.0 - vacancy_fraction, 1.0 / (k * k));
    for (std::size_t p = 0; p < mask.size(); ++p)
      if (mask[p]) phases[p] = specimen::Phase::aggregate;
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) {
        if (!(uniform() < q)) continue;
        for (int dr = 0; dr < k && r + dr < n; ++dr)
          for (int dc = 0; dc < k && c + dc < n; ++dc)
            if (mask[idx(c + dc, r + dr)]) phases[idx(c + dc, r + dr)] = specimen::Phase::air_void;
      }
  }
  // A disk with no 4-neighbour has no bond and carries nothing: leave it out.
  std::vector<specimen::Phase> kept = phases;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      if (phases[idx(c, r)] != specimen::Phase::aggregate) continue;
      const bool any = (c > 0 && phases[idx(c - 1, r)] == specimen::Phase::aggregate) ||
                       (c + 1 < n && phases[idx(c + 1, r)] == specimen::Phase::aggregate) ||
                       (r > 0 && phases[idx(c, r - 1)] == specimen::Phase::aggregate) ||
                       (r + 1 < n && phases[idx(c, r + 1)] == specimen::Phase::aggregate);
      if (!any) kept[idx(c, r)] = specimen::Phase::air_void;
    }
  return specimen::Raster(n, n, pixel_m, std::move(kept));
}

Materials with_phase_stiffness(const Materials& materials, Phase phase, double kn, double ks) {
  check_positive("with_phase_stiffness", "kn", kn);
  check_positive("with_phase_stiffness", "ks", ks);
  Materials out = materials;
  PhaseMaterial& pm = out.phase[static_cast<std::size_t>(phase)];
  pm.kn = kn, pm.ks = ks;
  for (Phase a : {Phase::aggregate, Phase::matrix})
    for (Phase b : {Phase::aggregate, Phase::matrix}) {
      const PhaseMaterial& ma = out.phase[static_cast<std::size_t>(a)];
      const PhaseMaterial& mb = out.phase[static_cast<std::size_t>(b)];
      if (!ma.present || !mb.present || (a != phase && b != phase)) continue;
      ContactParams& row = out.contacts[ball_ball_type(a, b)];
      row.kn = series_stiffness(ma.kn, mb.kn);
      row.ks = series_stiffness(ma.ks, mb.ks);
    }
  return out;
}

Materials seed_aggregate_start() {
  static constexpr const char* toml = R"([aggregate]
density_kg_per_m3 = 2560.0
kn_N_per_m = 1.0e9
ks_N_per_m = 1.0e9

[wall]
kn_N_per_m = 1.0e12
ks_N_per_m = 1.0e12

[contact.AA]
friction_coefficient = 0.2
bond_normal_N = 1000.0
bond_shear_N = 1000.0

[contact.wall]
friction_coefficient = 0.5
)";
  return parse_materials(toml, "built-in aggregate start (seed section DEM of aggregates)");
}

Materials with_aggregate(const Materials& mixture, const Materials& aggregate) {
  if (!aggregate.phase[static_cast<std::size_t>(Phase::aggregate)].present)
    throw CalibrationInputError(
        detail::format("with_aggregate: {} has no [aggregate] table", aggregate.source));
  Materials agg = aggregate;
  if (mixture.pixel_mm && mixture.thickness_mm && (agg.pixel_mm || agg.thickness_mm))
    agg = at_resolution(aggregate, *mixture.pixel_mm * 1e-3, *mixture.thickness_mm * 1e-3);
  Materials out = mixture;
  const PhaseMaterial& pa = agg.phase[static_cast<std::size_t>(Phase::aggregate)];
  out.phase[static_cast<std::size_t>(Phase::aggregate)] = pa;
  const ContactParams& aa = agg.contacts[ContactType::aggregate_aggregate];
  ContactParams& row = out.contacts[ContactType::aggregate_aggregate];
  row = aa;
  out.mineral_grains = agg.mineral_grains;
  return with_phase_stiffness(out, Phase::aggregate, pa.kn, pa.ks);
}

namespace {

// The mineral-cell seed of the core built with raster seed `seed`: its own stream, not the
// vacancy engine's (the same seed would reuse the vacancy draws as cell centres). "minerals" in
// ASCII.
std::uint64_t mineral_seed_of(std::uint64_t seed) {
  return seed ^ 0x6d696e6572616c73ULL;
}

LabResult run_test(const specimen::Raster& raster, const Materials& materials, LabTest test,
                   double thickness_m, double strength_scale, LabOptions options,
                   double stop_after_strain, std::uint64_t mineral_seed = 1) {
  SpecimenModelOptions mo;
  mo.thickness_m = thickness_m;
  mo.strength_scale = strength_scale;
  mo.mineral_seed = mineral_seed;
  Model model = specimen_model(raster, materials, mo);
  add_loading_walls(model, test, materials, options.strip_width, options.strip_face);
  const double size = raster.height() * raster.pixel_size_m();
  const double width = raster.width() * raster.pixel_size_m();
  options.stage_snapshots = false;
  if (stop_after_strain > 0.0) {
    const double dt = options.time_step > 0.0 ? options.time_step
                                              : median_critical_time_step(model, options.safety);
    const double steps = std::ceil(stop_after_strain * size / (options.velocity * dt));
    options.max_steps =
        static_cast<std::size_t>(std::max(steps, 10.0 * static_cast<double>(options.record_every)));
  }
  return run_lab_test(model, test, size, width, options);
}

// The UCS and Brazilian runs of one calibration point on the cores of `seed` (rasters of seeds
// `seed` and `seed` + 1).
CoreStrengths strengths_on(const specimen::Raster& ucs_core, const specimen::Raster& disk_core,
                           std::uint64_t seed, const Materials& materials, double thickness_m,
                           const LabOptions& ucs, const LabOptions& brazilian) {
  const LabResult u = run_test(ucs_core, materials, LabTest::ucs, thickness_m, 1.0, ucs, 0.0,
                               mineral_seed_of(seed));
  const LabResult b = run_test(disk_core, materials, LabTest::brazilian, thickness_m, 1.0,
                               brazilian, 0.0, mineral_seed_of(seed + 1));
  CoreStrengths out;
  out.compressive = u.strength, out.tensile = b.strength, out.core_modulus = u.modulus;
  out.compressive_failed = u.outcome == Outcome::post_peak_drop;
  out.tensile_failed = b.outcome == Outcome::post_peak_drop;
  out.compressive_steps = u.steps, out.tensile_steps = b.steps;
  return out;
}

}  // namespace

CoreStrengths core_strengths(const Materials& materials, const CoreOptions& options,
                             std::uint64_t seed) {
  check_positive("core_strengths", "options.thickness_m", options.thickness_m);
  const specimen::Raster ucs_core = rock_core_raster(
      LabTest::ucs, options.pixel_m, options.vacancy_fraction, seed, options.pore_pixels);
  const specimen::Raster disk_core = rock_core_raster(
      LabTest::brazilian, options.pixel_m, options.vacancy_fraction, seed + 1, options.pore_pixels);
  CoreStrengths out = strengths_on(ucs_core, disk_core, seed, materials, options.thickness_m,
                                   options.ucs, options.brazilian);
  out.seed = seed;
  return out;
}

CoreEnsemble summarize_cores(std::vector<CoreStrengths> cores) {
  if (cores.empty())
    throw CalibrationInputError("summarize_cores: cores is empty, but needs at least one core");
  CoreEnsemble out;
  out.ratio_min = std::numeric_limits<double>::infinity();
  for (const CoreStrengths& c : cores) {
    if (!positive(c.compressive) || !positive(c.tensile))
      throw CalibrationInputError(detail::format(
          "summarize_cores: the cores of seed {} have UCS {} Pa and tensile {} Pa, but both must "
          "be finite and > 0",
          c.seed, c.compressive, c.tensile));
    out.unfailed += (c.compressive_failed && c.tensile_failed) ? 0 : 1;
    out.mean_compressive += c.compressive, out.mean_tensile += c.tensile;
    const double ratio = c.compressive / c.tensile;
    out.ratio_min = std::min(out.ratio_min, ratio), out.ratio_max = std::max(out.ratio_max, ratio);
  }
  const double count = static_cast<double>(cores.size());
  out.mean_compressive /= count, out.mean_tensile /= count;
  out.ratio_of_means = out.mean_compressive / out.mean_tensile;
  out.cores = std::move(cores);
  return out;
}

AggregateCalibration calibrate_aggregate(const Materials& start, const AggregateTargets& targets,
                                         const AggregateCalibrationOptions& options) {
  check_positive("calibrate_aggregate", "targets.modulus", targets.modulus);
  check_positive("calibrate_aggregate", "targets.compressive", targets.compressive);
  check_positive("calibrate_aggregate", "targets.tensile", targets.tensile);
  check_positive("calibrate_aggregate", "options.pixel_m", options.pixel_m);
  check_positive("calibrate_aggregate", "options.thickness_m", options.thickness_m);
  check_positive("calibrate_aggregate", "options.modulus_strain", options.modulus_strain);
  check_positive("calibrate_aggregate", "options.unbreakable_scale", options.unbreakable_scale);
  if (options.strength_seeds < 1)
    throw CalibrationInputError(
        "calibrate_aggregate: options.strength_seeds is 0, but must be >= 1");
  const PhaseMaterial& pa = start.phase[static_cast<std::size_t>(Phase::aggregate)];
  if (!pa.present)
    throw CalibrationInputError(
        detail::format("calibrate_aggregate: {} has no [aggregate] table", start.source));
  if (!start.has_wall)
    throw CalibrationInputError(
        detail::format("calibrate_aggregate: {} has no [wall] table", start.source));
  const double shear_ratio = pa.ks / pa.kn;  // kept (the seed: kn/ks = 1)
  const double d = options.pixel_m, t = options.thickness_m;

  AggregateCalibration out;
  Materials m = start;
  m.pixel_mm = d * 1e3;
  m.thickness_mm = t * 1e3;

  // Stage 1: the modulus on the full lattice with unbreakable bonds, from kn = 2 E t.
  const specimen::Raster lattice = rock_core_raster(LabTest::ucs, d, 0.0, options.seed);
  const auto modulus_of = [&](double kn) {
    const Materials trial = with_phase_stiffness(m, Phase::aggregate, kn, shear_ratio * kn);
    const LabResult r =
        run_test(lattice, trial, LabTest::ucs, t, options.unbreakable_scale, options.ucs,
                 options.modulus_strain, mineral_seed_of(options.seed));
    return Response{r.modulus, positive(r.modulus)};
  };
  out.stiffness = search_scale(modulus_of, targets.modulus, 2.0 * targets.modulus * t,
                               options.stiffness, options.on_stiffness_step);
  out.modulus = out.stiffness.response;
  if (out.stiffness.parameter > 0.0)
    m = with_phase_stiffness(m, Phase::aggregate, out.stiffness.parameter,
                             shear_ratio * out.stiffness.parameter);
  if (out.stiffness.status != SearchStatus::converged) {
    out.status = out.stiffness.status;
    out.reason = "stiffness: " + out.stiffness.reason;
    out.materials = m;
    return out;
  }

  // Stage 2: the AA bond strengths on the vacancy cores (one pair per seed, built once).
  struct CorePair {
    specimen::Raster ucs, disk;
    std::uint64_t seed;
  };
  std::vector<CorePair> cores;
  for (std::size_t k = 0; k < options.strength_seeds; ++k) {
    const std::uint64_t seed = options.seed + k;
    cores.push_back({rock_core_raster(LabTest::ucs, d, options.vacancy_fraction, seed),
                     rock_core_raster(LabTest::brazilian, d, options.vacancy_fraction, seed + 1),
                     seed});
  }
  const auto strengths_of = [&](double n, double s) {
    Materials trial = m;
    trial.contacts[ContactType::aggregate_aggregate].bond_normal = n;
    trial.contacts[ContactType::aggregate_aggregate].bond_shear = s;
    if (cores.size() == 1) {
      const CoreStrengths c = strengths_on(cores[0].ucs, cores[0].disk, cores[0].seed, trial, t,
                                           options.ucs, options.brazilian);
      return StrengthResponse{c.compressive, c.tensile, c.compressive_failed, c.tensile_failed};
    }
    StrengthResponse r;
    for (const CorePair& core : cores) {
      const CoreStrengths c =
          strengths_on(core.ucs, core.disk, core.seed, trial, t, options.ucs, options.brazilian);
      // A pair that did not fail has no strength to average: the search stops on it.
      if (!c.compressive_failed || !c.tensile_failed)
        return StrengthResponse{c.compressive, c.tensile, c.compressive_failed, c.tensile_failed};
      r.compressive += c.compressive, r.tensile += c.tensile;
    }
    r.compressive /= static_cast<double>(cores.size());
    r.tensile /= static_cast<double>(cores.size());
    return r;
  };
  // The Brazilian centre bond carries about sigma_t d t (docs/design.md "Known behaviour of pixel
  // lattices").
  out.strengths =
      search_strengths(strengths_of, {targets.compressive, targets.tensile},
                       targets.tensile * d * t, options.strengths, options.on_strength_step);
  out.status = out.strengths.status;
  out.reason = "strengths: " + out.strengths.reason;
  out.compressive = out.strengths.best.response.compressive;
  out.tensile = out.strengths.best.response.tensile;
  if (out.strengths.best.bond_normal > 0.0) {
    m.contacts[ContactType::aggregate_aggregate].bond_normal = out.strengths.best.bond_normal;
    m.contacts[ContactType::aggregate_aggregate].bond_shear = out.strengths.best.bond_shear;
  }
  out.materials = m;
  return out;
}

MatrixCalibration calibrate_matrix(const specimen::Raster& mixture, const Materials& start,
                                   double target_strength,
                                   const MatrixCalibrationOptions& options) {
  return calibrate_matrix(std::vector<specimen::Raster>{mixture}, start, target_strength, options);
}

MatrixCalibration calibrate_matrix(const std::vector<specimen::Raster>& mixtures,
                                   const Materials& start, double target_strength,
                                   const MatrixCalibrationOptions& options) {
  check_positive("calibrate_matrix", "target_strength", target_strength);
  check_positive("calibrate_matrix", "options.thickness_m", options.thickness_m);
  if (mixtures.empty()) throw DemInputError("calibrate_matrix: no specimen given");
  const auto scaled = [&](double factor) {
    Materials m = start;
    for (ContactType type : {ContactType::matrix_matrix, ContactType::aggregate_matrix}) {
      m.contacts[type].bond_normal *= factor;
      m.contacts[type].bond_shear *= factor;
    }
    return m;
  };
  MatrixCalibration out;
  struct Evaluation {
    double factor, stiffness;
    std::vector<double> strengths;
    std::vector<std::array<std::size_t, 3>> broken_at_peak;
  };
  std::vector<Evaluation> evaluations;
  const auto strength_of = [&](double factor) {
    Evaluation e{factor, 0.0, {}, {}};
    double sum = 0.0;
    bool valid = true;  // every specimen reached the post-peak drop
    for (const specimen::Raster& mixture : mixtures) {
      const LabResult r = run_test(mixture, scaled(factor), LabTest::idt, options.thickness_m, 1.0,
                                   options.idt, 0.0);
      e.strengths.push_back(r.strength);
      e.broken_at_peak.push_back(r.curve[r.peak_index].broken);
      sum += r.strength;
      e.stiffness += r.stiffness;
      valid = valid && r.outcome == Outcome::post_peak_drop;
    }
    const auto n = static_cast<double>(mixtures.size());
    e.stiffness /= n;
    evaluations.push_back(e);
    return Response{sum / n, valid};
  };
  out.search = search_scale(strength_of, target_strength, 1.0, options.search, options.on_step);
  out.status = out.search.status;
  out.reason = out.search.reason;
  out.strength = out.search.response;
  for (const Evaluation& e : evaluations)
    if (e.factor == out.search.parameter)
      out.stiffness = e.stiffness, out.specimen_strengths = e.strengths,
      out.specimen_broken_at_peak = e.broken_at_peak;
  out.materials = scaled(out.search.parameter > 0.0 ? out.search.parameter : 1.0);
  return out;
}

double particle_tensile_strength(double crushing_load_N, double particle_size_m) {
  if (!(std::isfinite(crushing_load_N) && crushing_load_N > 0.0))
    throw CalibrationInputError(detail::format(
        "particle_tensile_strength: crushing load is {} N, but must be finite and > 0",
        crushing_load_N));
  if (!(std::isfinite(particle_size_m) && particle_size_m > 0.0))
    throw CalibrationInputError(detail::format(
        "particle_tensile_strength: particle size is {} m, but must be finite and > 0",
        particle_size_m));
  return crushing_load_N / (particle_size_m * particle_size_m);
}

Materials with_particle_strength(const Materials& core_calibrated, double core_tensile_Pa,
                                 double particle_tensile_Pa, double* factor) {
  for (const auto& [name, v] : {std::pair{"core tensile strength", core_tensile_Pa},
                                std::pair{"particle tensile strength", particle_tensile_Pa}})
    if (!(std::isfinite(v) && v > 0.0))
      throw CalibrationInputError(detail::format(
          "with_particle_strength: {} is {} Pa, but must be finite and > 0", name, v));
  const double f = particle_tensile_Pa / core_tensile_Pa;
  Materials out = core_calibrated;
  ContactParams& aa = out.contacts[ContactType::aggregate_aggregate];
  aa.bond_normal *= f;
  aa.bond_shear *= f;
  if (factor) *factor = f;
  return out;
}

}  // namespace mixlab::dem::lab
