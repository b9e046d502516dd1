// Every file in tests/fuzz/regressions/<target>/ (inputs that once crashed a reader) and in
// tests/fuzz/corpus/<target>/ (the fuzzers' seeds, valid and broken) fed to the same code the
// fuzz target runs, compiled with the normal compiler: the reader must return (a value or its
// documented exception), never crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "FuzzTarget.h"

#define NEBULA_FUZZ_DECLARE(name) NEBULA_FUZZ_TARGET(name);
NEBULA_FUZZ_DECLARE(scene_toml)
NEBULA_FUZZ_DECLARE(nebula_file)
NEBULA_FUZZ_DECLARE(raw_import)
NEBULA_FUZZ_DECLARE(stars_kstars_text)
NEBULA_FUZZ_DECLARE(stars_kstars_binary)
NEBULA_FUZZ_DECLARE(stars_stellarium)
NEBULA_FUZZ_DECLARE(stars_csv)
NEBULA_FUZZ_DECLARE(nebula_catalog)
NEBULA_FUZZ_DECLARE(nebula_photographs)
NEBULA_FUZZ_DECLARE(star_octree)
NEBULA_FUZZ_DECLARE(scattering_exr)
NEBULA_FUZZ_DECLARE(png)
NEBULA_FUZZ_DECLARE(camera_path)

namespace {

namespace fs = std::filesystem;
using Target = int (*)(const std::uint8_t*, std::size_t);

int runAll(const std::string& name, Target target)
{
    int count = 0;
    for (const char* kind : {"regressions", "corpus"}) {
        const fs::path dir = fs::path(NEBULA_FUZZ_DIR) / kind / name;
        if (!fs::is_directory(dir)) continue;
        for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
            if (!entry.is_regular_file() || entry.path().filename().string()[0] == '.') continue;
            std::ifstream in(entry.path(), std::ios::binary);
            const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                          std::istreambuf_iterator<char>());
            SCOPED_TRACE(entry.path().string());
            target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
            ++count;
        }
    }
    return count;
}

#define NEBULA_FUZZ_TEST(name)                                                    \
    TEST(FuzzRegressions, name)                                                   \
    {                                                                             \
        EXPECT_GT(runAll(#name, nebulaFuzz_##name), 0) << "no inputs for " #name; \
    }

NEBULA_FUZZ_TEST(scene_toml)
NEBULA_FUZZ_TEST(nebula_file)
NEBULA_FUZZ_TEST(raw_import)
NEBULA_FUZZ_TEST(stars_kstars_text)
NEBULA_FUZZ_TEST(stars_kstars_binary)
NEBULA_FUZZ_TEST(stars_stellarium)
NEBULA_FUZZ_TEST(stars_csv)
NEBULA_FUZZ_TEST(nebula_catalog)
NEBULA_FUZZ_TEST(nebula_photographs)
NEBULA_FUZZ_TEST(star_octree)
NEBULA_FUZZ_TEST(scattering_exr)
NEBULA_FUZZ_TEST(png)
NEBULA_FUZZ_TEST(camera_path)

}  // namespace
