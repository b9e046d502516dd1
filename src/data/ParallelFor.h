#pragma once
// Runs body(i) for i in [0, count) on the process's threads (physics/parallel.h: NEBULA_THREADS
// or every core), at most 16 as before. Every i must write only its own outputs, so results cannot
// depend on the number of threads or on their timing. An exception from body reaches the caller.

#include <algorithm>

#include "physics/parallel.h"

namespace nebula {

template <class Body>
void parallelForEach(int count, Body body)
{
    ParallelOptions options;
    options.threads = std::min(processThreadCount(), 16);
    parallelFor(
        count, [&](int64_t i) { body(int(i)); }, options);
}

}  // namespace nebula
