#pragma once
// Material parameters of the contact-bond model and their TOML file format (data/materials/).
// Every dimensional key carries its unit in its name; values are converted to SI once, here:
//
//   [aggregate]                  # and [matrix]: the ball (disk) properties of each phase
//   density_kg_per_m3 = 2560.0
//   kn_N_per_m = 2.0e8           # ball normal stiffness; a contact has the series value
//   ks_N_per_m = 2.0e8
//   [wall]
//   kn_N_per_m = 1.0e12          # ball-wall contact: series of ball and wall stiffness
//   ks_N_per_m = 1.0e12
//   [contact.AA]                 # also MM, AM, and wall (friction only)
//   friction_coefficient = 0.5
//   bond_normal_N = 1000.0       # or bond_normal_kN; contact-bond strengths are forces
//   bond_shear_N = 1000.0        # (PFC2D n_bond, s_bond), valid at the calibration below
//   [calibration]                # optional: the resolution the force values belong to
//   pixel_mm = 0.5
//   thickness_mm = 1000.0
//   [mineral_grains]             # optional, needs [aggregate]: the rock's mineral grains
//   size_mm = 3.0                # cell spacing of their Voronoi tessellation (mineral_cells.h)
//   bond_factor = 1000.0         # AA bonds inside one grain: strengths x this (1 to 1e9)
//   [stone_contacts]             # optional, needs [aggregate]: two touching grains (raster.h)
//   bond_normal_N = 150.0        # the binder film's bond across a stone-on-stone contact; 0 or
//   bond_shear_N = 300.0         # no table: unbonded (compression and AA friction only)
//
// Unknown keys, a key without a unit (e.g. "kn"), a missing required key, a negative or
// non-finite value, or a stiffness that is not > 0 each throw DemInputError naming the file,
// the key (table.key) and what was expected.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "mixlab/dem/model.h"

namespace mixlab::dem {

struct PhaseMaterial {
  double density = 0.0;  // kg/m^3
  double kn = 0.0;       // N/m, ball normal stiffness
  double ks = 0.0;       // N/m, ball shear stiffness
  bool present = false;  // the file has this phase's table
};

/// Mineral grains of the aggregate (grain-based model; specimen_model.h says how they bond).
struct MineralGrains {
  double size_mm = 0.0;      // mm as written (like pixel_mm): one grain per size x size on average
  double bond_factor = 1.0;  // AA bonds inside a grain carry bond_factor x the AA strengths
};

/// The bond across a stone-on-stone contact (specimen_model.h): forces, at the [calibration]
/// resolution like every bond strength. Both 0: unbonded.
struct StoneContacts {
  double bond_normal = 0.0;  // N
  double bond_shear = 0.0;   // N
};

struct Materials {
  std::array<PhaseMaterial, 2> phase{};  // indexed by Phase
  double wall_kn = 0.0, wall_ks = 0.0;   // N/m
  bool has_wall = false;
  ContactTable contacts;  // kn, ks as series values; friction; bond strengths
  std::optional<double> pixel_mm, thickness_mm;  // calibration metadata, as written
  std::optional<MineralGrains> mineral_grains;   // none: every AA bond has the AA strengths
  std::optional<StoneContacts> stone_contacts;   // none: touching grains are not bonded
  std::string source;                            // file name, for messages and run.json
};

/// Parses the TOML text; `source` names it in error messages.
Materials parse_materials(std::string_view toml_text, const std::string& source);
/// Reads and parses a file (DemInputError if it cannot be read).
Materials load_materials(const std::filesystem::path& path);

}  // namespace mixlab::dem
