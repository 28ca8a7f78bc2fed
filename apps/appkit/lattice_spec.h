#pragma once
// The lattice specimen typed on the command line, "lattice:nx=N,ny=N,pixel_mm=P[,phase=matrix|
// aggregate]": nx x ny disks of diameter P mm on the square grid of dem/lattice.h. `mixlab dem ucs`
// and `mixlab lab ucs` both read --specimen through parse_lattice_spec, so they accept and refuse
// the same texts with the same messages.
#include <cstddef>
#include <string>

#include "mixlab/dem/lattice.h"

namespace mixlab::apps {

/// The disks along each axis that a lattice text may give.
///  - At least 2: a lattice of one row has no bond between the platens (its load is the walls'
///    contact with one disk, not Kn/t), and one of one column no bond across the load.
///  - At most 100,000: a bound on the text, not on memory. It keeps nx and ny far inside the
///    `int` of the lab's raster and nx x ny exact in a double, so that a slip such as nx=1e12 is
///    refused naming nx. What a lattice may allocate is bounded by the size check that follows
///    (appkit/limits.h: the engine's 2^28-disk cap and the memory limit, which refuse 4000 x 4000
///    on a machine with less than about 45 GiB to spare): one rule for the size, set by the
///    machine, where a per-axis bound tight enough to stand for memory would refuse a harmless
///    5000 x 2 strip.
inline constexpr std::size_t kMinLatticeDisks = 2;
inline constexpr std::size_t kMaxLatticeDisks = 100000;

/// "lattice:nx=N,ny=N,pixel_mm=P[,phase=matrix|aggregate]" -> LatticeSpec with spacing P mm (in m),
/// the phase (matrix by default) and the default thickness and bonds, which the caller sets.
/// Refuses with std::invalid_argument, starting with `option` (the message names the key): a text
/// not starting "lattice:", the KEY=VALUE mistakes of appkit/key_values.h (unknown or repeated
/// key, cell without '='), a missing nx, ny or pixel_mm, nx or ny not a whole number in
/// kMinLatticeDisks..kMaxLatticeDisks, a pixel_mm that is not a finite number > 0, a phase other
/// than matrix or aggregate, and a lattice whose disks or memory exceed check_specimen_size
/// (appkit/limits.h); all before anything is allocated.
dem::LatticeSpec parse_lattice_spec(const std::string& option, const std::string& text);

}  // namespace mixlab::apps
