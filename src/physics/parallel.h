#pragma once
// One small thread pool for the whole program (in the spirit of pbrt-v4's util/parallel):
// parallelFor hands the indices [0, count) out one at a time to a fixed number of threads, the
// calling thread among them, and returns when all are done. An exception thrown by body on any
// thread stops the hand-out and is rethrown on the caller (the first one; the others are
// dropped), instead of std::terminate. Every body(i) must write only its own outputs, so a
// result cannot depend on the number of threads or on their timing; tests check that.
// No GL, no OSG: src/data and everything above use it too.

#include <cstdint>
#include <functional>

namespace nebula {

// The number of threads parallelFor uses by default, chosen once per process: the environment
// variable NEBULA_THREADS (a positive integer) when set, else std::thread::hardware_concurrency()
// (at least 1).
int processThreadCount();

struct ParallelOptions {
    int threads = 0;          // > 0: at most this many; 0: processThreadCount()
    bool background = false;  // the extra worker threads run at the lowest CPU priority (Linux:
                              // nice 19 on those threads only), so interactive work goes first
};

void parallelFor(int64_t count, const std::function<void(int64_t)>& body,
                 const ParallelOptions& options = {});

}  // namespace nebula
