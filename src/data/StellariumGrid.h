#pragma once
// Stellarium's geodesic grid: the sphere cut into 20 * 4^L triangular zones by subdividing an
// icosahedron L times. Stellarium's star catalogues store each star relative to its zone, so
// reading them needs the zones exactly as the catalogue writer made them (Stellarium's
// StelGeodesicGrid and the MakeCombinedCatalogue tool; Johannes Gajdosik 2006).
//
// The icosahedron: corners (+-a, +-b, 0), (0, +-a, +-b), (+-b, 0, +-a) with G the golden ratio,
// b = 1/sqrt(1 + G^2), a = G b, in a fixed order, and 20 faces as corner triples in a fixed order
// (StellariumGrid.cpp lists both). Subdividing face (c0, c1, c2) at its edge midpoints
// e0 = |c1 + c2|, e1 = |c2 + c0|, e2 = |c0 + c1| (normalised) gives children 4i + 0 ... 4i + 3:
// (c0, e2, e1), (e2, c1, e0), (e1, e0, c2), (e0, e1, e2). A zone's frame: centre =
// |c0 + c1 + c2|, axis0 = |north x centre| (east at the centre), axis1 = centre x axis0.
//
// Everything is in double precision as the writer computed it (Stellarium itself reads in float,
// which costs it ~10 mas); with -ffp-contract=off the same operations give the same bits.

#include <cstdint>
#include <functional>
#include <glm/vec3.hpp>

namespace nebula {

struct StellariumZone {
    glm::dvec3 corner[3];
    glm::dvec3 centre;  // unit vector
    glm::dvec3 axis0;   // unit, perpendicular to centre, toward increasing RA
    glm::dvec3 axis1;   // unit, centre x axis0 (toward the north)
};

class StellariumGrid {
public:
    // Deeper grids are refused by the readers: Stellarium's deepest catalogue has level 8, and a
    // level-10 zone table already takes 80 MiB.
    static constexpr int kMaxLevel = 10;

    static std::uint64_t zoneCount(int level) { return std::uint64_t(20) << (2 * level); }

    // Calls visit(index, zone) for every zone of `level` (0..kMaxLevel) in increasing index order.
    // Depth-first, so memory is O(level) whatever the level.
    static void visitZones(int level,
                           const std::function<void(std::uint64_t, const StellariumZone&)>& visit);

    // Stellarium's star_position_scale before its division by the record's largest coordinate:
    // the largest gnomonic coordinate |corner . axis| / (corner . centre) of any corner of any zone
    // of the level, so that +-1 spans every zone. Visits all zones (20 * 4^level).
    static double positionScale(int level);
};

}  // namespace nebula
