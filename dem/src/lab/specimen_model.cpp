#include "mixlab/dem/lab/specimen_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "../text.h"
#include "mixlab/dem/errors.h"
#include "mixlab/dem/specimen/mineral_cells.h"

namespace mixlab::dem::lab {
namespace {

void check_size(const char* function, const char* argument, double value) {
  if (!(std::isfinite(value) && value > 0.0))
    throw DemInputError(
        detail::format("{}: {} is {} m, but must be finite and > 0", function, argument, value));
}

// Text that reads back to the same double, as a TOML float: 17 significant digits rather than the
// shortest form, because the committed presets (data/materials/presets) were written so and
// `calibrate` reproduces them byte for byte.
std::string exact(double v) {
  std::string s = detail::double_text(v, detail::DoubleText::digits17);
  if (s.find_first_of(".eE") == std::string::npos && s.find("inf") == std::string::npos &&
      s.find("nan") == std::string::npos)
    s += ".0";  // a TOML float, not an integer
  return s;
}

}  // namespace

Materials at_resolution(const Materials& materials, double pixel_m, double thickness_m,
                        ResolutionConversion* conversion) {
  check_size("at_resolution", "pixel size", pixel_m);
  check_size("at_resolution", "thickness", thickness_m);
  ResolutionConversion c;
  c.to_pixel_m = pixel_m;
  c.to_thickness_m = thickness_m;
  c.calibrated = materials.pixel_mm.has_value() || materials.thickness_mm.has_value();
  c.from_pixel_m = materials.pixel_mm ? *materials.pixel_mm * 1e-3 : (c.calibrated ? pixel_m : 0.0);
  c.from_thickness_m =
      materials.thickness_mm ? *materials.thickness_mm * 1e-3 : (c.calibrated ? thickness_m : 0.0);
  if (c.calibrated) {
    c.stiffness_factor = thickness_m / c.from_thickness_m;
    c.strength_factor = (pixel_m / c.from_pixel_m) * c.stiffness_factor;
  }
  Materials out = materials;
  for (PhaseMaterial& p : out.phase) {
    p.kn *= c.stiffness_factor;
    p.ks *= c.stiffness_factor;
  }
  out.wall_kn *= c.stiffness_factor;
  out.wall_ks *= c.stiffness_factor;
  for (ContactType t : all_contact_types) {
    ContactParams& row = out.contacts[t];
    row.kn *= c.stiffness_factor;
    row.ks *= c.stiffness_factor;
    row.bond_normal *= c.strength_factor;
    row.bond_shear *= c.strength_factor;
  }
  if (out.stone_contacts) {
    out.stone_contacts->bond_normal *= c.strength_factor;
    out.stone_contacts->bond_shear *= c.strength_factor;
  }
  if (c.calibrated) {
    out.pixel_mm = pixel_m * 1e3;
    out.thickness_mm = thickness_m * 1e3;
  }
  if (conversion) *conversion = c;
  return out;
}

specimen::Raster uniform_raster(int nx, int ny, double pixel_m, specimen::Phase phase) {
  if (nx < 1 || ny < 1)
    throw DemInputError(
        detail::format("uniform_raster: nx x ny is {} x {}, but both must be >= 1", nx, ny));
  check_size("uniform_raster", "pixel size", pixel_m);
  return specimen::Raster(nx, ny, pixel_m,
                          std::vector<specimen::Phase>(
                              static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), phase));
}

