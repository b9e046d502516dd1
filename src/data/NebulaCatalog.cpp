#include "data/NebulaCatalog.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "physics/constants.h"
#include "physics/coordinates.h"

namespace nebula {
namespace {

// Beyond 10 Mpc nothing is a nebula one can fly to in this sandbox (the LMC is at 50 kpc,
// M31 at 0.8 Mpc); beyond 60 degrees of sky nothing is one object (the Gum Nebula is ~36).
constexpr double kMaxDistancePc = 1.0e7;
constexpr double kMaxExtentArcmin = 3600.0;

enum Column {
    kName,
    kIds,
    kType,
    kRa,
    kDec,
    kDistance,
    kDistanceSource,
    kMajor,
    kMinor,
    kColumnCount
};
constexpr std::array<const char*, kColumnCount> kColumnNames = {
    "name",         "ids",         "type", "ra_deg", "dec_deg", "distance_pc", "distance_source",
    "major_arcmin", "minor_arcmin"};
constexpr const char* kExpectedHeader =
    "name,ids,type,ra_deg,dec_deg,distance_pc,distance_source,major_arcmin[,minor_arcmin]";

struct TypeName {
    NebulaType type;
    const char* name;
};
constexpr TypeName kTypeNames[] = {{NebulaType::Emission, "emission"},
                                   {NebulaType::Reflection, "reflection"},
                                   {NebulaType::Dark, "dark"},
                                   {NebulaType::Planetary, "planetary"},
                                   {NebulaType::SupernovaRemnant, "supernova_remnant"}};

NebulaCatalogLoad failed(std::string error)
{
    NebulaCatalogLoad r;
    r.error = std::move(error);
    return r;
}

// A positive number no larger than `limit`; `what` names it in the reason.
bool positiveNumber(const std::string& text, const char* what, double limit, double& value,
                    std::string& reason)
{
    if (!parseFiniteNumber(text, value)) {
        reason = std::string(what) + " '" + text + "' is not a number";
        return false;
    }
    if (value <= 0.0 || value > limit) {
        reason = std::string(what) + " " + text +
                 " is out of range (must be > 0 and <= " + std::to_string(int(limit)) + ")";
        return false;
    }
    return true;
}

std::vector<std::string> splitIds(const std::string& text)
{
    std::vector<std::string> ids;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = std::min(text.find(';', start), text.size());
        const std::string_view id = trim(std::string_view(text).substr(start, end - start));
        if (!id.empty()) ids.emplace_back(id);
        start = end + 1;
    }
    return ids;
}

bool parseRow(const std::vector<std::string>& f, const std::array<int, kColumnCount>& at,
              CatalogNebula& n, std::string& reason)
{
    n.name = std::string(trim(f[at[kName]]));
    if (n.name.empty()) {
        reason = "name is empty";
        return false;
    }
    n.ids.clear();
    n.ids.push_back(n.name);
    for (std::string& id : splitIds(f[at[kIds]])) {
        const bool duplicate = std::any_of(n.ids.begin(), n.ids.end(), [&](const std::string& s) {
            return identifierKey(s) == identifierKey(id);
        });
        if (!duplicate) n.ids.push_back(std::move(id));
    }
    if (!parseNebulaType(trim(f[at[kType]]), n.type)) {
        reason = "type '" + f[at[kType]] +
                 "' is not one of emission, reflection, dark, planetary, supernova_remnant";
        return false;
    }
    const AngleParse ra = parseRightAscension(f[at[kRa]]);
    if (!ra.ok) {
        reason = ra.error;
        return false;
    }
    const AngleParse dec = parseDeclination(f[at[kDec]]);
    if (!dec.ok) {
        reason = dec.error;
        return false;
    }
    n.raDeg = ra.value;
    n.decDeg = dec.value;
    if (!positiveNumber(f[at[kDistance]], "distance_pc", kMaxDistancePc, n.distancePc, reason)) {
        return false;
    }
    n.distanceSource = std::string(trim(f[at[kDistanceSource]]));
    if (n.distanceSource.empty()) {
        reason = "distance_source is empty (every distance needs a source)";
        return false;
    }
    if (!positiveNumber(f[at[kMajor]], "major_arcmin", kMaxExtentArcmin, n.majorArcmin, reason)) {
        return false;
    }
    const std::string minor = at[kMinor] >= 0 ? std::string(trim(f[at[kMinor]])) : "";
    if (minor.empty()) {
        n.minorArcmin = n.majorArcmin;  // round unless said otherwise
    } else {
        if (!positiveNumber(minor, "minor_arcmin", kMaxExtentArcmin, n.minorArcmin, reason)) {
            return false;
        }
        if (n.minorArcmin > n.majorArcmin) {
            reason = "minor_arcmin " + minor + " is larger than major_arcmin " + f[at[kMajor]];
            return false;
        }
    }
    // Each angle is > 0, but the size it makes can still underflow (1e-200 arcmin at 400 pc).
    const struct {
        const char* column;
        const std::string& text;
        double sizePc;
    } sizes[] = {{"major_arcmin", f[at[kMajor]], n.majorSizePc()},
                 {"minor_arcmin", minor.empty() ? f[at[kMajor]] : minor, n.minorSizePc()}};
    for (const auto& size : sizes)
        if (!std::isfinite(size.sizePc) || !(size.sizePc >= kMinNebulaSizePc)) {
            char pc[32];
            std::snprintf(pc, sizeof pc, "%.3g", size.sizePc);
            reason = std::string(size.column) + " " + std::string(trim(size.text)) +
                     " at distance_pc " + std::string(trim(f[at[kDistance]])) + " is " + pc +
                     " pc across; expected a finite size >= 1e-06 pc";
            return false;
        }
    return true;
}

}  // namespace

