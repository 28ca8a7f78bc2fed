#pragma once
// From a specimen (phase raster) and a materials file to a DEM Model (seed section 3.3,
// docs/design.md "Specimens" and "Units and conventions").
//
// Every aggregate or matrix pixel becomes a disk of diameter d = pixel size at the pixel centre
// (specimen::disk_seeds: x right, y up, origin at the raster centre); void and outside pixels make
// none. Each pair of 4-neighbour pixels that are both disks gets a contact bond of the pair's
// contact type (AA inside a grain, MM, AM at the interface) with the table's strengths. Two
// aggregate pixels of different grains (touching stones, raster.h) are a stone-on-stone contact,
// an AA contact (AA stiffness and friction) where the skeleton concentrates force: bonded with the
// materials' [stone_contacts] strengths (the binder film between the stones) when the file has
// them, else unbonded (compression and friction only).
// Disks keep their grain id (matrix: -1).
//
// Mineral grains (materials [mineral_grains], optional): the raster is tessellated into mineral
// cells of size_mm (specimen::mineral_cells, cell_px = size / pixel size, seeded with
// SpecimenModelOptions::mineral_seed), and an AA bond whose two pixels lie in one cell gets
// bond_factor x the AA strengths (x strength_scale); AA bonds across a cell boundary, MM and AM
// bonds keep the table's. This is the grain-based model of Potyondy (2010) on the pixel lattice:
// stronger (or, with a large factor, practically unbreakable) grains that interlock along
// polygonal boundaries (docs/calibration.md "Mineral grains"). A file without the table gives the
// same model as before, bit for bit.
//
// Resolution: contact-bond strengths are forces. At a given stress the force a bond carries, and
// so the strength it needs, scales with the contact width d and the thickness t; the contact
// stiffness for a given modulus scales with t only (square lattice: Kn = E t). A materials file
// whose [calibration] records pixel_mm = d0 and thickness_mm = t0 is therefore converted for a
// specimen at (d, t) by
//   bond strengths   x (d / d0) (t / t0)
//   ball and wall stiffnesses x (t / t0)
// and the conversion is reported (ResolutionConversion) so that run.json can say so. A file
// without [calibration] is used as given (factors 1, `calibrated` false).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "mixlab/dem/materials.h"
#include "mixlab/dem/model.h"
#include "mixlab/dem/specimen/raster.h"

namespace mixlab::dem::lab {

/// What at_resolution() did to a materials file.
struct ResolutionConversion {
  bool calibrated = false;        // the file had [calibration] pixel_mm (and thickness_mm)
  double from_pixel_m = 0.0;      // m, as calibrated (0 when not recorded)
  double from_thickness_m = 0.0;  // m
  double to_pixel_m = 0.0;        // m, of the specimen
  double to_thickness_m = 0.0;    // m
  double strength_factor = 1.0;   // (d/d0)(t/t0)
  double stiffness_factor = 1.0;  // t/t0
};

/// The materials converted to pixel size `pixel_m` and thickness `thickness_m` (both m, > 0) as
/// described above. A file that records pixel_mm but not thickness_mm is taken to have been
/// calibrated at `thickness_m` (factor 1 for the thickness), and vice versa. The returned
/// Materials record the new pixel_mm and thickness_mm. Throws DemInputError for a size that is
/// not finite and > 0.
Materials at_resolution(const Materials& materials, double pixel_m, double thickness_m,
                        ResolutionConversion* conversion = nullptr);

struct SpecimenModelOptions {
  double thickness_m = 0.05;  // out-of-plane thickness t (the IDT specimen is 50 mm thick)
  bool bonded = true;         // contact bonds between 4-neighbours
  /// Multiply every bond strength by this (e.g. 1e6 for "unbreakable" bonds when calibrating the
  /// stiffness, or 10 for the seed's internal-force runs without breakage). > 0.
  double strength_scale = 1.0;
  /// Seed of the mineral-cell tessellation (used only when the materials have [mineral_grains]).
  std::uint64_t mineral_seed = 1;
};

/// The disks and bonds of `raster` with `materials` (already at the raster's resolution; see
/// at_resolution). Walls are added by the test protocols (protocol.h). Throws DemInputError when
/// the raster has no disk, or a phase the specimen contains has no table in the materials file,
/// or the mineral grains are smaller than one pixel (the lattice cannot resolve them).
Model specimen_model(const specimen::Raster& raster, const Materials& materials,
                     const SpecimenModelOptions& options = {});

/// An nx x ny all-`phase` rectangular raster with the given pixel size (the lattice specimen of
/// `--specimen lattice:nx=N,ny=N,pixel_mm=P`). Throws DemInputError for nx or ny < 1.
specimen::Raster uniform_raster(int nx, int ny, double pixel_m,
                                specimen::Phase phase = specimen::Phase::matrix);

/// The TOML text of `materials` in the format of materials.h (parse_materials reads it back to the
/// same values, to the 17 significant digits written). `header` lines are written as comments.
std::string materials_toml(const Materials& materials, const std::vector<std::string>& header = {});

}  // namespace mixlab::dem::lab
