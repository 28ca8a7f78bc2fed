#pragma once
// The documents the CLI prints with --json, as functions that both the `mixlab` program and the
// Python module (apps/python) call, so the two cannot drift. Each command's options struct is
// filled by the same CLI11 option definitions (add_*_options) in both: the module turns Python
// keyword arguments into the command's own options and lets CLI11 check them. Errors are the
// CLI's: std::invalid_argument for bad input, other std::exception for a failed computation.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "appkit/loading_options.h"
#include "mixlab/dem/lab/protocol.h"

namespace mixlab::apps {

// ---- fit --------------------------------------------------------------------------------

struct FitCommandOptions {
  std::string file;
  std::string column;
  std::vector<std::string> dists;
  std::string method = "mle";
  std::string binning = "equiprobable";
  int bins = 0;
  double alpha = 0.05;
  std::string rank_by = "aic";
  int bootstrap = 0;
  int gof_bootstrap = 0;
  std::uint64_t seed = 1;
  std::string group;
  bool skip_missing = false;
  bool json = false;
  bool show_cells = false;
  std::string out;
};

/// The options of `mixlab fit` (the positional FILE and --column included).
void add_fit_options(CLI::App& cmd, FitCommandOptions& o);

/// The `mixlab fit --json` document of one sample (no --group): `where` names the sample in the
/// error of a sample too small or constant to fit.
nlohmann::json fit_document(const std::vector<double>& values, const FitCommandOptions& o,
                            const std::string& where);

// ---- forcefit ---------------------------------------------------------------------------

struct ForcefitOptions {
  std::string file, column, stage_column, method = "nls", out;
  int bins = 0;
  double fit_quantile = 1.0;
  bool json_out = false;
};

void add_forcefit_options(CLI::App& cmd, ForcefitOptions& o);

/// The `mixlab forcefit --json` document of these forces (N), grouped by `stages` (one label per
/// force, or empty for one stage). `where` names the forces in errors.
nlohmann::json forcefit_document(const std::vector<double>& forces,
                                 const std::vector<std::string>& stages, const ForcefitOptions& o,
                                 const std::string& where);

// ---- crush ------------------------------------------------------------------------------

struct CrushOptions {
  std::string force_pdf, strength = "", range, fbar, levels = "0.01,0.05,0.10", out;
  std::string covariance, strength_se, cases;
  bool normalize_force = false, renormalize_strength = false, check_nested = false,
       json_out = false;
  int contacts = 0, draws = 200;
  double tol = 1e-10;
  std::uint64_t seed = 1;
};

void add_crush_options(CLI::App& cmd, CrushOptions& o);

/// The `mixlab crush --json` document (one curve; not --cases).
nlohmann::json crush_document(const CrushOptions& o);

// ---- lab and specimen -------------------------------------------------------------------

struct LabArgs {
  std::string specimen;
  std::string materials;
  double thickness_mm = 50.0;
  LoadingArgs loading;  // every loading option, at LabOptions' defaults
  bool no_stages = false;
  bool no_vtk = false;
  double strip_width_mm = 12.7;
  std::string strip_face = "flat";
  std::string rate_study;
  std::string out;
  bool json = false;
  bool quiet = false;
  std::size_t checkpoint_every = 0;  // steps; 0 = no checkpoints by step count
  double checkpoint_seconds = 0.0;   // wall-clock seconds; 0 = none by time
  std::string resume;                // folder whose newest checkpoint to continue
  double hold_check = 0.0;           // fraction of the peak to hold at; 0 = no hold check
  std::size_t hold_steps = 50000;
  bool print_result = true;  // not an option: the Python module prints nothing on stdout
};

void add_lab_options(CLI::App& cmd, LabArgs& a);

/// Runs `mixlab lab TEST`, writes its --out folder and returns the document --json prints
/// (result.json; a rate study's summary with --rate-study). Prints it too when a.print_result.
nlohmann::json run_lab(dem::lab::LabTest test, const LabArgs& a);

struct SpecimenArgs {
  std::string image;
  std::string grain_labels;  // grain-label image of the same size as `image`
  std::string gradation;
  double pixel_mm = 0.0;
  std::string threshold = "otsu";
  bool aggregate_dark = false;
  std::string geometry;  // empty: full for an image, disk100 for a synthetic specimen
  double cutoff_mm = 2.36;
  double area_fraction = 0.45;
  double void_fraction = 0.0;
  double touch = 0.0;  // share of grains slid into stone-on-stone contact
  double void_cluster_mm = 3.0;
  std::string void_placement = "interstitial";
  std::uint64_t seed = 1;
  bool ct_like = false;
  std::string out;
  bool json = false;
  bool print_result = true;  // not an option, as in LabArgs
};

void add_specimen_options(CLI::App& cmd, SpecimenArgs& a);

/// Runs `mixlab specimen`, writes its --out folder and returns specimen.json's document.
nlohmann::json run_specimen(const SpecimenArgs& a);

}  // namespace mixlab::apps
