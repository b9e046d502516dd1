#pragma once
// Gauss-Legendre quadrature nodes and weights on [-1, 1] (Newton's iteration on the Legendre
// polynomial P_n from Tricomi's initial guess), for the exact single-scattering solution and the
// tests' reference integrals.

#include <cmath>
#include <vector>

#include "physics/constants.h"

namespace nebula {

// n nodes into x[0..n) and weights into w[0..n); each node's iteration stops once its Newton
// step is below `tolerance` (or after 100 steps).
inline void gaussLegendre(int n, double tolerance, double* x, double* w)
{
    for (int i = 0; i < n; ++i) {
        double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 0.0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1.0, p1 = z;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0);
            const double dz = p1 / dp;
            z -= dz;
            if (std::fabs(dz) < tolerance) break;
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
}

inline void gaussLegendre(int n, std::vector<double>& x, std::vector<double>& w,
                          double tolerance = 1e-15)
{
    x.resize(n);
    w.resize(n);
    gaussLegendre(n, tolerance, x.data(), w.data());
}

}  // namespace nebula
