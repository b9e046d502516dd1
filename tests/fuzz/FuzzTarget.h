#pragma once
// One fuzz target per reader. The same file is a libFuzzer target (NEBULA_FUZZ=ON, clang) and,
// compiled with NEBULA_FUZZ_REGRESSION, a plain function the GCC regression test feeds every file
// in tests/fuzz/regressions/<target>/ and tests/fuzz/corpus/<target>/ to.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#ifdef NEBULA_FUZZ_REGRESSION
#define NEBULA_FUZZ_TARGET(name) int nebulaFuzz_##name(const std::uint8_t* data, std::size_t size)
#else
#define NEBULA_FUZZ_TARGET(name) \
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
#endif

namespace nebula::fuzz {

// The readers take paths: the input is written to one file per process and target (in /dev/shm
// when there is one, so an execution costs no disk write).
inline std::string writeInputFile(const char* target, const std::uint8_t* data, std::size_t size,
                                  const char* suffix = "")
{
    static const std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    const std::string path =
        dir + "/nebula-fuzz-" + std::to_string(getpid()) + "-" + target + suffix;
    if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
        if (size > 0) std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    return path;
}

// Removes the file at scope exit, so neither a fuzzing run nor the regression test leaves any.
struct InputFile {
    std::string path;
    InputFile(const char* target, const std::uint8_t* data, std::size_t size,
              const char* suffix = "")
        : path(writeInputFile(target, data, size, suffix))
    {
    }
    ~InputFile() { std::remove(path.c_str()); }
};

}  // namespace nebula::fuzz
