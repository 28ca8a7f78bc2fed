#pragma once
// The loading options of the commands that run lab tests (mixlab lab, bench lab, forces,
// variability, blend, cracks, calibrate): one declaration of --velocity-mm-s and its siblings, in
// the command line's units, mapped onto dem::lab::LabOptions. Their defaults are LabOptions'
// (converted) and their checks the library's (dem::lab::check_options): neither is restated here.
#include <cstddef>

#include <CLI/CLI.hpp>

#include "mixlab/dem/lab/protocol.h"

namespace mixlab::apps {

/// The command-line values of dem::lab::LabOptions. A default-constructed LoadingArgs holds
/// LabOptions' defaults, converted to these units. A command whose documented default differs
/// (a rate or step budget it was calibrated or timed at) sets that value, with the reason, where
/// it default-initialises its LoadingArgs; add_loading_options then shows it as the default.
struct LoadingArgs {
  double velocity_mm_s;       // mm/s, LabOptions::velocity (a numerical rate), > 0
  double fast_velocity_mm_s;  // mm/s, LabOptions::fast_velocity: 0 = off, else > velocity_mm_s
  std::size_t quiet_steps;    // LabOptions::quiet_steps, >= 1
  double stop_fraction;       // LabOptions::stop_fraction, in (0, 1)
  std::size_t max_steps;      // LabOptions::max_steps, >= 1
  std::size_t record_every;   // steps, LabOptions::record_every, >= 1
  double time_step_s;         // s, LabOptions::time_step: 0 = safety x median critical step
  bool no_density_scaling;    // !LabOptions::density_scaling
  double damping;             // LabOptions::damping (local damping alpha), in [0, 1)
  double safety;              // LabOptions::safety, in (0, 1]
  int threads;                // LabOptions::threads: OpenMP threads, 0 = the default

  LoadingArgs();  // LabOptions{}'s values
};

/// Which of the group's options a command offers; the others keep their LoadingArgs values. A
/// command offers those its protocol lets the user change (bench lab times a fixed protocol, the
/// analyses record only velocity and step budget in their sweep configurations).
enum LoadingOption : unsigned {
  loading_velocity = 1u << 0,        // --velocity-mm-s
  loading_quiet_interval = 1u << 1,  // --fast-velocity-mm-s, --quiet-steps
  loading_stop_fraction = 1u << 2,   // --stop-fraction
  loading_max_steps = 1u << 3,       // --max-steps
  loading_record_every = 1u << 4,    // --record-every
  loading_time_step = 1u << 5,       // --time-step-s, --no-density-scaling
  loading_damping = 1u << 6,         // --damping
  loading_safety = 1u << 7,          // --safety
  loading_threads = 1u << 8,         // --threads
  loading_all = (1u << 9) - 1u,
};

/// Adds the options of `which` (LoadingOption bits) to `command`, bound to `args`, each with its
/// help text and, as its default, the value `args` holds now.
void add_loading_options(CLI::App& command, LoadingArgs& args, unsigned which = loading_all);

/// The LabOptions of `args` (mm/s to m/s); every other field as in LabOptions{}.
dem::lab::LabOptions to_lab_options(const LoadingArgs& args);

/// Refuses, before any work, the values run_lab_test would refuse, with std::invalid_argument
/// (exit 2) of one line naming the option and the value given, then the library's reason (in its
/// units): "--velocity-mm-s 0: velocity is 0 m/s, but must be finite and > 0". The reason comes
/// from dem::lab::check_options, the check run_lab_test begins with.
void check_loading_args(const LoadingArgs& args);

}  // namespace mixlab::apps
