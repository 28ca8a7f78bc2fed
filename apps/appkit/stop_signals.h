#pragma once
// SIGINT and SIGTERM for runs that can stop cleanly (checkpointed `dem ucs` and `lab` runs): while
// a StopSignals lives, either signal only records its number; the run polls stop_signal() between
// steps, writes a final checkpoint and returns. The previous handlers come back when it is
// destroyed. The recorded number is the one piece of process-wide state a handler may touch (a
// lock-free sig_atomic_t), so it lives here in apps/, never in a library.
#include <csignal>

namespace mixlab::apps {

class StopSignals {
 public:
  StopSignals();  // clears the recorded signal and installs the handler
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

/// The number of the SIGINT or SIGTERM received since the last StopSignals was made; 0 if none.
int stop_signal();

}  // namespace mixlab::apps
