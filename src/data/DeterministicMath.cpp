#include "data/DeterministicMath.h"

#include <cmath>
#include <limits>

#include "data/Noise.h"

namespace nebula {

double logDeterministic(double x)
{
    if (!(x > 0.0))
        return x == 0.0 ? -std::numeric_limits<double>::infinity()
                        : std::numeric_limits<double>::quiet_NaN();
    if (x == std::numeric_limits<double>::infinity()) return x;
    int e = 0;
    double m = std::frexp(x, &e);  // x = m 2^e, m in [0.5, 1): exact
    // Centre m on 1, in [sqrt(1/2), sqrt(2)), so the series below converges fast.
    if (m < 0.70710678118654752) {
        m *= 2.0;  // exact
        e -= 1;
    }
    // ln m = 2 atanh(z), z = (m - 1) / (m + 1), |z| < 0.172: z^2 < 0.0295, 12 terms < 1e-18.
    const double z = (m - 1.0) / (m + 1.0), z2 = z * z;
    double term = z, sum = 0.0;
    for (int k = 0; k < 12; ++k) {
        sum += term / double(2 * k + 1);
        term *= z2;
    }
    const double ln2 = 0.6931471805599453;
    return 2.0 * sum + double(e) * ln2;
}

double powDeterministic(double x, double y)
{
    if (x == 0.0) return y > 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
    return expDeterministic(y * logDeterministic(x));
}

void sinCos2Pi(double u, double& s, double& c)
{
    u -= std::floor(u);  // [0, 1), exact
    // Octant o and the offset f in [0, 1/8) within it: exact (multiples of 1/8 in binary).
    const double scaled = u * 8.0;
    int o = int(scaled);
    if (o > 7) o = 7;
    double f = u - double(o) * 0.125;
    // Odd octants mirror: use the distance to the octant's far end, so the series always
    // runs on [0, pi/4].
    const bool mirror = (o & 1) != 0;
    if (mirror) f = 0.125 - f;
    const double twoPi = 6.283185307179586;
    const double x = twoPi * f, x2 = x * x;
    // Taylor series on |x| <= pi/4: the 11th term is < 1e-19.
    double ts = x, tc = 1.0, sx = 0.0, cx = 0.0;
    for (int k = 0; k < 11; ++k) {
        sx += ts;
        cx += tc;
        ts *= -x2 / double((2 * k + 2) * (2 * k + 3));
        tc *= -x2 / double((2 * k + 1) * (2 * k + 2));
    }
    // (sin, cos) of the angle pi/4 * o + theta from those of theta (or of pi/4 - theta when
    // mirrored): rotations by multiples of pi/2 and the reflection about pi/4 swap and negate.
    double sa, ca;
    if (mirror) {
        sa = cx;  // sin(pi/4 (o + 1) - x) with o + 1 even: handled by the quadrant below
        ca = sx;
    } else {
        sa = sx;
        ca = cx;
    }
    // The quadrant q = o / 2 rotates by q * pi/2.
    const int q = o / 2;
    switch (q) {
        case 0:
            s = sa, c = ca;
            break;
        case 1:
            s = ca, c = -sa;
            break;
        case 2:
            s = -sa, c = -ca;
            break;
        default:
            s = -ca, c = sa;
            break;
    }
}

}  // namespace nebula
