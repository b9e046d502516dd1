// temperatureFromSpectralType against the Pecaut & Mamajek 2013 table it encodes (exact at whole
// subclasses), interpolation between subclasses and across classes, and refused text.

#include "physics/spectral_type.h"

#include <gtest/gtest.h>

#include <cmath>

namespace nebula {
namespace {

TEST(SpectralType, WholeSubclassesAreTheTableValues)
{
    EXPECT_EQ(temperatureFromSpectralType("O7"), 37100.0);    // theta1 Ori C is O6-7
    EXPECT_EQ(temperatureFromSpectralType("B8"), 12300.0);    // Rigel, B8 Ia: ~12 100 K
    EXPECT_EQ(temperatureFromSpectralType("A0"), 9700.0);     // Vega: 9600 K
    EXPECT_EQ(temperatureFromSpectralType("G2"), 5770.0);     // the Sun: 5772 K
    EXPECT_EQ(temperatureFromSpectralType("M2Iab"), 3560.0);  // the class is not read
}

TEST(SpectralType, HalfSubclassesInterpolateAlsoAcrossClasses)
{
    EXPECT_DOUBLE_EQ(temperatureFromSpectralType("O9.5"), 0.5 * (33300.0 + 31400.0));
    EXPECT_DOUBLE_EQ(temperatureFromSpectralType("B9.5"), 0.5 * (10700.0 + 9700.0));
    EXPECT_EQ(temperatureFromSpectralType("b0"), 31400.0);  // case ignored
}

TEST(SpectralType, UnknownTextIsNaN)
{
    for (const char* text : {"", "B", "X5", "?", "A?", "kA2hA5mA7V", "5B"})
        EXPECT_TRUE(std::isnan(temperatureFromSpectralType(text))) << text;
}

}  // namespace
}  // namespace nebula
