// SceneValidator::resolveSky: the ways of placing a thing (a `position`, a `catalog` id, ra/dec or
// galactic l/b with distance_pc) checked against each other, and the sky ones turned into pc.

#include "physics/coordinates.h"
#include "scene/SceneValidator.h"

namespace nebula {

bool SceneValidator::resolveSky(const toml::table& table, const std::string& path,
                                const SkyPlacement& sky,
                                const std::vector<std::vector<std::string>>& groups,
                                glm::dvec3& positionOut, bool& placedOnSky)
{
    placedOnSky = false;
    // Keys given but refused already have their message; do not pile on.
    auto given = [&](const char* k) { return table.contains(k); };
    for (const char* k : {"ra", "dec", "galactic_l_deg", "galactic_b_deg", "distance_pc"})
        if (given(k)) {
            const bool stored = (std::string(k) == "ra" && sky.raDeg) ||
                                (std::string(k) == "dec" && sky.decDeg) ||
                                (std::string(k) == "galactic_l_deg" && sky.lDeg) ||
                                (std::string(k) == "galactic_b_deg" && sky.bDeg) ||
                                (std::string(k) == "distance_pc" && sky.distancePc);
            if (!stored) return false;
        }

    const std::vector<std::string>* first = nullptr;
    std::string firstKey;
    for (const auto& group : groups) {
        std::string present;
        for (const std::string& k : group)
            if (given(k.c_str())) {
                present = k;
                break;
            }
        if (present.empty()) continue;
        if (!first) {
            first = &group;
            firstKey = present;
            continue;
        }
        // Report at whichever of the two comes later in the file.
        const Place a = placeOf(*table.get(firstKey)), b = placeOf(*table.get(present));
        const bool bLater = std::make_pair(b.line, b.column) > std::make_pair(a.line, a.column);
        const std::string& laterKey = bLater ? present : firstKey;
        const std::string& earlierKey = bLater ? firstKey : present;
        const Place earlier = bLater ? a : b;
        report(bLater ? b : a, joinPath(path, laterKey),
               "expected only one way of placing it, got both '" + earlierKey + "' (line " +
                   std::to_string(earlier.line) + ") and '" + laterKey +
                   "'; give one of 'position', 'catalog', 'ra'/'dec' or "
                   "'galactic_l_deg'/'galactic_b_deg'");
        return false;
    }

    const Place tablePlace = placeOf(table);
    const bool equatorial = given("ra") || given("dec");
    const bool galactic = given("galactic_l_deg") || given("galactic_b_deg");
    if (!equatorial && !galactic) {
        // With `catalog`, distance_pc overrides the catalogue's distance (resolveNebula).
        if (given("distance_pc") && !table.contains("catalog")) {
            report(placeOf(*table.get("distance_pc")), joinPath(path, "distance_pc"),
                   "expected 'distance_pc' only with 'ra'/'dec' or "
                   "'galactic_l_deg'/'galactic_b_deg', got it without either");
            return false;
        }
        return true;
    }
    auto need = [&](const char* k, const char* partner) {
        if (given(k)) return true;
        report(tablePlace, path,
               std::string("missing key '") + k + "' (it goes with '" + partner + "')");
        return false;
    };
    bool ok = true;
    if (equatorial) ok = need("ra", "dec") && need("dec", "ra");
    if (galactic)
        ok = need("galactic_l_deg", "galactic_b_deg") && need("galactic_b_deg", "galactic_l_deg");
    if (ok && !given("distance_pc")) {
        report(tablePlace, path,
               std::string("missing key 'distance_pc' (a position on the sky needs a "
                           "distance; it goes with '") +
                   (equatorial ? "ra'/'dec'" : "galactic_l_deg'/'galactic_b_deg'") + ")");
        ok = false;
    }
    if (!ok) return false;
    if (equatorial)
        positionOut = positionPcFromRaDec(*sky.raDeg, *sky.decDeg, *sky.distancePc);
    else
        positionOut = galacticToIcrs(unitVectorFromLonLat(*sky.lDeg, *sky.bDeg) * *sky.distancePc);
    placedOnSky = true;
    return true;
}

bool SceneValidator::hasSkyOrCatalogKeys(const toml::table& table)
{
    for (const char* k :
         {"ra", "dec", "galactic_l_deg", "galactic_b_deg", "distance_pc", "look_at_catalog"})
        if (table.contains(k)) return true;
    return false;
}

}  // namespace nebula
