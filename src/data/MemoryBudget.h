#pragma once
// How much memory a file may make us allocate. Sizes come from files (a 16 KB nebula file can
// declare 1024^3 levels; a scene 16384^2 pixels or 100 000 nebulae), so every allocation a file
// drives is checked against this budget BEFORE it is made, and refused with a message saying
// what the file asks for and what there is, instead of std::bad_alloc or the OOM killer.
//
// The budget: NEBULA_MEMORY_BUDGET_MIB (MiB, a positive integer) when set, otherwise half of the
// physical memory (sysconf), or of the address-space / data rlimit or the cgroup's memory.max
// when one is lower: the rest is for the OS, the GL driver and everything else running.

#include <cstdint>
#include <string>

namespace nebula {

struct MemoryBudget {
    std::uint64_t bytes = 0;
    std::string origin;  // "NEBULA_MEMORY_BUDGET_MIB" or "half of the physical memory; ..."
};

// Read each time (no global state); a malformed variable falls back to the default.
MemoryBudget memoryBudget();

// Empty when `bytes` fits the budget; otherwise "WHAT needs 12288 MiB of memory; the budget is
// 11744 MiB (half of the physical memory; set NEBULA_MEMORY_BUDGET_MIB to change it)".
std::string memoryBudgetProblem(std::uint64_t bytes, const std::string& what);

// a * b, saturating at UINT64_MAX instead of wrapping (sizes multiplied from untrusted numbers).
std::uint64_t saturatingMultiply(std::uint64_t a, std::uint64_t b);
std::uint64_t saturatingAdd(std::uint64_t a, std::uint64_t b);

std::string formatMiB(std::uint64_t bytes);  // "12288 MiB" (rounded up), "> 16 EiB" when saturated

}  // namespace nebula
