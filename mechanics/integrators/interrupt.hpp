// Asks a long integration step to stop (docs/model.md §5.3): a CVODE step between two
// output times can run for minutes (or stall), and the run's loop only sees a signal
// between steps. Set from a signal handler (async-signal-safe: a lock-free atomic), it holds
// until clear_interrupt(); CVODE's right-hand side then fails at once and the step throws
// Interrupted, with the model back at the last state the solver accepted.
#pragma once

#include <stdexcept>

namespace bearingsim::mechanics {

void request_interrupt() noexcept;
void clear_interrupt() noexcept;
bool interrupt_requested() noexcept;

struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace bearingsim::mechanics
