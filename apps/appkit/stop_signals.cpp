#include "appkit/stop_signals.h"

namespace mixlab::apps {
namespace {
volatile std::sig_atomic_t received_signal = 0;
extern "C" void record_stop_signal(int signal_number) {
  received_signal = signal_number;
}
}  // namespace

StopSignals::StopSignals() {
  received_signal = 0;
  struct sigaction action {};
  action.sa_handler = record_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &old_int_);
  sigaction(SIGTERM, &action, &old_term_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

int stop_signal() {
  return static_cast<int>(received_signal);
}

}  // namespace mixlab::apps
