#include "physics/parallel.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#if defined(__linux__)
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

namespace nebula {

namespace {

int threadsFromEnvironment()
{
    if (const char* text = std::getenv("NEBULA_THREADS")) {
        char* end = nullptr;
        const long n = std::strtol(text, &end, 10);
        if (end != text && *end == '\0' && n > 0) return int(std::min(n, 4096L));
    }
    return int(std::max(1u, std::thread::hardware_concurrency()));
}

void lowerThisThreadsPriority()
{
#if defined(__linux__)
    // Linux's nice value is per thread: this leaves the caller's own priority alone.
    setpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid)), 19);
#endif
}

}  // namespace

int processThreadCount()
{
    static const int threads = threadsFromEnvironment();
    return threads;
}

void parallelFor(int64_t count, const std::function<void(int64_t)>& body,
                 const ParallelOptions& options)
{
    if (count <= 0) return;
    const int wanted = options.threads > 0 ? options.threads : processThreadCount();
    const int threads = int(std::max<int64_t>(1, std::min<int64_t>(wanted, count)));
    std::atomic<int64_t> next{0};
    std::atomic<bool> failed{false};
    std::exception_ptr firstError;
    std::mutex errorMutex;
    auto work = [&] {
        try {
            for (int64_t i; !failed.load(std::memory_order_relaxed) && (i = next++) < count;)
                body(i);
        } catch (...) {
            std::lock_guard<std::mutex> lock(errorMutex);
            if (!firstError) firstError = std::current_exception();
            failed = true;
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(size_t(threads - 1));
    for (int t = 1; t < threads; ++t) {
        try {
            pool.emplace_back([&] {
                if (options.background) lowerThisThreadsPriority();
                work();
            });
        } catch (const std::system_error&) {
            break;  // no more threads to be had: the ones running (and the caller) do the rest
        }
    }
    work();
    for (std::thread& thread : pool) thread.join();
    if (firstError) std::rethrow_exception(firstError);
}

}  // namespace nebula
