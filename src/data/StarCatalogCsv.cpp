// The CSV star format for users' own catalogues and test fixtures:
//
//   # comment lines start with '#'
//   name,ra,dec,parallax_mas,vmag,bv,spectral_type
//   Sirius,06h45m08.9s,-16d42m58s,379.21,-1.44,0.00,A0
//   "Star, with comma",101.287,-16.716,,5.0,,
//
// Columns may come in any order; spectral_type is optional. ra/dec take every spelling of
// physics/coordinates.h (a bare number is degrees). Empty parallax_mas or bv means unknown.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "data/StarCatalog.h"
#include "physics/coordinates.h"

namespace nebula {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

enum Column { kName, kRa, kDec, kParallax, kVMag, kBv, kSpectral, kColumnCount };
constexpr std::array<const char*, kColumnCount> kColumnNames = {
    "name", "ra", "dec", "parallax_mas", "vmag", "bv", "spectral_type"};
constexpr const char* kExpectedHeader = "name,ra,dec,parallax_mas,vmag,bv[,spectral_type]";

StarCatalogLoad failed(std::string error)
{
    StarCatalogLoad r;
    r.error = std::move(error);
    return r;
}

// An optional number: empty is NaN; anything else must be a finite decimal.
bool optionalNumber(const std::string& text, const char* what, double& value, std::string& reason)
{
    if (trim(text).empty()) {
        value = kNaN;
        return true;
    }
    if (!parseFiniteNumber(text, value)) {
        reason = std::string(what) + " '" + text + "' is not a number";
        return false;
    }
    return true;
}

bool parseRow(const std::vector<std::string>& f, const std::array<int, kColumnCount>& at,
              Star& star, std::string& reason)
{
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
    double parallax = kNaN, vmag = kNaN, bv = kNaN;
    if (!optionalNumber(f[at[kParallax]], "parallax_mas", parallax, reason)) return false;
    if (trim(f[at[kVMag]]).empty()) {
        reason = "vmag is empty (a star needs a magnitude)";
        return false;
    }
    if (!optionalNumber(f[at[kVMag]], "vmag", vmag, reason)) return false;
    if (std::fabs(vmag) > 30.0) {
        reason = "vmag " + f[at[kVMag]] + " is implausible (|V| > 30)";
        return false;
    }
    if (!optionalNumber(f[at[kBv]], "bv", bv, reason)) return false;
    if (bv < -2.0 || bv > 10.0) {  // false for NaN: unknown is fine
        reason = "bv " + f[at[kBv]] + " is implausible (outside -2..10)";
        return false;
    }
    const std::string spectral = at[kSpectral] >= 0 ? f[at[kSpectral]] : std::string();
    star = makeStar(f[at[kName]], "", ra.value, dec.value, parallax, vmag, bv, spectral);
    return true;
}

}  // namespace

StarCatalogLoad readStarCsv(const std::string& path)
{
    StarCatalogLoad r;
    r.catalog.setSource(path);
    std::array<int, kColumnCount> at{};
    const CsvSchema schema{kColumnNames.data(), kColumnCount, kSpectral, kExpectedHeader};
    const std::string error = readCsvCatalog(
        path, schema, at.data(), r.catalog.mutableStats(),
        [&](const std::vector<std::string>& fields, std::size_t, std::string& reason) {
            Star star;
            if (!parseRow(fields, at, star, reason)) return false;
            r.catalog.add(std::move(star));
            return true;
        });
    if (!error.empty()) return failed(error);
    CatalogLoadStats& stats = r.catalog.mutableStats();
    if (stats.rowsRead == 0) {
        r.error = path + ": no star rows after the header";
        return r;
    }
    if (stats.rowsAccepted() == 0) {
        r.error = path + ": none of its " + std::to_string(stats.rowsRead) +
                  " rows is a valid star; first: " + stats.rejections.front();
        return r;
    }
    r.ok = true;
    return r;
}

}  // namespace nebula
