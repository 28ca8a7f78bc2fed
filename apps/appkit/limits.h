#pragma once
// Size limits checked before a command allocates: a specimen (its raster, disks and bonds), a
// sweep (its runs) or an option product (bootstrap replicates x sample size) is estimated from the
// inputs alone, and refused with std::invalid_argument (exit 2) in one line that gives the
// estimate and the limit when it would not fit (docs/reliability.md "Limits").
//
// The memory limit is MIXLAB_MEMORY_LIMIT_GB when set, else half of the memory the kernel reports
// as available (MemAvailable in /proc/meminfo; half the physical memory where that is missing).
// It is read from the environment and the system each time memory_limit() is called: no
// process-wide state.
#include <cstdint>
#include <string>

namespace mixlab::apps {

/// The memory a command may plan for, and where that figure comes from.
struct MemoryLimit {
  double bytes = 0.0;
  std::string source;  // "MIXLAB_MEMORY_LIMIT_GB=4" or "half of MemAvailable 22.1 GiB"
};

/// MIXLAB_MEMORY_LIMIT_GB (a number > 0; std::invalid_argument naming the variable otherwise), or
/// half of MemAvailable, or half of the physical memory (sysconf).
MemoryLimit memory_limit();

/// What a specimen will take, estimated from its box before anything is allocated.
struct SpecimenEstimate {
  double pixels = 0.0;  // the raster box (width x height)
  double disks = 0.0;   // pixels inside the geometry (every one may become a disk)
  double bonds = 0.0;   // 4-neighbour pairs inside: about 2 per disk
  double bytes = 0.0;   // peak resident memory the build (and run) is estimated to need
};

/// Measured costs (docs/reliability.md "Limits" gives the runs): peak resident memory grows by
/// about 3.0 KB per disk in a DEM lab run (`lab idt` on uniform specimens of 7,860 to 125,676
/// disks; the raster included) and by about 100 bytes per box pixel in `mixlab specimen`, which
/// builds no DEM model; kBaseBytes is the program itself with its libraries.
inline constexpr double kDemBytesPerDisk = 3000.0;
inline constexpr double kRasterBytesPerPixel = 100.0;
inline constexpr double kBaseBytes = 64.0 * 1024 * 1024;

/// The engine's contact indices are 32-bit, and a disk's adjacency entry stores its contact index
/// shifted left by one (dem/src/simulation.cpp), so a model may hold fewer than 2^31 contacts.
/// With up to 8 contacts (bonds and neighbour candidates) per disk on the pixel lattice, that
/// caps a specimen at 2^31 / 8 disks whatever the memory.
inline constexpr double kMaxDisks = 268435456.0;  // 2^28

/// Bootstrap replicates x sample size that `fit --bootstrap/--gof-bootstrap` accepts: every
/// replicate refits every distribution to a new sample (docs/reliability.md "Limits" gives the
/// measured rate).
inline constexpr double kMaxBootstrapValues = 1e8;

/// Runs a sweep (variability, blend) accepts: each is a DEM IDT test of seconds to hours, so more
/// than this is a typing slip, and the run list alone would take gigabytes.
inline constexpr double kMaxSweepRuns = 1e5;

/// A width x height box of which `inside_fraction` lies inside the specimen; `dem` says whether
/// a DEM model (disks, bonds, contacts) is built from it, or only the raster and its files.
SpecimenEstimate estimate_specimen(double width_px, double height_px, double inside_fraction,
                                   bool dem);

/// Throws std::invalid_argument "WHAT: about N disks and M bonds need about X GiB, above the
/// memory limit of Y GiB (SOURCE; set MIXLAB_MEMORY_LIMIT_GB to change it)" when the estimate
/// exceeds the limit, or names kMaxDisks when the disks do.
void check_specimen_size(const std::string& what, const SpecimenEstimate& estimate);

/// Throws std::invalid_argument "WHAT: N COUNTED ..., above the limit of CAP (WHY)" when count >
/// cap (a sweep's runs, bootstrap replicates x sample size).
void check_count(const std::string& what, double count, double cap, const std::string& counted,
                 const std::string& why);

/// "1.5 GiB" / "320 MiB": a byte count for a message.
std::string bytes_text(double bytes);

}  // namespace mixlab::apps
