#include "data/MemoryBudget.h"

#include <cerrno>
#include <cstdlib>
#include <limits>

#include <unistd.h>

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

}  // namespace

std::uint64_t saturatingMultiply(std::uint64_t a, std::uint64_t b)
{
    std::uint64_t product = 0;
    return __builtin_mul_overflow(a, b, &product) ? std::numeric_limits<std::uint64_t>::max() : product;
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
    return {physicalMemoryBytes() / 2, "half of the physical memory; set NEBULA_MEMORY_BUDGET_MIB to change it"};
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
