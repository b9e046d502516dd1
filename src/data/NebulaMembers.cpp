#include "data/NebulaMembers.h"

#include <array>

#include "physics/coordinates.h"

namespace nebula {
namespace {

enum Column { kNebula, kStar, kRa, kDec, kSource, kColumnCount };
constexpr std::array<const char*, kColumnCount> kColumnNames = {"nebula", "star", "ra_deg",
                                                                "dec_deg", "source"};
constexpr const char* kExpectedHeader = "nebula,star,ra_deg,dec_deg,source";

bool parseRow(const std::vector<std::string>& f, const std::array<int, kColumnCount>& at,
              NebulaMember& m, std::string& reason)
{
    m.nebula = std::string(trim(f[size_t(at[kNebula])]));
    m.star = std::string(trim(f[size_t(at[kStar])]));
    m.source = std::string(trim(f[size_t(at[kSource])]));
    if (m.nebula.empty() || m.star.empty()) {
        reason = "expected a nebula id and a star name, got an empty field";
        return false;
    }
    const AngleParse ra = parseRightAscension(f[size_t(at[kRa])]);
    if (!ra.ok) {
        reason = "ra_deg: " + ra.error;
        return false;
    }
    const AngleParse dec = parseDeclination(f[size_t(at[kDec])]);
    if (!dec.ok) {
        reason = "dec_deg: " + dec.error;
        return false;
    }
    m.raDeg = ra.value;
    m.decDeg = dec.value;
    return true;
}

}  // namespace

NebulaMembersLoad loadNebulaMembers(const std::string& path)
{
    NebulaMembersLoad r;
    std::array<int, kColumnCount> at{};
    const CsvSchema schema{kColumnNames.data(), kColumnCount, -1, kExpectedHeader};
    const std::string error = readCsvCatalog(
        path, schema, at.data(), r.stats,
        [&](const std::vector<std::string>& fields, std::size_t lineNumber, std::string& reason) {
            NebulaMember member;
            if (!parseRow(fields, at, member, reason)) return false;
            if (const NebulaMember* other = findMember(r.members, member.star)) {
                reason = "star '" + member.star + "' is already a member (line " +
                         std::to_string(other->line) + ")";
                return false;
            }
            member.line = lineNumber;
            r.members.push_back(std::move(member));
            return true;
        });
    if (!error.empty()) {
        r.error = error;
        return r;
    }
    r.ok = true;
    return r;
}

const NebulaMember* findMember(const std::vector<NebulaMember>& members, std::string_view star)
{
    const std::string key = identifierKey(star);
    for (const NebulaMember& m : members)
        if (identifierKey(m.star) == key) return &m;
    return nullptr;
}

}  // namespace nebula
