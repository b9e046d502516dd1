#include "GlTestSupport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <thread>

#include "app/EglContext.h"
#include "app/ImageWriter.h"
#include "scene/SceneLoader.h"

namespace nebula::test {

namespace {

class GlEnvironment : public ::testing::Environment {
public:
    void SetUp() override
    {
        std::string error;
        context = EglContext::create(error);
        if (!context)
            std::fprintf(stderr, "[gl tests] %s\n", error.c_str());
        else
            std::fprintf(stderr, "[gl tests] %s\n", context->description().c_str());
    }
    void TearDown() override { context.reset(); }
    std::unique_ptr<EglContext> context;
};

GlEnvironment* environment =
    static_cast<GlEnvironment*>(::testing::AddGlobalTestEnvironment(new GlEnvironment));

}  // namespace

bool haveGlContext() { return environment->context != nullptr; }

bool isLlvmpipe()
{
    return haveGlContext() &&
           environment->context->description().find("llvmpipe") != std::string::npos;
}

Scene loadTestScene(const std::string& relativePath)
{
    SceneLoadResult result = loadSceneFile(std::string(NEBULA_TESTS_DIR) + "/" + relativePath);
    for (const SceneError& e : result.errors) ADD_FAILURE() << e.format();
    return result.scene;
}

std::string outputPath(const std::string& fileName)
{
    return std::string(NEBULA_TEST_OUTPUT_DIR) + "/" + fileName;
}

int runNebulaLogged(const std::string& logPath, const std::string& arguments)
{
    // The cache of generated volumes is shared with the other tests (NEBULA_CACHE_DIR as set).
    const std::string command =
        "'" NEBULA_EXECUTABLE "' " + arguments + " >>'" + logPath + "' 2>&1";
    const int status = std::system(command.c_str());
    if (status != 0) {
        std::ifstream in(logPath);
        std::cout << in.rdbuf();
    }
    return status;
}

bool waitUntil(const std::string& what, const std::function<bool()>& done,
               const std::function<void()>& step, std::chrono::milliseconds pause,
               std::chrono::milliseconds timeout)
{
    const auto start = std::chrono::steady_clock::now();
    int tries = 0;
    while (!done()) {
        const auto waited = std::chrono::steady_clock::now() - start;
        if (waited >= timeout) {
            ADD_FAILURE() << "timed out after " << std::setprecision(3)
                          << std::chrono::duration<double>(waited).count() << " s (" << tries
                          << " tries) waiting until " << what;
            return false;
        }
        if (step) step();
        ++tries;
        std::this_thread::sleep_for(pause);
    }
    return true;
}

ImageDifference compareLdr(const LdrImage& a, const LdrImage& b, int perPixelThreshold)
{
    ImageDifference d;
    if (a.width != b.width || a.height != b.height) {
        d.rmse = d.maxAbs = 255;
        d.fractionOver = 1.0;
        return d;
    }
    double sumSq = 0.0;
    size_t over = 0;
    const size_t pixels = size_t(a.width) * a.height;
    for (size_t p = 0; p < pixels; ++p) {
        int pixelMax = 0;
        for (int c = 0; c < 3; ++c) {
            const int diff = std::abs(int(a.rgba[4 * p + c]) - int(b.rgba[4 * p + c]));
            sumSq += double(diff) * diff;
            pixelMax = std::max(pixelMax, diff);
        }
        d.maxAbs = std::max(d.maxAbs, pixelMax);
        if (pixelMax > perPixelThreshold) ++over;
    }
    d.rmse = std::sqrt(sumSq / (3.0 * pixels));
    d.fractionOver = double(over) / pixels;
    return d;
}

namespace {

std::string referenceFile(const std::string& name)
{
    return std::string(NEBULA_TESTS_DIR) + "/reference/" + name + ".png";
}

}  // namespace

bool rewriteReferenceIfAsked(const std::string& name, const LdrImage& candidate)
{
    if (std::getenv("NEBULA_UPDATE_REFERENCES") == nullptr) return false;
    writePng(referenceFile(name), candidate);
    std::printf("[ REFERENCE ] references rewritten: %s\n", referenceFile(name).c_str());
    return true;
}

ImageDifference compareWithReference(const std::string& name, const LdrImage& candidate,
                                     int perPixelThreshold, bool& referenceFound)
{
    const std::string referencePath = referenceFile(name);
    referenceFound = std::filesystem::exists(referencePath);
    if (!referenceFound) {
        writePng(outputPath(name + ".candidate.png"), candidate);
        return ImageDifference{255, 255, 1.0};
    }
    const LdrImage reference = readPng(referencePath);
    const ImageDifference d = compareLdr(candidate, reference, perPixelThreshold);
    if (d.maxAbs > 0 && reference.width == candidate.width &&
        reference.height == candidate.height) {
        // Amplified absolute difference: x8 so that a few 8-bit levels are visible.
        LdrImage diff = candidate;
        for (size_t i = 0; i < diff.rgba.size(); ++i)
            diff.rgba[i] = i % 4 == 3
                               ? 255
                               : uint8_t(std::min(255, 8 * std::abs(int(candidate.rgba[i]) -
                                                                    int(reference.rgba[i]))));
        writePng(outputPath(name + ".candidate.png"), candidate);
        writePng(outputPath(name + ".diff.png"), diff);
    }
    return d;
}

double peakRelativeRmse(const HdrImage& a, const HdrImage& reference)
{
    double sum = 0.0, peak = 0.0;
    size_t count = 0;
    for (size_t i = 0; i < reference.rgba.size(); ++i) {
        if (i % 4 == 3) continue;
        const double d = double(a.rgba[i]) - reference.rgba[i];
        sum += d * d;
        peak = std::max(peak, double(reference.rgba[i]));
        ++count;
    }
    return std::sqrt(sum / double(count)) / peak;
}

bool expectMatchesSceneReference(const std::string& name, const LdrImage& image)
{
    if (rewriteReferenceIfAsked(name, image)) return true;
    using T = SceneReferenceTolerance;
    bool referenceFound = false;
    const ImageDifference d = compareWithReference(name, image, T::kPerPixelLevels, referenceFound);
    EXPECT_TRUE(referenceFound) << "no reference image for " << name << "; candidate written to "
                                << outputPath(name + ".candidate.png");
    if (!referenceFound) return false;
    EXPECT_LE(d.rmse, T::kMaxRmse) << name;
    EXPECT_LE(d.fractionOver, T::kMaxFractionOver) << name;
    EXPECT_LE(d.maxAbs, T::kMaxAbs) << name;
    return false;
}

}  // namespace nebula::test
