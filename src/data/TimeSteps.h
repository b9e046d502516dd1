#pragma once
// Which two time steps of a nebula file a time falls between, and how far: what a renderer needs
// to draw a time-evolving nebula at any time, not only at its steps. Pure (no HDF5, no OSG).

#include <vector>

namespace nebula {

// value(t) = (1 - blend) * step[lower] + blend * step[upper]   (thesis eq. 3.2)
struct TimeBracket {
    int lower = 0;
    int upper = 0;
    double blend = 0.0;
};

// timesMyr: non-empty, finite, strictly increasing. t at or before the first time -> {0, 0, 0};
// at or after the last -> {n-1, n-1, 0}; exactly on times[k] -> {k, k, 0}; else
// times[lower] < t < times[upper = lower + 1], blend = (t - times[lower]) / (times[upper] -
// times[lower]) in (0, 1). Binary search. Throws std::invalid_argument on an empty or not
// strictly increasing list, or a NaN t.
TimeBracket bracketTime(const std::vector<double>& timesMyr, double tMyr);

// The time of each step: the file's /time_myr when given, else step k at k Myr. Throws
// std::invalid_argument when timeSteps < 1, or fileTimesMyr is given but is not timeSteps
// finite, strictly increasing values.
std::vector<double> stepTimesMyr(const std::vector<double>& fileTimesMyr, int timeSteps);

}  // namespace nebula
