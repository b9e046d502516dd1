// KStars' fixed-width text star catalogue (stars.dat).
#include "FuzzTarget.h"
#include "data/StarCatalog.h"

NEBULA_FUZZ_TARGET(stars_kstars_text)
{
    const nebula::fuzz::InputFile file("stars_kstars_text", data, size, ".dat");
    (void)nebula::readKStarsTextCatalog(file.path);
    return 0;
}
