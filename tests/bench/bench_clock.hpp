#pragma once
// Wall and process CPU clocks of the benchmark programs (seconds). On llvmpipe the process CPU time counts
// all of the driver's threads: the work done, when the machine is shared.

#include <time.h>

#include <chrono>

namespace bench {

inline double wall_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
inline double cpu_now_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace bench
