// The photograph's field as the Sun sees a nebula's cube (data/PhotoField.h): where a spot on
// the sky lands, and what is subtracted and faded.

#include <gtest/gtest.h>

#include <cmath>

#include "SyntheticPhotograph.h"
#include "data/PhotoField.h"
#include "physics/tone_mapping.h"

namespace nebula {
namespace {

constexpr double kRa = 84.0, kDec = -5.0;  // a field like M42's
constexpr int kPx = 256;                   // 0.5 deg over 256 px: 7" a pixel

Photograph photograph() { return test::orionFieldPhotograph("field.png"); }

// A dark sky of level 10 with one bright 5x5 spot at (ra, dec).
RgbImage spotAt(const PhotographMapping& mapping, double ra, double dec)
{
    RgbImage image{kPx, kPx, std::vector<std::uint8_t>(size_t(kPx) * kPx * 3, 10)};
    const glm::dvec2 c = mapping.skyToPixel(ra, dec);
    for (int y = int(c.y) - 2; y <= int(c.y) + 2; ++y)
        for (int x = int(c.x) - 2; x <= int(c.x) + 2; ++x)
            for (int b = 0; b < 3; ++b) image.rgb[(size_t(y) * kPx + x) * 3 + b] = 250;
    return image;
}

glm::dvec2 brightestPixel(const PhotoField& field)
{
    size_t best = 0;
    for (size_t i = 0; i < field.radiance.size(); ++i)
        if (field.radiance[i].x > field.radiance[best].x) best = i;
    return {double(best % size_t(field.size)), double(best / size_t(field.size))};
}

TEST(PhotoField, NorthIsUpAndEastLeftAsSeenFromTheSun)
{
    PhotographMapping mapping;
    std::string error;
    ASSERT_TRUE(mapping.build(photograph(), kPx, kPx, error)) << error;
    // The cube spans 0.4 deg at the nebula's distance: 0.4 deg * 1000 pc.
    const double distance = 1000.0, size = distance * 0.4 * M_PI / 180.0;
    PhotoFieldOptions options;
    options.size = 40;  // 0.01 deg a pixel
    options.edgeFade = 0.0;
    // 0.1 deg north and 0.1 deg east of the centre: up (row 20 - 10) and left (column 20 - 10).
    const double east = 0.1 / std::cos(kDec * M_PI / 180.0);
    const PhotoField field = photoField(spotAt(mapping, kRa + east, kDec + 0.1), mapping, kRa, kDec,
                                        size, distance, options);
    const glm::dvec2 at = brightestPixel(field);
    // 1 px: the spot is 5 photograph pixels (0.01 deg) wide, one field pixel.
    EXPECT_NEAR(at.x, 9.5, 1.0);
    EXPECT_NEAR(at.y, 9.5, 1.0);
    EXPECT_DOUBLE_EQ(field.coverage, 1.0);  // the cube's 0.4 deg inside the 0.5 deg photograph
    // The sky (level 10 everywhere else) is what is subtracted.
    EXPECT_NEAR(field.background.x, srgbToLinear(10.0 / 255.0), 1e-9);
    EXPECT_EQ(field.radiance[0], glm::dvec3(0.0));
}

TEST(PhotoField, TheEdgesFadeAndWhatLiesOutsideIsCounted)
{
    PhotographMapping mapping;
    std::string error;
    ASSERT_TRUE(mapping.build(photograph(), kPx, kPx, error)) << error;
    RgbImage grey{kPx, kPx, std::vector<std::uint8_t>(size_t(kPx) * kPx * 3, 128)};
    PhotoFieldOptions options;
    options.size = 32;
    options.subtractBackground = false;
    // A cube twice the photograph's width: the outer ring of the field lies outside it.
    const double distance = 1000.0, size = distance * 1.0 * M_PI / 180.0;
    const PhotoField field = photoField(grey, mapping, kRa, kDec, size, distance, options);
    EXPECT_NEAR(field.coverage, 0.25, 0.01);  // (0.5 / 1.0)^2 of the area
    const double value = srgbToLinear(128.0 / 255.0);
    EXPECT_NEAR(field.radiance[size_t(16) * 32 + 16].x, value, 1e-9);  // inside, unfaded
    EXPECT_EQ(field.radiance[size_t(16) * 32 + 0].x, 0.0);             // outside the photograph
    EXPECT_THROW(photoField(RgbImage{}, mapping, kRa, kDec, size, distance, options),
                 std::invalid_argument);
    RgbImage other{64, 64, std::vector<std::uint8_t>(64 * 64 * 3, 0)};
    EXPECT_THROW(photoField(other, mapping, kRa, kDec, size, distance, options),
                 std::invalid_argument);
}

}  // namespace
}  // namespace nebula