Model specimen_model(const specimen::Raster& raster, const Materials& materials,
                     const SpecimenModelOptions& options) {
  check_size("specimen_model", "options.thickness_m", options.thickness_m);
  if (!(std::isfinite(options.strength_scale) && options.strength_scale > 0.0))
    throw DemInputError(
        detail::format("specimen_model: options.strength_scale is {}, but must be finite and > 0",
                       options.strength_scale));
  Model model;
  model.thickness = options.thickness_m;
  model.contacts = materials.contacts;
  for (ContactType t : all_contact_types) {
    model.contacts[t].bond_normal *= options.strength_scale;
    model.contacts[t].bond_shear *= options.strength_scale;
  }
  for (Phase p : {Phase::aggregate, Phase::matrix}) {
    const PhaseMaterial& m = materials.phase[static_cast<std::size_t>(p)];
    model.ball[static_cast<std::size_t>(p)] = {m.kn, m.ks};
  }

  const int w = raster.width(), h = raster.height();
  constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> disk_of(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), none);
  const double d = raster.pixel_size_m();
  const double r = 0.5 * d;
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const specimen::Phase sp = raster.phase(col, row);
      if (sp != specimen::Phase::aggregate && sp != specimen::Phase::matrix) continue;
      const Phase phase = sp == specimen::Phase::aggregate ? Phase::aggregate : Phase::matrix;
      const PhaseMaterial& pm = materials.phase[static_cast<std::size_t>(phase)];
      if (!pm.present)
        throw DemInputError(detail::format(
            "{}: the specimen has {} pixels, but the materials file has no [{}] table",
            materials.source, to_string(phase), to_string(phase)));
      // Same convention as specimen::disk_seeds: x right, y up, origin at the raster centre.
      const double x = (col + 0.5 - 0.5 * w) * d;
      const double y = (0.5 * h - row - 0.5) * d;
      const std::int32_t grain = phase == Phase::aggregate ? raster.grain(col, row) : -1;
      disk_of[static_cast<std::size_t>(row) * static_cast<std::size_t>(w) +
              static_cast<std::size_t>(col)] = model.add_disk({x, y}, r, pm.density, phase, grain);
    }
  }
  if (model.disks.empty())
    throw DemInputError("specimen_model: the specimen has no aggregate or matrix pixel (no disk)");
  if (options.bonded) {
    auto at = [&](int col, int row) {
      return disk_of[static_cast<std::size_t>(row) * static_cast<std::size_t>(w) +
                     static_cast<std::size_t>(col)];
    };
    std::optional<specimen::MineralCells> cells;
    double factor = 1.0;
    if (materials.mineral_grains) {
      // A grain of exactly one pixel may come out a rounding below 1 (0.09 mm / 9e-5 m).
      const double cell_px = materials.mineral_grains->size_mm / (d * 1e3);
      if (!(cell_px >= 1.0 - 1e-9))
        throw DemInputError(detail::format(
            "{}: mineral_grains.size_mm is {} mm, below the pixel size {} mm: the lattice cannot "
            "resolve grains smaller than one disk",
            materials.source, materials.mineral_grains->size_mm, d * 1e3));
      cells = specimen::mineral_cells(w, h, std::max(1.0, cell_px), options.mineral_seed);
      factor = materials.mineral_grains->bond_factor;
    }
    const ContactParams& aa = model.contacts[ContactType::aggregate_aggregate];
    const auto bond = [&](int c0, int r0, int c1, int r1) {
      const std::size_t i = at(c0, r0), j = at(c1, r1);
      if (cells && raster.phase(c0, r0) == specimen::Phase::aggregate &&
          raster.phase(c1, r1) == specimen::Phase::aggregate &&
          cells->at(c0, r0) == cells->at(c1, r1))
        model.add_bond(i, j, factor * aa.bond_normal, factor * aa.bond_shear);
      else
        model.add_bond(i, j);
    };
    // Two aggregate pixels of different grains are a stone-on-stone contact: bonded with the
    // [stone_contacts] strengths when the file has them (> 0), else not bonded (the engine's
    // contact search finds the pair, which then carries compression and Coulomb friction only).
    const bool glued = materials.stone_contacts && (materials.stone_contacts->bond_normal > 0.0 ||
                                                    materials.stone_contacts->bond_shear > 0.0);
    const auto link = [&](int c0, int r0, int c1, int r1) {
      if (at(c1, r1) == none) return;
      const std::int32_t g0 = raster.grain(c0, r0), g1 = raster.grain(c1, r1);
      if (g0 == 0 || g1 == 0 || g0 == g1)
        bond(c0, r0, c1, r1);
      else if (glued)
        model.add_bond(at(c0, r0), at(c1, r1), materials.stone_contacts->bond_normal,
                       materials.stone_contacts->bond_shear);
    };
    for (int row = 0; row < h; ++row) {
      for (int col = 0; col < w; ++col) {
        if (at(col, row) == none) continue;
        if (col + 1 < w) link(col, row, col + 1, row);
        if (row + 1 < h) link(col, row, col, row + 1);
      }
    }
  }
  return model;
}

std::string materials_toml(const Materials& materials, const std::vector<std::string>& header) {
  std::string text;
  for (const std::string& line : header) text += "# " + line + "\n";
  if (!header.empty()) text += "\n";
  for (Phase p : {Phase::aggregate, Phase::matrix}) {
    const PhaseMaterial& m = materials.phase[static_cast<std::size_t>(p)];
    if (!m.present) continue;
    text += "[" + std::string(to_string(p)) + "]\n";
    text += "density_kg_per_m3 = " + exact(m.density) + "\n";
    text += "kn_N_per_m = " + exact(m.kn) + "\n";
    text += "ks_N_per_m = " + exact(m.ks) + "\n\n";
  }
  if (materials.has_wall) {
    text += "[wall]\nkn_N_per_m = " + exact(materials.wall_kn) +
            "\nks_N_per_m = " + exact(materials.wall_ks) + "\n\n";
  }
  const bool agg = materials.phase[0].present, mtx = materials.phase[1].present;
  struct Row {
    const char* name;
    ContactType type;
    bool used;
  };
  for (const Row& row : {Row{"AA", ContactType::aggregate_aggregate, agg},
                         Row{"MM", ContactType::matrix_matrix, mtx},
                         Row{"AM", ContactType::aggregate_matrix, agg && mtx}}) {
    if (!row.used) continue;
    const ContactParams& c = materials.contacts[row.type];
    text += std::string("[contact.") + row.name + "]\n";
    text += "friction_coefficient = " + exact(c.friction) + "\n";
    text += "bond_normal_N = " + exact(c.bond_normal) + "\n";
    text += "bond_shear_N = " + exact(c.bond_shear) + "\n\n";
  }
  text += "[contact.wall]\nfriction_coefficient = " +
          exact(materials.contacts[ContactType::aggregate_wall].friction) + "\n";
  if (materials.stone_contacts) {
    text += "\n[stone_contacts]\nbond_normal_N = " + exact(materials.stone_contacts->bond_normal) +
            "\nbond_shear_N = " + exact(materials.stone_contacts->bond_shear) + "\n";
  }
  if (materials.mineral_grains) {
    text += "\n[mineral_grains]\nsize_mm = " + exact(materials.mineral_grains->size_mm) +
            "\nbond_factor = " + exact(materials.mineral_grains->bond_factor) + "\n";
  }
  if (materials.pixel_mm || materials.thickness_mm) {
    text += "\n[calibration]\n";
    if (materials.pixel_mm) text += "pixel_mm = " + exact(*materials.pixel_mm) + "\n";
    if (materials.thickness_mm) text += "thickness_mm = " + exact(*materials.thickness_mm) + "\n";
  }
  return text;
}

}  // namespace mixlab::dem::lab
