#include "data/TimeSteps.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace nebula {

namespace {

void requireIncreasing(const std::vector<double>& times, const char* what)
{
    if (times.empty()) throw std::invalid_argument(std::string(what) + ": no time steps");
    for (size_t k = 0; k < times.size(); ++k) {
        if (!std::isfinite(times[k]))
            throw std::invalid_argument(std::string(what) + ": time of step " + std::to_string(k) +
                                        " is not finite");
        if (k > 0 && !(times[k] > times[k - 1]))
            throw std::invalid_argument(std::string(what) + ": time of step " + std::to_string(k) +
                                        " is not after the time of step " + std::to_string(k - 1));
    }
}

}  // namespace

TimeBracket bracketTime(const std::vector<double>& timesMyr, double tMyr)
{
    // A full check per call: a file has at most kNebulaFileMaxTimeSteps steps, nothing beside
    // a frame's ray casting, and a silently wrong bracket would be far harder to find.
    requireIncreasing(timesMyr, "bracketTime");
    if (std::isnan(tMyr)) throw std::invalid_argument("bracketTime: the time is NaN");
    const int last = static_cast<int>(timesMyr.size()) - 1;
    if (tMyr <= timesMyr.front()) return {0, 0, 0.0};
    if (tMyr >= timesMyr.back()) return {last, last, 0.0};

    // First time after t; the one before it is at or before t (t > front).
    const auto after = std::upper_bound(timesMyr.begin(), timesMyr.end(), tMyr);
    const int upper = static_cast<int>(after - timesMyr.begin());
    const int lower = upper - 1;
    if (timesMyr[size_t(lower)] == tMyr) return {lower, lower, 0.0};
    const double t0 = timesMyr[size_t(lower)], t1 = timesMyr[size_t(upper)];
    // Rounding (or t1 - t0 overflowing) could give exactly 0 or 1 for a t strictly between the
    // two; keep the promise that a bracket of two steps blends both.
    const double blend = std::clamp((tMyr - t0) / (t1 - t0), std::numeric_limits<double>::min(),
                                    std::nextafter(1.0, 0.0));
    return {lower, upper, blend};
}

std::vector<double> stepTimesMyr(const std::vector<double>& fileTimesMyr, int timeSteps)
{
    if (timeSteps < 1)
        throw std::invalid_argument("stepTimesMyr: expected at least 1 time step, got " +
                                    std::to_string(timeSteps));
    if (fileTimesMyr.empty()) {
        std::vector<double> times(static_cast<size_t>(timeSteps));
        for (int k = 0; k < timeSteps; ++k) times[size_t(k)] = double(k);
        return times;
    }
    if (fileTimesMyr.size() != size_t(timeSteps))
        throw std::invalid_argument("stepTimesMyr: expected " + std::to_string(timeSteps) +
                                    " times (one per step), got " +
                                    std::to_string(fileTimesMyr.size()));
    requireIncreasing(fileTimesMyr, "stepTimesMyr");
    return fileTimesMyr;
}

}  // namespace nebula
