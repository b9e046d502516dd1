// The constants C++ and GLSL share are written once (render/core/ShaderConstants.h and the physics
// headers) and reach every shader through the preamble ShaderLibrary inserts. These tests fail
// when a shader writes one of them as a literal again, or the preamble disagrees with the C++.
#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "physics/compositing.h"
#include "physics/histogram.h"
#include "physics/reflection_optics.h"
#include "render/core/EmbeddedShaders.h"
#include "render/core/ShaderConstants.h"
#include "render/core/ShaderLibrary.h"
#include "render/sky/StarField.h"

using namespace nebula;

namespace {

std::map<std::string, std::string> preambleDefines()
{
    std::map<std::string, std::string> defines;
    std::istringstream lines(shaderConstantsPreamble());
    std::string line;
    const std::regex define(R"(#define (NEBULA_[A-Z0-9_]+) (\S+))");
    std::smatch m;
    while (std::getline(lines, line)) {
        EXPECT_TRUE(std::regex_match(line, m, define)) << "not a #define line: " << line;
        if (!m.empty()) defines[m[1]] = m[2];
    }
    return defines;
}

int intDefine(const std::map<std::string, std::string>& d, const std::string& name)
{
    const auto it = d.find(name);
    if (it == d.end()) {
        ADD_FAILURE() << name << " missing from the preamble";
        return -1;
    }
    return std::stoi(it->second);
}

}  // namespace

TEST(ShaderConstants, PreambleEqualsTheCppConstants)
{
    const auto d = preambleDefines();
    EXPECT_EQ(intDefine(d, "NEBULA_MAX_SEGMENTS"), kMaxRaySegments);
    EXPECT_EQ(intDefine(d, "NEBULA_MAX_ILLUMINATING_STARS"), kMaxIlluminatingStars);
    EXPECT_EQ(intDefine(d, "NEBULA_MAX_STAR_NEBULAE"), StarField::kMaxNebulae);
    EXPECT_EQ(intDefine(d, "NEBULA_HISTOGRAM_BINS"), kHistogramBins);
    EXPECT_EQ(intDefine(d, "NEBULA_TONE_MAP_LINEAR"), toneMapCode(ToneMap::Linear));
    EXPECT_EQ(intDefine(d, "NEBULA_TONE_MAP_REINHARD"), toneMapCode(ToneMap::Reinhard));
    EXPECT_EQ(intDefine(d, "NEBULA_TONE_MAP_ACES"), toneMapCode(ToneMap::Aces));
    EXPECT_EQ(intDefine(d, "NEBULA_NORMALIZATION_OFF"),
              normalizationCode(HistogramNormalization::Off));
    EXPECT_EQ(intDefine(d, "NEBULA_NORMALIZATION_LUMINANCE"),
              normalizationCode(HistogramNormalization::Luminance));
    EXPECT_EQ(intDefine(d, "NEBULA_NORMALIZATION_PER_BAND"),
              normalizationCode(HistogramNormalization::PerBand));
    // The star point-spread (physics/star_sprite.h): the float nearest each.
    const std::pair<const char*, double> star[] = {
        {"NEBULA_STAR_CORE_SIGMA", kStarCoreSigmaPx},
        {"NEBULA_STAR_HALO_SIGMA", kStarHaloSigmaPx},
        {"NEBULA_STAR_HALO_FRACTION", kStarHaloFraction},
        {"NEBULA_STAR_VISIBLE_RADIANCE", kStarVisibleRadiance},
        {"NEBULA_STAR_MIN_RADIUS", kStarMinRadiusPx},
        {"NEBULA_STAR_MAX_RADIUS", kStarMaxRadiusPx},
        {"NEBULA_STAR_BLOOM_REFERENCE_FLUX", kStarBloomReferenceFlux},
        {"NEBULA_STAR_BLOOM_MAX_SIGMA", kStarBloomMaxSigmaPx},
        {"NEBULA_STAR_BLOOM_MAX_RADIUS", kStarBloomMaxRadiusPx},
        {"NEBULA_STAR_BLOOM_FRACTION_PER_DECADE", kStarBloomFractionPerDecade},
        {"NEBULA_STAR_BLOOM_MAX_FRACTION", kStarBloomMaxFraction}};
    for (const auto& [name, value] : star) {
        ASSERT_TRUE(d.count(name)) << name;
        EXPECT_EQ(std::stod(d.at(name)), value) << name;
    }
    ASSERT_TRUE(d.count("NEBULA_EARLY_TERMINATION_TRANSMITTANCE"));
    EXPECT_EQ(std::stod(d.at("NEBULA_EARLY_TERMINATION_TRANSMITTANCE")),
              kEarlyTerminationTransmittance);
    // The codes are distinct, or the shader could not tell the modes apart.
    EXPECT_NE(toneMapCode(ToneMap::Linear), toneMapCode(ToneMap::Reinhard));
    EXPECT_NE(toneMapCode(ToneMap::Reinhard), toneMapCode(ToneMap::Aces));
    EXPECT_NE(toneMapCode(ToneMap::Linear), toneMapCode(ToneMap::Aces));
    EXPECT_NE(normalizationCode(HistogramNormalization::Off),
              normalizationCode(HistogramNormalization::Luminance));
    EXPECT_NE(normalizationCode(HistogramNormalization::Luminance),
              normalizationCode(HistogramNormalization::PerBand));
    EXPECT_NE(normalizationCode(HistogramNormalization::Off),
              normalizationCode(HistogramNormalization::PerBand));
}

