// The star CSV format, and the content sniffing of loadStarCatalog (Auto) on the same bytes.
#include "FuzzTarget.h"
#include "data/StarCatalog.h"

NEBULA_FUZZ_TARGET(stars_csv)
{
    const nebula::fuzz::InputFile file("stars_csv", data, size, ".csv");
    (void)nebula::readStarCsv(file.path);
    (void)nebula::loadStarCatalog(file.path, nebula::StarCatalogFormat::Auto);
    return 0;
}
