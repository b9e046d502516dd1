#pragma once
// A sky culture's constellations and star names, in Stellarium's formats (Debian's
// stellarium-data, skycultures/western/, fetched into catalogs/stellarium/ by
// tools/fetch-stellarium-data): the overlays draw them; stars are named by Hipparcos number.
//
//  - constellationship.fab: per line "Ori 20 27989 26727 26727 26311 ...": an abbreviation,
//    a count N of line segments, then 2N HIP numbers, each pair one segment.
//  - constellation_names.eng.fab: per line `Ori<TAB>"Orion"<TAB>_("Orion")`: the abbreviation
//    and its name in quotes (the third field is a translation key, not read).
//  - star_names.fab: per line `HIP|_("Name") references`; '#' comments. A star may have
//    several names: the first is kept.
// Blank lines are skipped. A bad line is reported with its line number and skipped (counted in
// the stats, as the catalogue readers do); an unreadable file is an error naming it.

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "data/CatalogText.h"

namespace nebula {

// Hipparcos numbers run 1..118218; anything far beyond is not a HIP number.
constexpr int kMaxHipNumber = 120416;
// The largest real figure (Hydra, Ursa Major) has ~20 segments; a line with more than this is
// damaged or hostile, not a constellation.
constexpr int kMaxConstellationSegments = 1000;

struct Constellation {
    std::string abbreviation;                   // "Ori"
    std::string name;                           // "Orion" (from the names file; "" if none)
    std::vector<std::pair<int, int>> segments;  // HIP numbers of each segment's ends
};

struct SkyCulture {
    std::vector<Constellation> constellations;  // in file order
    std::map<int, std::string> starNames;       // HIP -> first name ("Betelgeuse")
    CatalogLoadStats stats;                     // over all three files
};

struct SkyCultureLoad {
    bool ok = false;
    std::string error;  // names the file
    SkyCulture culture;
};

// Reads constellationship.fab, constellation_names.eng.fab and star_names.fab from `folder`;
// the last two are optional (no names then), the first is required.
SkyCultureLoad loadSkyCulture(const std::string& folder);

}  // namespace nebula