TEST(ShaderConstants, NoShaderWritesASharedConstantAsALiteral)
{
    // The GLSL names of the shared constants: each must be defined from a NEBULA_ macro.
    const std::regex named(
        R"(const\s+(int|float)\s+(kMaxSegments|kMaxNebulae|kOverlayBins|kToneMap\w*|)"
        R"(kNormalization\w*|kEarlyTerminationTransmittance|kCoreSigma|kHaloSigma|)"
        R"(kHaloFraction|kVisibleRadiance|kMinRadius|kMaxRadius)\s*=\s*([^;]*);)");
    // A uniform array sized by a number instead of a name.
    const std::regex literalArray(R"(uniform\s+\w+\s+\w+\s*\[\s*[0-9])");
    const std::regex maxSegments(R"(\b7100\b)");
    ASSERT_FALSE(embeddedShaders().empty());
    for (const EmbeddedShader& shader : embeddedShaders()) {
        const std::string text = shader.source;
        for (auto it = std::sregex_iterator(text.begin(), text.end(), named);
             it != std::sregex_iterator(); ++it)
            EXPECT_EQ((*it)[3].str().rfind("NEBULA_", 0), 0u)
                << shader.name << ": " << (*it)[0] << " (use the injected macro)";
        std::smatch m;
        EXPECT_FALSE(std::regex_search(text, m, literalArray))
            << shader.name << ": " << m[0] << " (size arrays with an injected macro)";
        EXPECT_FALSE(std::regex_search(text, maxSegments)) << shader.name;
        // Every stage starts with #version, so the preamble can go right after it.
        const std::string name = shader.name;
        if (name.find("common/") != 0) {
            EXPECT_EQ(text.rfind("#version", 0), 0u) << name;
        }
    }
}

TEST(ShaderConstants, EveryProgramGetsThePreambleAfterItsVersionLine)
{
    ShaderLibrary shaders("");
    osg::ref_ptr<osg::Program> program =
        shaders.program("post_tonemap", "fullscreen.vert.glsl", "post_tonemap.frag.glsl",
                        "#define NEBULA_TEST 1\n");
    ASSERT_EQ(program->getNumShaders(), 2u);
    for (unsigned i = 0; i < program->getNumShaders(); ++i) {
        const std::string text = program->getShader(i)->getShaderSource();
        const size_t lineEnd = text.find('\n');
        ASSERT_EQ(text.rfind("#version", 0), 0u);
        EXPECT_EQ(
            text.compare(lineEnd + 1, shaderConstantsPreamble().size(), shaderConstantsPreamble()),
            0);
        EXPECT_NE(text.find(shaderConstantsPreamble() + "#define NEBULA_TEST 1\n"),
                  std::string::npos);
    }
}
