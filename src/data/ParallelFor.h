#pragma once
// Runs body(i) for i in [0, count) on all cores (at most 16). Every i must write only its own
// outputs, so results cannot depend on the number of threads or on their timing.

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace nebula {

template <class Body>
void parallelForEach(int count, Body body)
{
    std::atomic<int> next{0};
    auto work = [&]() {
        for (int i = next++; i < count; i = next++) body(i);
    };
    const int threadCount = int(std::clamp(std::thread::hardware_concurrency(), 1u, 16u));
    std::vector<std::thread> threads;
    for (int t = 1; t < std::min(threadCount, count); ++t) threads.emplace_back(work);
    work();
    for (std::thread& t : threads) t.join();
}

}  // namespace nebula
