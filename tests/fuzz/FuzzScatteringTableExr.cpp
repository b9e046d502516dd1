// The scattering table's EXR file (src/app/ScatteringTableFile.cpp): OpenEXR parses, we check
// version, sizes, channels and values; everything wrong is an InputError.
#include "FuzzTarget.h"
#include "app/ExitCodes.h"
#include "data/ScatteringTableFile.h"

NEBULA_FUZZ_TARGET(scattering_exr)
{
    const nebula::fuzz::InputFile file("scattering_exr", data, size, ".exr");
    try {
        (void)nebula::readScatteringTableExr(file.path);
    } catch (const nebula::InputError&) {
        // Documented; any other exception escapes and is a finding.
    }
    return 0;
}
