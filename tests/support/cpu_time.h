// CPU seconds of this thread (CLOCK_THREAD_CPUTIME_ID) or process for timing tests: other
// processes sharing the cores stretch the wall time, much less this.
#pragma once
#include <time.h>

namespace vibrobed::test {

inline double cpuSeconds(clockid_t clock = CLOCK_THREAD_CPUTIME_ID) {
  timespec t{};
  clock_gettime(clock, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

}  // namespace vibrobed::test
