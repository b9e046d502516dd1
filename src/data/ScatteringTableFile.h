#pragma once
// The Monte-Carlo scattering table (src/physics/scattering_table.h) as an OpenEXR image, the
// form the renderer loads as a 2D texture (thesis 3.3.1; the thesis made it with MATLAB).
//
// Width = theta bins (column j: theta in [j, j+1) * pi / thetaBins), height = tau bins (row i,
// first line of the file: tau_sct[i], log or linearly spaced from tau_min to tau_max).
// Channels (32-bit float): "P" = P(tau_sct, theta) in sr^-1, "P_error" = its 1-sigma
// Monte-Carlo error, "P1" = the part of P scattered exactly once. Header attributes name every
// parameter: nebula_table_version, g, albedo, tau_min, tau_max, tau_spacing ("log" | "linear"),
// photons_per_tau, seed, max_order, definition (one sentence: what P is); and every per-row
// tally the renderer uses (float vectors, one value a row, or kTrackedOrders a row):
// "escaped_by_order" (row-major, orders 1 .. 16+), "unscattered", "scattered", "absorbed".
// Version 1 files had no P1 and no tallies, so a renderer reading them fell back to Q = P / tau
// (1-4 % too dark, and multiple scattering without its first order): they are refused with a
// message, and the cache recomputes its own.

#include <string>

#include "physics/scattering_table.h"

namespace nebula {

constexpr int kScatteringTableFileVersion = 2;

// Atomic (temporary + rename). Throws InputError / std::runtime_error naming the path.
void writeScatteringTableExr(const std::string& path, const ScatteringTable& table);

// Reads everything back: the table as buildScatteringTable made it, its axis and tallies in
// float precision (the cache hands out what it read, so the first render equals later ones).
// Throws InputError naming the file and what is wrong.
ScatteringTable readScatteringTableExr(const std::string& path);

}  // namespace nebula
