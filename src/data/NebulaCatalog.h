#pragma once
// The curated catalogue of real nebulae (catalogs/nebulae.csv): where each one is in the sky and
// in space, and how big it is, so a scene can say `catalog = "M42"`.
//
// CSV header (any column order, '#' comment lines):
//   name,ids,type,ra_deg,dec_deg,distance_pc,distance_source,major_arcmin,minor_arcmin
// ids: ';'-separated identifiers ("M42;NGC 1976;Orion Nebula"); lookups ignore case and spaces,
// and the name is always an identifier too. ra_deg/dec_deg take any spelling of
// physics/coordinates.h. minor_arcmin may be empty (then equal to major). Bad rows are reported
// with their line number and skipped; a bad file is an error naming it.

#include <cstddef>
#include <glm/vec3.hpp>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "data/CatalogText.h"

namespace nebula {

enum class NebulaType { Emission, Reflection, Dark, Planetary, SupernovaRemnant };

const char* nebulaTypeName(NebulaType type);  // "emission", ..., "supernova_remnant"
bool parseNebulaType(std::string_view text, NebulaType& type);  // the names above, any case

// Linear size of something of angular size thetaArcmin at distancePc: 2 d tan(theta / 2)
// (exact for a segment perpendicular to the line of sight and centred on it).
double physicalSizePc(double thetaArcmin, double distancePc);

// Smallest linear size (pc) a catalogue row may give a nebula (0.2 AU; the smallest planetary
// nebulae are ~0.01 pc). Below it the cube's size, once in single precision on the GPU, is 0 or
// denormal and rendering divides by it; `1e-200` arcmin is a typo or an attack, not a nebula.
constexpr double kMinNebulaSizePc = 1e-6;

struct CatalogNebula {
    std::string name;
    std::vector<std::string> ids;  // as written in the file, name first
    NebulaType type = NebulaType::Emission;
    double raDeg = 0.0, decDeg = 0.0;  // ICRS J2000
    double distancePc = 0.0;
    std::string distanceSource;  // short citation; catalogs/README.md has the full reference
    double majorArcmin = 0.0, minorArcmin = 0.0;
    std::size_t line = 0;  // where it was defined, for messages

    glm::dvec3 positionPc() const;  // ICRS Cartesian from the Sun (coordinates.h)
    double majorSizePc() const { return physicalSizePc(majorArcmin, distancePc); }
    double minorSizePc() const { return physicalSizePc(minorArcmin, distancePc); }
};

class NebulaCatalog {
public:
    const std::vector<CatalogNebula>& nebulae() const { return _nebulae; }
    const CatalogLoadStats& stats() const { return _stats; }
    const std::string& source() const { return _source; }

    // By any identifier, ignoring case and whitespace: "M42", "m 42", "NGC1976", "orion nebula".
    const CatalogNebula* find(std::string_view id) const;
    // Why the row that gave `id` was skipped ("file:line: why"), or "" when no rejected row did:
    // so a scene naming it hears why, not just that the id is unknown.
    std::string rejection(std::string_view id) const;
    void addRejection(const std::vector<std::string>& ids, const std::string& why);

    // Used by the reader. False (and nothing added) if one of its identifiers is taken; then
    // `clash` is the identifier and `owner` the nebula that has it.
    bool add(CatalogNebula nebula, std::string& clash, const CatalogNebula*& owner);
    CatalogLoadStats& mutableStats() { return _stats; }
    void setSource(std::string path) { _source = std::move(path); }

private:
    std::vector<CatalogNebula> _nebulae;
    std::unordered_map<std::string, std::size_t> _byId;          // identifierKey -> index
    std::unordered_map<std::string, std::string> _rejectedById;  // identifierKey -> why
    CatalogLoadStats _stats;
    std::string _source;
};

struct NebulaCatalogLoad {
    bool ok = false;
    std::string error;  // names the file
    NebulaCatalog catalog;
};

NebulaCatalogLoad loadNebulaCatalog(const std::string& path);

}  // namespace nebula
