#pragma once
// Mathematical constants every physics, data and test file shares (one definition, not one per
// file).

namespace nebula {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace nebula
