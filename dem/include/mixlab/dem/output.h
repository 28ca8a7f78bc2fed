#pragma once
// Files a run writes: VTK XML PolyData snapshots (.vtp, open in ParaView) and CSV time series.
// Both are written atomically: to a temporary file beside the target, then renamed over it, so a
// reader never sees a half-written file. Errors throw DemOutputError naming the path.
//
// .vtp layout (ASCII, VTK XML PolyData 0.1):
//   points 0..N-1: disk centres (z = 0), vertices; point data radius (m), velocity (m/s, 3-vector),
//     force (N, net contact force), spin (rad/s), phase (0 aggregate, 1 matrix), grain id;
//   points N..N+C-1: contact points; lines from each contact's i to its j (wall contacts: from the
//     disk to the contact point on the wall); cell data fn, fs, max_force (N), type (ContactType
//     as integer), bonded (0/1), broke (BondOutcome as integer).
// Time series CSV: step, time_s, then per wall <name>_fx_N, _fy_N, _ux_m, _uy_m, per group the
// same, intact_<AA|MM|AM>, and the energies in J (kinetic, elastic, boundary_work, damping,
// friction, breakage, imbalance).
#include <filesystem>
#include <string>

#include "mixlab/dem/measure.h"

namespace mixlab::dem {

std::string vtp_text(const Snapshot& snapshot);
std::string time_series_csv(const TimeSeries& series);

void write_vtp(const Snapshot& snapshot, const std::filesystem::path& path);
void write_time_series_csv(const TimeSeries& series, const std::filesystem::path& path);

}  // namespace mixlab::dem
