#pragma once
// What the lab, calibrate and bench-lab commands share (apps/cmd_lab*.cpp): turning the --specimen
// text and a materials file into a model at the specimen's resolution, the progress bar, and the
// JSON of results. Strings become library types here, at the edge.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "mixlab/dem/lab/failure.h"
#include "mixlab/dem/lab/protocol.h"
#include "mixlab/dem/lab/specimen_model.h"
#include "mixlab/dem/materials.h"
#include "mixlab/dem/model.h"
#include "mixlab/dem/specimen/geometry.h"
#include "mixlab/dem/specimen/raster.h"

namespace mixlab::apps {

struct LabSpecimen {
  dem::specimen::Raster raster;
  double size_m = 0.0;   // D of a disk, H of a rectangle
  double width_m = 0.0;  // D of a disk, W of a rectangle
  nlohmann::json description;
};

struct LabSetup {
  LabSpecimen specimen;
  dem::Materials materials;  // converted to the specimen's resolution
  dem::lab::ResolutionConversion conversion;
  dem::Model model;            // disks and bonds, no walls yet
  std::string materials_file;  // the file --materials named or resolved to (appkit/presets.h)
};

/// The test geometry of each test: rect50, disk50, disk100.
dem::specimen::Geometry geometry_of(dem::lab::LabTest test);

/// Refuses (std::invalid_argument, exit 2) a specimen of `geometry` at `pixel_m` whose estimated
/// disks or memory exceed the limits of appkit/limits.h, before anything is allocated; `dem` says
/// whether a DEM model is built from it. `what` names the options, e.g. "--specimen uniform:...".
void check_specimen_fits(const std::string& what, dem::specimen::Geometry geometry, double pixel_m,
                         bool dem);

/// Parses --specimen (lattice:..., uniform:..., synthetic:..., image:...); std::invalid_argument
/// naming the option and the key on bad input. A lattice is read by appkit/lattice_spec.h (as by
/// `mixlab dem ucs`), the others' cells by appkit/key_values.h: an unknown or repeated key, or a
/// cell without '=' (but image:FILE's file), is refused.
LabSpecimen make_specimen(const std::string& text, dem::lab::LabTest test);

/// Specimen + materials (converted to the specimen's pixel and thickness) -> model without walls.
/// `materials` is a TOML file or a preset name, resolved at the specimen's pixel size.
LabSetup prepare_lab(const std::string& specimen_text, const std::string& materials,
                     dem::lab::LabTest test, double thickness_mm, double strength_scale);

/// A progress line on stderr, at most 5 updates a second; empty when disabled.
std::function<void(const dem::lab::Progress&)> progress_bar(bool enabled);

/// The text of force_displacement.csv (one row per LoadPoint; `mixlab lab` and `mixlab dem ucs`).
std::string load_curve_csv(const std::vector<dem::lab::LoadPoint>& curve);

nlohmann::json failure_json(const dem::lab::FailureMode& failure);
nlohmann::json conversion_json(const LabSetup& setup);
// One sentence on what the strength conversion does not preserve, for a specimen with two phases
// or air voids run with materials whose [calibration] pixel size is not the specimen's; empty
// otherwise (the conversion keeps a one-phase lattice's strength).
std::string resolution_caveat(const LabSetup& setup);

/// mixlab calibrate aggregate|matrix (apps/cmd_lab_calibrate.cpp).
void add_calibrate_command(CLI::App& app);

}  // namespace mixlab::apps
