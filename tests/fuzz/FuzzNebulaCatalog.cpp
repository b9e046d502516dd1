// The nebula catalogue CSV (catalogs/nebulae.csv's format).
#include "FuzzTarget.h"
#include "data/NebulaCatalog.h"

NEBULA_FUZZ_TARGET(nebula_catalog)
{
    const nebula::fuzz::InputFile file("nebula_catalog", data, size, ".csv");
    (void)nebula::loadNebulaCatalog(file.path);
    return 0;
}
