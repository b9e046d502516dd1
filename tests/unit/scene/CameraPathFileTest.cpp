// Per-frame camera files (scene/CameraPathFile.h): written and read back bitwise (17 digits, unit
// vectors kept as written), and every kind of bad row refused with file:line and the field.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "scene/CameraPathFile.h"

namespace nebula::test {
namespace {

std::string writeText(const std::string& name, const std::string& text)
{
    const std::string path = std::string(NEBULA_TEST_OUTPUT_DIR) + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

const char* kHeader =
    "time_s,eye_x_pc,eye_y_pc,eye_z_pc,forward_x,forward_y,forward_z,up_x,up_y,up_z,fov_deg\n";

TEST(CameraPathFile, RoundTripIsBitwise)
{
    std::vector<CameraSample> samples;
    for (int i = 0; i < 5; ++i) {
        CameraSample s;
        s.timeSeconds = i / 29.97;
        s.eye = {-120.3 + i / 7.0, 391.123456789012 - i * 1e-7, -17.0 / 3.0};
        const double a = 0.1 * i;
        s.forward = {std::cos(a), std::sin(a), 0.0};
        s.up = {0.0, 0.0, 1.0};
        s.fovDegrees = 45.0 - i / 3.0;
        samples.push_back(s);
    }
    const std::string path = writeText("camera_round_trip.csv", cameraPathText(samples, "test"));
    const CameraPathReadResult read = readCameraPathFile(path);
    ASSERT_TRUE(read.ok()) << read.error;
    ASSERT_EQ(read.samples.size(), samples.size());
    for (size_t i = 0; i < samples.size(); ++i) {
        EXPECT_EQ(read.samples[i].timeSeconds, samples[i].timeSeconds);
        EXPECT_EQ(read.samples[i].eye, samples[i].eye);
        EXPECT_EQ(read.samples[i].forward, samples[i].forward);
        EXPECT_EQ(read.samples[i].up, samples[i].up);
        EXPECT_EQ(read.samples[i].fovDegrees, samples[i].fovDegrees);
    }
}

TEST(CameraPathFile, ExposureAndOverlayRoundTripAndMayBeLeftOut)
{
    std::vector<CameraSample> samples(3);
    for (int i = 0; i < 3; ++i) samples[i].timeSeconds = i;
    samples[0].exposureStops = -1.25;
    samples[0].overlayOpacity = 0.75;
    samples[1].overlayOpacity = 0.0;  // a flight that fades the overlay out, with no exposure
    const std::string path = writeText("camera_overlay.csv", cameraPathText(samples, "test"));
    const CameraPathReadResult read = readCameraPathFile(path);
    ASSERT_TRUE(read.ok()) << read.error;
    ASSERT_EQ(read.samples.size(), 3u);
    EXPECT_EQ(read.samples[0].exposureStops, std::optional<double>(-1.25));
    EXPECT_EQ(read.samples[0].overlayOpacity, std::optional<double>(0.75));
    EXPECT_FALSE(read.samples[1].exposureStops);
    EXPECT_EQ(read.samples[1].overlayOpacity, std::optional<double>(0.0));
    EXPECT_FALSE(read.samples[2].exposureStops);
    EXPECT_FALSE(read.samples[2].overlayOpacity);

    // Files written before the overlay column (12 columns) still read.
    const std::string older = writeText(
        "camera_exposure_only.csv",
        "time_s,eye_x_pc,eye_y_pc,eye_z_pc,forward_x,forward_y,forward_z,up_x,up_y,up_z,fov_deg,"
        "exposure_stops\n0,0,0,0,0,1,0,0,0,1,45,2\n");
    const CameraPathReadResult old = readCameraPathFile(older);
    ASSERT_TRUE(old.ok()) << old.error;
    EXPECT_EQ(old.samples[0].exposureStops, std::optional<double>(2.0));
    EXPECT_FALSE(old.samples[0].overlayOpacity);
}

TEST(CameraPathFile, NonUnitVectorsAreNormalisedAndUpMadeOrthogonal)
{
    const std::string path =
        writeText("camera_normalise.csv", std::string(kHeader) + "0,1,2,3,0,2,0,0,1,1,30\n");
    const CameraPathReadResult read = readCameraPathFile(path);
    ASSERT_TRUE(read.ok()) << read.error;
    EXPECT_EQ(read.samples[0].forward, glm::dvec3(0.0, 1.0, 0.0));
    EXPECT_NEAR(read.samples[0].up.z, 1.0, 1e-15);
    EXPECT_NEAR(read.samples[0].up.y, 0.0, 1e-15);
}

struct BadRow {
    const char* name;
    std::string text;
    std::string expected;  // fragment of the error
};

TEST(CameraPathFile, BadFilesAreRefusedWithLineAndField)
{
    const std::string good = "0,0,0,0,0,1,0,0,0,1,45\n";
    const BadRow cases[] = {
        {"nan", std::string(kHeader) + good + "0.1,nan,0,0,0,1,0,0,0,1,45\n",
         ":3: eye_x_pc: expected a finite number, got 'nan'"},
        {"order", std::string(kHeader) + good + "0,0,0,0,0,1,0,0,0,1,45\n",
         ":3: time_s: must increase from row to row"},
        {"zero_forward", std::string(kHeader) + "0,0,0,0,0,0,0,0,0,1,45\n",
         ":2: forward: must not be zero"},
        {"parallel_up", std::string(kHeader) + "0,0,0,0,0,1,0,0,2,0,45\n",
         ":2: up: must not be zero or parallel to forward"},
        {"fov", std::string(kHeader) + "0,0,0,0,0,1,0,0,0,1,180\n",
         ":2: fov_deg: expected 0.01 to 179 degrees, got 180"},
        {"short_row", std::string(kHeader) + "0,0,0,0,0,1,0,0,0,1\n", ":2:"},
        {"no_rows", std::string(kHeader), "no camera rows after the header"},
        {"overlay",
         "time_s,eye_x_pc,eye_y_pc,eye_z_pc,forward_x,forward_y,forward_z,up_x,up_y,up_z,fov_deg,"
         "overlay_opacity\n0,0,0,0,0,1,0,0,0,1,45,1.5\n",
         ":2: overlay_opacity: expected 0 to 1, got 1.5"},
        {"overlay_word",
         "time_s,eye_x_pc,eye_y_pc,eye_z_pc,forward_x,forward_y,forward_z,up_x,up_y,up_z,fov_deg,"
         "overlay_opacity\n0,0,0,0,0,1,0,0,0,1,45,half\n",
         ":2: overlay_opacity: expected a finite number, got 'half'"},
        {"bad_header", "time,x,y,z\n" + good, "camera_bad_header.csv"},
    };
    for (const BadRow& c : cases) {
        const std::string path = writeText(std::string("camera_") + c.name + ".csv", c.text);
        const CameraPathReadResult read = readCameraPathFile(path);
        EXPECT_FALSE(read.ok()) << c.name;
        EXPECT_NE(read.error.find(c.expected), std::string::npos) << c.name << ": " << read.error;
        EXPECT_NE(read.error.find(path), std::string::npos)
            << c.name << ": names no file: " << read.error;
        EXPECT_TRUE(read.samples.empty()) << c.name;
    }
}

}  // namespace
}  // namespace nebula::test
