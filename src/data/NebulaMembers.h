#pragma once
// Stars that belong to a catalogue nebula (catalogs/nebula_members.csv): the Trapezium in M42,
// sigma Ori in IC 434. A member is drawn at its nebula's distance, not at its own parallax:
// Hipparcos parallaxes of stars 400 pc away are a few mas with errors near 1 mas, so theta1 Ori
// C's 1.9 mas would put it 112 pc behind the nebula it ionises, while the cluster's distance
// (VLBI parallaxes of its members, Menten et al. 2007) is known to 2 %.
//
// CSV header (any column order, '#' comment lines):  nebula,star,ra_deg,dec_deg,source
// nebula: an id of catalogs/nebulae.csv; star: the name scenes use for it ("theta1 Ori C");
// ra_deg/dec_deg: its J2000 position (any spelling of physics/coordinates.h), by which it is
// found in a star catalogue (the nearest star within kMemberMatchArcsec); source: why it is a
// member. Bad rows are reported with their line number and skipped; a bad file is an error
// naming it.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "data/CatalogText.h"

namespace nebula {

// Hipparcos and Tycho positions of the same star agree to well under 1"; 5" is far less than
// the 9" between the closest Trapezium stars (theta1 Ori C and D).
constexpr double kMemberMatchArcsec = 5.0;

struct NebulaMember {
    std::string nebula;  // as written: an id of the nebula catalogue
    std::string star;
    double raDeg = 0.0, decDeg = 0.0;
    std::string source;
    std::size_t line = 0;
};

struct NebulaMembersLoad {
    bool ok = false;
    std::string error;  // names the file
    std::vector<NebulaMember> members;
    CatalogLoadStats stats;
};

NebulaMembersLoad loadNebulaMembers(const std::string& path);

// The member named `star` (case and spaces ignored), or nullptr.
const NebulaMember* findMember(const std::vector<NebulaMember>& members, std::string_view star);

}  // namespace nebula
