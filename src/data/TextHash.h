#pragma once
// FNV-1a, 64 bits, as 16 hex digits: names cache files and tells whether a scene file changed
// between renders. Not a security measure (anyone can make a collision), only a fingerprint.

#include <cstdint>
#include <cstdio>
#include <string>

namespace nebula {

inline std::string fnv1aHex(const std::string& text)
{
    uint64_t h = 1469598103934665603ull;
    for (unsigned char c : text) {
        h ^= c;
        h *= 1099511628211ull;
    }
    char out[17];
    std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
    return out;
}

}  // namespace nebula