const char* nebulaTypeName(NebulaType type)
{
    for (const TypeName& t : kTypeNames) {
        if (t.type == type) return t.name;
    }
    return "unknown";
}

bool parseNebulaType(std::string_view text, NebulaType& type)
{
    const std::string key = lowerAscii(text);
    for (const TypeName& t : kTypeNames) {
        if (key == t.name) {
            type = t.type;
            return true;
        }
    }
    return false;
}

double physicalSizePc(double thetaArcmin, double distancePc)
{
    const double theta = thetaArcmin / 60.0 * kPi / 180.0;
    return 2.0 * distancePc * std::tan(0.5 * theta);
}

glm::dvec3 CatalogNebula::positionPc() const
{
    return positionPcFromRaDec(raDeg, decDeg, distancePc);
}

const CatalogNebula* NebulaCatalog::find(std::string_view id) const
{
    const auto it = _byId.find(identifierKey(id));
    return it == _byId.end() ? nullptr : &_nebulae[it->second];
}

std::string NebulaCatalog::rejection(std::string_view id) const
{
    const auto it = _rejectedById.find(identifierKey(id));
    return it == _rejectedById.end() ? std::string() : it->second;
}

void NebulaCatalog::addRejection(const std::vector<std::string>& ids, const std::string& why)
{
    for (const std::string& id : ids) _rejectedById.emplace(identifierKey(id), why);
}

bool NebulaCatalog::add(CatalogNebula nebula, std::string& clash, const CatalogNebula*& owner)
{
    for (const std::string& id : nebula.ids) {
        const auto it = _byId.find(identifierKey(id));
        if (it != _byId.end()) {
            clash = id;
            owner = &_nebulae[it->second];
            return false;
        }
    }
    const std::size_t index = _nebulae.size();
    for (const std::string& id : nebula.ids) _byId.emplace(identifierKey(id), index);
    _nebulae.push_back(std::move(nebula));
    return true;
}

NebulaCatalogLoad loadNebulaCatalog(const std::string& path)
{
    NebulaCatalogLoad r;
    r.catalog.setSource(path);
    std::array<int, kColumnCount> at{};
    const CsvSchema schema{kColumnNames.data(), kColumnCount, kMinor, kExpectedHeader};
    const std::string error = readCsvCatalog(
        path, schema, at.data(), r.catalog.mutableStats(),
        [&](const std::vector<std::string>& fields, std::size_t lineNumber, std::string& reason) {
            CatalogNebula nebula;
            if (!parseRow(fields, at, nebula, reason)) {
                // parseRow reads the name and ids first, so a bad row is still known by them.
                r.catalog.addRejection(nebula.ids, location(path, lineNumber) + ": " + reason);
                return false;
            }
            nebula.line = lineNumber;
            std::string clash;
            const CatalogNebula* owner = nullptr;
            if (r.catalog.add(std::move(nebula), clash, owner)) return true;
            reason = "identifier '" + clash + "' is already used by " + owner->name + " (line " +
                     std::to_string(owner->line) + ")";
            return false;
        });
    if (!error.empty()) return failed(error);
    CatalogLoadStats& stats = r.catalog.mutableStats();
    if (r.catalog.nebulae().empty()) {
        r.error = path + ": no valid nebula rows" +
                  (stats.rejections.empty() ? std::string() : "; first: " + stats.rejections[0]);
        return r;
    }
    r.ok = true;
    return r;
}

}  // namespace nebula
