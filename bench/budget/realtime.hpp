#pragma once
// The few POSIX real-time facilities the budget runner needs: a monotonic clock, absolute
// sleeps (so pacing does not drift) and pinning a thread to one core.
#include <cstdint>
#include <thread>

namespace dodge::bench {

std::int64_t monotonic_ns();
void sleep_until_ns(std::int64_t t_ns);
// False when the core does not exist or the call is refused (e.g. a 1-core container).
bool pin_to_core(std::thread& thread, int core);

inline double ns_to_ms(std::int64_t ns) { return static_cast<double>(ns) * 1e-6; }

}  // namespace dodge::bench
