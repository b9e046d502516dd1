// Timing of the illumination sweep (issue 3: 128^3 with one star well under a second, 256^3 at
// most 2 s on 2 cores). Prints, never asserts a time: machines differ and are shared.
// The 256^3 case is disabled by default (it needs ~0.5 GB and several seconds with the density
// set-up); run it with
//   nebula_unit_physics --gtest_filter='IlluminationTiming.*' --gtest_also_run_disabled_tests
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <thread>
#include <vector>

#include "physics/illumination.h"

using namespace nebula;

namespace {

// Smooth, cheap-to-make density (the timing does not depend on the values): a few sines.
std::vector<float> density(int n)
{
    std::vector<float> d(size_t(n) * n * n);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                d[(size_t(k) * n + j) * n + i] =
                    float(1.0 + 0.5 * std::sin(0.31 * i) * std::cos(0.27 * j + 0.1 * k));
    return d;
}

void timeSweep(int n)
{
    const std::vector<float> d = density(n);
    const DensityGridView g{n, n, n, d.data()};
    IlluminationMedium m;
    m.relativeExtinction = {0.7502, 1.0, 1.3245};
    const std::vector<PointStar> stars{{{0.43, 0.55, 0.51}, {1.0, 1.0, 1.0}}};
    const auto t0 = std::chrono::steady_clock::now();
    const IlluminationField f = illuminate(g, stars, m);
    const auto t1 = std::chrono::steady_clock::now();
    const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    std::cout << "[IlluminationTiming] " << n << "^3, 1 star, 3 bands, "
              << std::thread::hardware_concurrency() << " threads: " << ms << " ms\n";
    ASSERT_EQ(f.values.size(), size_t(n) * n * n * 3);
    EXPECT_TRUE(std::isfinite(f.values[f.values.size() / 2]));
}

}  // namespace

TEST(IlluminationTiming, Sweep128) { timeSweep(128); }

TEST(IlluminationTiming, DISABLED_Sweep256) { timeSweep(256); }
