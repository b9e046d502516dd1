#pragma once
// Transcendental functions from + - * / , frexp and ldexp only (all correctly rounded or exact
// in IEEE 754), so that the time-evolving generator gives the same bits on every machine: the
// last bits of libm's log, pow, sin and cos differ between C libraries. Noise.h holds exp.

namespace nebula {

// Natural logarithm, x > 0 (NaN otherwise); relative error < 1e-15.
double logDeterministic(double x);

// x^y for x > 0 (0 for x == 0 and y > 0); from exp(y ln x), relative error ~1e-14 |y ln x|.
double powDeterministic(double x, double y);

// sin(2 pi u) and cos(2 pi u) for any finite u, error < 1e-15. Taking the turn (u) instead of
// the angle makes the range reduction exact: u - floor(u) and the octant split are exact in
// binary, where x mod 2 pi is not.
void sinCos2Pi(double u, double& s, double& c);

}  // namespace nebula
