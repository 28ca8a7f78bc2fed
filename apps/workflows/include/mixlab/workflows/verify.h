#pragma once
// `mixlab verify`: the DEM against the analytic fracture probability (seed chapter V).
//
//   1. specimen (synthetic from a gradation, or an image), IDT through flat strips (the lab
//   default) with EVERY bond
//      strength x unbreakable_factor (the seed's x10); the maximum contact force (docs/design.md
//      "Maximum contact force and Fbar", tension_or_shear by default) of every initially bonded AA
//      contact at the three load stages (Case I peak, II 50 % of the peak, III 2 kN:
//      lab/protocol.h);
//   2. forces normalised by each stage's mean and pooled; g fitted by NLS (on the density
//      histogram up to the analysis.force_fit_quantile quantile, a >= 0 as an active bound) and
//      by MLE (prob/force_fit.h); a fit that fails is reported with its reason;
//   3. h: normal fitted to a lab CSV (ML, chi-square) or the given Table 5.5 parameters;
//   4. the same specimen again with each AA bond's normal and shear strength drawn from h
//      truncated to [min, max] (by inversion: phi = H^-1(H(min) + u (H(max) - H(min))), u from a
//      std::mt19937_64 seeded with strength.seed, top 53 bits), while MM and AM bonds stay
//      x unbreakable_factor so that only aggregate bonds break. The strengths are applied as
//      forces at THIS model's resolution (the seed's element size is unknown; docs/design.md "Units
//      and conventions"). Every snapshot_every steps: broken AA / initial AA, and Fbar = the mean
//      maximum contact force of the initially bonded AA contacts (broken ones included) at that
//      step. The run stops when the load has fallen below stop_fraction x peak (for 5 records), at
//      max_displacement, or at max_steps;
//   5. P(Fbar) (prob/crushing.h) on the DEM's Fbar axis, g = the NLS fit as given and normalised,
//      h truncated (not renormalised);
//   6. compare.h on the loading branch of the DEM curve (records up to its largest Fbar, kept
//      where Fbar strictly rises).
// Everything goes into a JSON document (report.h writes it and the report); no printing here:
// progress goes through the callback.
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "mixlab/workflows/config.h"

namespace mixlab::workflows {

struct VerifyProgress {
  std::string phase;  // "specimen", "unbreakable", "stages", "fit", "breakable", "analytic"
  std::size_t step = 0;
  double load_n = 0.0;
  double peak_n = 0.0;
  double broken_fraction = 0.0;  // breakable run
  double displacement_m = 0.0;
};

struct VerifyData {
  nlohmann::json report;  // every number (schema: docs/verify.md)
  // Tables written beside report.json as CSV (header row first).
  std::string load_curve_csv;  // run,step,displacement_mm,load_N
  std::string forces_csv;      // stage,max_force_N,normalised,fn_N,fs_N,x_mm,y_mm,nx,ny,same_grain
  std::string breakage_csv;    // step,displacement_mm,load_N,fbar_N,broken_AA,broken_fraction
  std::string analytic_csv;    // fbar_N,P_as_given,P_normalized
  std::string strengths_csv;   // drawn AA strengths (and the lab sample when given)
  std::vector<unsigned char> specimen_png;
};

/// Runs the six steps. Throws ConfigError / std::invalid_argument for bad input (e.g. an
/// unreadable gradation), std::runtime_error subclasses for failed computations.
VerifyData run_verification(const VerifyConfig& config,
                            const std::function<void(const VerifyProgress&)>& progress = {});

}  // namespace mixlab::workflows
