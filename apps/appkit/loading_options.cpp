#include "appkit/loading_options.h"

#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "mixlab/dem/errors.h"
#include "mixlab/dem/model.h"

namespace mixlab::apps {

namespace lab = mixlab::dem::lab;

LoadingArgs::LoadingArgs() {
  const lab::LabOptions o;
  velocity_mm_s = o.velocity * 1e3;
  fast_velocity_mm_s = o.fast_velocity * 1e3;
  quiet_steps = o.quiet_steps;
  stop_fraction = o.stop_fraction;
  max_steps = o.max_steps;
  record_every = o.record_every;
  time_step_s = o.time_step;
  no_density_scaling = !o.density_scaling;
  damping = o.damping;
  safety = o.safety;
  threads = o.threads;
}

void add_loading_options(CLI::App& c, LoadingArgs& a, unsigned which) {
  if (which & loading_velocity)
    c.add_option("--velocity-mm-s", a.velocity_mm_s, "top platen velocity (numerical rate)")
        ->capture_default_str();
  if (which & loading_quiet_interval) {
    c.add_option("--fast-velocity-mm-s", a.fast_velocity_mm_s,
                 "quiet-interval loading: this velocity while no bond has broken for --quiet-steps "
                 "steps, --velocity-mm-s after a break (0 = off)")
        ->capture_default_str();
    c.add_option("--quiet-steps", a.quiet_steps,
                 "steps at --velocity-mm-s after each bond break (with --fast-velocity-mm-s)")
        ->capture_default_str();
  }
  if (which & loading_stop_fraction)
    c.add_option("--stop-fraction", a.stop_fraction,
                 "stop when the load falls below this fraction of the peak")
        ->capture_default_str();
  if (which & loading_max_steps)
    c.add_option("--max-steps", a.max_steps, "give up a test after this many steps")
        ->capture_default_str();
  if (which & loading_record_every)
    c.add_option("--record-every", a.record_every, "steps between recorded points")
        ->capture_default_str();
  if (which & loading_time_step) {
    c.add_option("--time-step-s", a.time_step_s, "time step (0 = --safety x median critical step)")
        ->capture_default_str();
    c.add_flag("--no-density-scaling", a.no_density_scaling,
               "real masses (the time step is then the stable one)");
  }
  if (which & loading_damping)
    c.add_option("--damping", a.damping, "local damping coefficient")->capture_default_str();
  if (which & loading_safety)
    c.add_option("--safety", a.safety, "time step / each disk's critical step (density scaling)")
        ->capture_default_str();
  if (which & loading_threads)
    c.add_option("--threads", a.threads, "OpenMP threads (0 = default)")->capture_default_str();
}

lab::LabOptions to_lab_options(const LoadingArgs& a) {
  lab::LabOptions o;
  o.velocity = a.velocity_mm_s * 1e-3;
  o.fast_velocity = a.fast_velocity_mm_s * 1e-3;
  o.quiet_steps = a.quiet_steps;
  o.stop_fraction = a.stop_fraction;
  o.max_steps = a.max_steps;
  o.record_every = a.record_every;
  o.time_step = a.time_step_s;
  o.density_scaling = !a.no_density_scaling;
  o.damping = a.damping;
  o.safety = a.safety;
  o.threads = a.threads;
  return o;
}

namespace {

// The option and the value given of each LabOptions field run_lab_test's check names ("velocity
// is ..."); empty when the field is not one of the group's.
std::string option_of(const std::string& field, const LoadingArgs& a) {
  const auto named = [](const char* option, auto value) {
    return fmt::format("{} {}", option, value);
  };
  if (field == "velocity") return named("--velocity-mm-s", a.velocity_mm_s);
  if (field == "fast_velocity") return named("--fast-velocity-mm-s", a.fast_velocity_mm_s);
  if (field == "quiet_steps") return named("--quiet-steps", a.quiet_steps);
  if (field == "stop_fraction") return named("--stop-fraction", a.stop_fraction);
  if (field == "max_steps") return named("--max-steps", a.max_steps);
  if (field == "record_every") return named("--record-every", a.record_every);
  if (field == "time_step") return named("--time-step-s", a.time_step_s);
  if (field == "damping") return named("--damping", a.damping);
  if (field == "safety") return named("--safety", a.safety);
  return {};
}

}  // namespace

void check_loading_args(const LoadingArgs& a) {
  const std::string who = "run_lab_test: ";
  try {
    lab::check_options(to_lab_options(a));
  } catch (const dem::DemInputError& e) {
    const std::string text = e.what();
    const std::string reason = text.rfind(who, 0) == 0 ? text.substr(who.size()) : text;
    const std::string option = option_of(reason.substr(0, reason.find(' ')), a);
    if (option.empty()) throw;  // a check of a field the group does not offer
    throw std::invalid_argument(option + ": " + reason);
  }
}

}  // namespace mixlab::apps
