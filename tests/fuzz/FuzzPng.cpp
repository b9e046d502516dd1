// The Milky Way PNG path: the chunk-structure check (data/PngCheck), then, for files that pass,
// the decoder behind it (readPng: OSG's png plugin), which the check exists to protect.
#include "FuzzTarget.h"
#include "app/ExitCodes.h"
#include "app/ImageWriter.h"
#include "data/PngCheck.h"

NEBULA_FUZZ_TARGET(png)
{
    const nebula::fuzz::InputFile file("png", data, size, ".png");
    const nebula::PngCheck check = nebula::checkPngStructure(file.path);
    if (!check.isPng || !check.problem.empty()) return 0;
    // A decoded image of an absurd declared size is the memory budget's business, not a crash.
    if (std::uint64_t(check.width) * check.height > (std::uint64_t(1) << 22)) return 0;
    try {
        (void)nebula::readPng(file.path);
    } catch (const nebula::InputError&) {
    }
    return 0;
}
