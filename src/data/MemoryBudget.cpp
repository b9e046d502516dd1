#include "data/MemoryBudget.h"

#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <limits>

namespace nebula {

namespace {

constexpr std::uint64_t kMiB = std::uint64_t(1) << 20;

std::uint64_t physicalMemoryBytes()
{
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long pageSize = ::sysconf(_SC_PAGESIZE);
    if (pages <= 0 || pageSize <= 0) return std::uint64_t(4) << 30;  // unknown: assume 4 GiB
    return saturatingMultiply(std::uint64_t(pages), std::uint64_t(pageSize));
}

// What this process may really have: physical memory, or less under `ulimit -v` / `-d` or a
// container's cgroup limit (memory.max), where allocations fail long before RAM runs out.
std::uint64_t availableMemoryBytes(std::string& limitedBy)
{
    std::uint64_t bytes = physicalMemoryBytes();
    limitedBy = "physical memory";
    for (int resource : {RLIMIT_AS, RLIMIT_DATA}) {
        struct rlimit limit {};
        if (::getrlimit(resource, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY &&
            std::uint64_t(limit.rlim_cur) < bytes) {
            bytes = std::uint64_t(limit.rlim_cur);
            limitedBy = resource == RLIMIT_AS ? "address-space limit (ulimit -v)"
                                              : "data limit (ulimit -d)";
        }
    }
    std::ifstream cgroup("/sys/fs/cgroup/memory.max");  // cgroup v2; "max" when unlimited
    unsigned long long cgroupBytes = 0;
    if (cgroup >> cgroupBytes && cgroupBytes > 0 && cgroupBytes < bytes) {
        bytes = cgroupBytes;
        limitedBy = "cgroup memory limit";
    }
    return bytes;
}

}  // namespace

std::uint64_t saturatingMultiply(std::uint64_t a, std::uint64_t b)
{
    std::uint64_t product = 0;
    return __builtin_mul_overflow(a, b, &product) ? std::numeric_limits<std::uint64_t>::max()
                                                  : product;
}

std::uint64_t saturatingAdd(std::uint64_t a, std::uint64_t b)
{
    std::uint64_t sum = 0;
    return __builtin_add_overflow(a, b, &sum) ? std::numeric_limits<std::uint64_t>::max() : sum;
}

MemoryBudget memoryBudget()
{
    if (const char* text = std::getenv("NEBULA_MEMORY_BUDGET_MIB"); text && *text) {
        char* end = nullptr;
        errno = 0;
        const unsigned long long mib = std::strtoull(text, &end, 10);
        if (errno == 0 && *end == '\0' && mib > 0 && text[0] != '-')
            return {saturatingMultiply(mib, kMiB), "NEBULA_MEMORY_BUDGET_MIB"};
    }
    std::string limitedBy;
    const std::uint64_t available = availableMemoryBytes(limitedBy);
    return {available / 2,
            "half of the " + limitedBy + "; set NEBULA_MEMORY_BUDGET_MIB to change it"};
}

std::string formatMiB(std::uint64_t bytes)
{
    if (bytes == std::numeric_limits<std::uint64_t>::max()) return "more than 16 EiB";
    return std::to_string(bytes / kMiB + (bytes % kMiB ? 1 : 0)) + " MiB";
}

std::string memoryBudgetProblem(std::uint64_t bytes, const std::string& what)
{
    const MemoryBudget budget = memoryBudget();
    if (bytes <= budget.bytes) return std::string();
    return what + " needs " + formatMiB(bytes) + " of memory; the budget is " +
           std::to_string(budget.bytes / kMiB) + " MiB (" + budget.origin + ")";
}

}  // namespace nebula
