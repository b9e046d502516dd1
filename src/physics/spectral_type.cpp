#include "physics/spectral_type.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

namespace nebula {
namespace {

// Teff (K) at subclasses 0..9 of each class; Pecaut & Mamajek list no O0-O2 dwarfs (their table
// starts at O3), so those repeat O3, and a few missing subclasses (B4, A4, ...) are the mean of
// their neighbours.
constexpr double kTeff[7][10] = {
    {44900, 44900, 44900, 44900, 42900, 41400, 39500, 37100, 35100, 33300},  // O
    {31400, 26000, 20600, 17000, 16400, 15700, 14500, 14000, 12300, 10700},  // B
    {9700, 9300, 8800, 8600, 8350, 8100, 7910, 7760, 7590, 7400},            // A
    {7220, 7020, 6820, 6750, 6670, 6550, 6350, 6280, 6180, 6050},            // F
    {5930, 5860, 5770, 5720, 5680, 5660, 5600, 5550, 5480, 5380},            // G
    {5270, 5170, 5100, 4830, 4600, 4440, 4300, 4100, 3990, 3930},            // K
    {3850, 3660, 3560, 3430, 3210, 3060, 2810, 2680, 2570, 2380},            // M
};

int classIndex(char c)
{
    switch (std::toupper(static_cast<unsigned char>(c))) {
        case 'O':
            return 0;
        case 'B':
            return 1;
        case 'A':
            return 2;
        case 'F':
            return 3;
        case 'G':
            return 4;
        case 'K':
            return 5;
        case 'M':
            return 6;
        default:
            return -1;
    }
}

}  // namespace

double temperatureFromSpectralType(std::string_view type)
{
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (type.size() < 2) return nan;
    const int cls = classIndex(type[0]);
    if (cls < 0 || !std::isdigit(static_cast<unsigned char>(type[1]))) return nan;
    double subclass = type[1] - '0';
    // One decimal of subclass, as in "O9.5" or "K5.5".
    if (type.size() >= 4 && type[2] == '.' && std::isdigit(static_cast<unsigned char>(type[3])))
        subclass += (type[3] - '0') / 10.0;
    // Position on the whole O0..M9 sequence, so that B9.5 interpolates toward A0.
    const double at = cls * 10 + subclass;
    const int lo = int(std::floor(at));
    const int hi = std::min(lo + 1, 69);
    const double f = at - lo;
    const double tLo = kTeff[lo / 10][lo % 10], tHi = kTeff[hi / 10][hi % 10];
    return tLo + f * (tHi - tLo);
}

}  // namespace nebula
