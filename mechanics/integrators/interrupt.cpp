#include "mechanics/integrators/interrupt.hpp"

#include <atomic>

namespace bearingsim::mechanics {

namespace {
std::atomic<bool> g_interrupt{false};
static_assert(std::atomic<bool>::is_always_lock_free, "a signal handler sets it");
}  // namespace

void request_interrupt() noexcept {
  g_interrupt.store(true);
}
void clear_interrupt() noexcept {
  g_interrupt.store(false);
}
bool interrupt_requested() noexcept {
  return g_interrupt.load();
}

}  // namespace bearingsim::mechanics
