// Stellarium's star catalogues (header, zone table, 28/10/6-byte records). The names files are
// empty ones of the target's own, so only the catalogue is fuzzed and nothing beside the input
// file is looked up.
#include "FuzzTarget.h"
#include "data/StarCatalog.h"

NEBULA_FUZZ_TARGET(stars_stellarium)
{
    static const nebula::fuzz::InputFile names("stars_stellarium_names", nullptr, 0, ".fab");
    static const nebula::fuzz::InputFile properNames("stars_stellarium_proper", nullptr, 0, ".fab");
    const nebula::fuzz::InputFile file("stars_stellarium", data, size, ".cat");
    (void)nebula::readStellariumCatalog(file.path, names.path, properNames.path);
    return 0;
}
