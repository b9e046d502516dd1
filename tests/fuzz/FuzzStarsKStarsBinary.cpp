// KStars' binary star data (header, field descriptors, trixel index, records). The names file is
// one that does not exist, so only the data file is fuzzed.
#include "FuzzTarget.h"
#include "data/StarCatalog.h"

NEBULA_FUZZ_TARGET(stars_kstars_binary)
{
    const nebula::fuzz::InputFile file("stars_kstars_binary", data, size, ".dat");
    (void)nebula::readKStarsBinaryCatalog(file.path, "/nonexistent-fuzz/starnames.dat");
    return 0;
}
