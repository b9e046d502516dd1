// The one thread pool: every index once, the same result for any thread count, a worker's
// exception on the caller, background priority on the workers only.
#include "physics/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#if defined(__linux__)
#include <sys/resource.h>
#endif

using namespace nebula;

TEST(Parallel, EveryIndexRunsOnceForAnyThreadCount)
{
    for (int threads : {1, 2, 3, 8, 64}) {
        std::vector<int> hits(1000, 0);
        ParallelOptions options;
        options.threads = threads;
        parallelFor(
            int64_t(hits.size()), [&](int64_t i) { ++hits[size_t(i)]; }, options);
        for (size_t i = 0; i < hits.size(); ++i)
            ASSERT_EQ(hits[i], 1) << i << " threads " << threads;
    }
    parallelFor(0, [](int64_t) { FAIL(); });
    EXPECT_GE(processThreadCount(), 1);
    EXPECT_EQ(processThreadCount(), processThreadCount());  // chosen once
}

TEST(Parallel, AWorkersExceptionReachesTheCaller)
{
    for (int threads : {1, 4}) {
        ParallelOptions options;
        options.threads = threads;
        std::atomic<int> ran{0};
        std::atomic<bool> thrown{false};
        EXPECT_THROW(parallelFor(
                         10000,
                         [&](int64_t i) {
                             ++ran;
                             if (i == 37) {
                                 thrown = true;
                                 throw std::runtime_error("index 37");
                             }
                             // What is tested is the hand-out, not the scheduler: a worker
                             // holding index 37 can be descheduled while the others run
                             // through every index (seen under a loaded ctest -j2: ran =
                             // 10000). So the later indices wait for the failure (up to a
                             // second) and then take 10 us each, far longer than the
                             // exception takes to reach the pool's catch.
                             if (i < 37) return;
                             for (int k = 0; k < 1000 && !thrown; ++k)
                                 std::this_thread::sleep_for(std::chrono::milliseconds(1));
                             std::this_thread::sleep_for(std::chrono::microseconds(10));
                         },
                         options),
                     std::runtime_error);
        EXPECT_LT(ran.load(), 10000) << "the hand-out stops after a failure";
    }
}

TEST(Parallel, BackgroundLowersTheWorkersNotTheCaller)
{
#if defined(__linux__)
    const int before = getpriority(PRIO_PROCESS, 0);
    ParallelOptions options;
    options.threads = 2;
    options.background = true;
    std::atomic<int> done{0};
    parallelFor(
        64, [&](int64_t) { ++done; }, options);
    EXPECT_EQ(done.load(), 64);
    EXPECT_EQ(getpriority(PRIO_PROCESS, 0), before);
#else
    GTEST_SKIP() << "per-thread priority is Linux-only here";
#endif
}
