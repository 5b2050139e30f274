// One request to stop, for what can run long inside a single call (an `ngspice -b` child,
// one CVODE step between output times): set by the run's SIGINT/SIGTERM handler
// (async-signal-safe: a lock-free atomic), read by those solvers, held until
// clear_interrupt().
#pragma once

#include <atomic>

namespace bearingsim::support {

inline std::atomic<bool> interrupt_flag{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler sets it");

inline void request_interrupt() noexcept {
  interrupt_flag.store(true);
}
inline void clear_interrupt() noexcept {
  interrupt_flag.store(false);
}
inline bool interrupt_requested() noexcept {
  return interrupt_flag.load();
}

}  // namespace bearingsim::support
