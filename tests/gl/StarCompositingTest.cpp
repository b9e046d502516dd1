// Stars composited with nebulae by depth (issue 4): a star in front of a dust slab of known
// optical depth is unattenuated, one inside is dimmed by the dust in front of it, one behind by
// all of it, per band (so it is reddened). Also: a sprite's pixels sum to the star's flux (the
// point-spread conserves energy at any size) and twice the distance gives a quarter of it.
//
// The graph is built by hand: a constant-density slab through NebulaDrawable and the stars
// through StarField, so the optical depth is known exactly: tau_b = density_scale * ratio_b *
// (path length inside the cube) / size.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/exponential.hpp>
#include <glm/geometric.hpp>
#include <osg/Group>
#include <string>

#include "GlTestSupport.h"
#include "physics/photometry_stars.h"
#include "physics/star_sprite.h"
#include "render/core/OffscreenRenderer.h"
#include "render/core/SceneGraphBuilder.h"
#include "render/core/ShaderLibrary.h"
#include "render/sky/StarField.h"
#include "scene/NebulaPlacement.h"

namespace nebula::test {
namespace {

constexpr int kWidth = 192;
constexpr int kHeight = 128;
constexpr double kFovDeg = 40.0;
const glm::dvec3 kEye(-30.0, 0.0, 0.0);
const glm::dvec3 kRatio(0.75, 1.0, 1.32);  // R_V = 3.1 (DESIGN.md): A_R/A_V, 1, A_B/A_V
constexpr double kDensityScale = 1.0;      // tau_V = 1 across the slab

NebulaSettings slabSettings()
{
    NebulaSettings slab;
    slab.name = "slab";
    slab.position = glm::dvec3(0.0);
    slab.sizePc = 10.0;
    slab.optics.densityScale = kDensityScale;
    slab.optics.extinctionRatio = kRatio;
    // A faint glow, so that subtracting the frame without the star has something to remove.
    slab.optics.dustColor = glm::dvec3(0.02, 0.015, 0.01);
    slab.optics.emissionStrength = 0.0;
    return slab;
}

// Length (pc) of the segment a-b inside the axis-aligned cube of `slab` (slab method).
double lengthInside(const NebulaSettings& slab, const glm::dvec3& a, const glm::dvec3& b)
{
    const glm::dvec3 lo = slab.position - 0.5 * slab.sizePc;
    const glm::dvec3 hi = slab.position + 0.5 * slab.sizePc;
    const glm::dvec3 d = b - a;
    double t0 = 0.0, t1 = 1.0;
    for (int i = 0; i < 3; ++i) {
        if (d[i] == 0.0) {
            if (a[i] < lo[i] || a[i] > hi[i]) return 0.0;
            continue;
        }
        double ta = (lo[i] - a[i]) / d[i], tb = (hi[i] - a[i]) / d[i];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    return t1 > t0 ? (t1 - t0) * glm::length(d) : 0.0;
}

glm::dvec3 expectedFlux(const StarSprite& star, const glm::dvec3& transmittance)
{
    const double m = apparentMagnitudeAt(star.absMag, glm::length(star.positionPc - kEye));
    return starSpriteFlux(m, 0.0) * star.colour * transmittance;
}

class StarScene {
public:
    explicit StarScene(bool withSlab, bool bloom = false)
        : _renderer(kWidth, kHeight, 1.0, _shaders), _root(new osg::Group), _bloom(bloom)
    {
        if (withSlab) {
            const NebulaSettings slab = slabSettings();
            VolumeLevel level;
            level.density = GridF(16, 16, 16, 1.0f);
            level.emission = GridF(16, 16, 16, 0.0f);
            _nebula = new NebulaDrawable(level, preferredVolumeTextureFormat(), _shaders);
            _nebula->setOptics(slab.optics);
            RayCastQuality quality;
            quality.steps = 32;
            quality.jitter = false;  // identical frames with and without the star
            _nebula->setQuality(quality);
            const glm::dmat4 m = worldFromTexture(slab);
            osg::ref_ptr<osg::MatrixTransform> transform =
                new osg::MatrixTransform(osg::Matrixd(&m[0][0]));
            transform->addChild(_nebula.get());
            _root->addChild(transform.get());
        }
        _renderer.setSceneContent(_root.get());
        _renderer.setCamera(CameraPose{kEye, glm::dvec3(0.0), glm::dvec3(0.0, 0.0, 1.0)}, kFovDeg);
    }

    // Sum of HDR radiance per band over the image with `star`, minus the same frame without it.
    glm::dvec3 renderedFlux(const StarSprite& star)
    {
        const HdrImage without = render(nullptr);
        const HdrImage with = render(&star);
        glm::dvec3 sum(0.0);
        for (size_t i = 0; i < with.rgba.size(); i += 4)
            for (int b = 0; b < 3; ++b) sum[b] += double(with.rgba[i + b]) - without.rgba[i + b];
        return sum;
    }

private:
    HdrImage render(const StarSprite* star)
    {
        osg::ref_ptr<osg::Node> node;
        if (star) {
            osg::ref_ptr<StarField> field = new StarField({*star}, star->positionPc, _shaders);
            field->setBloom(_bloom);
            if (_nebula) {
                const NebulaSettings slab = slabSettings();
                field->setNebulae({{_nebula->volumeTexture(), worldFromTexture(slab),
                                    slab.optics.densityScale, slab.optics.extinctionRatio}});
            }
            node = makeStarFieldNode(field.get());
            _root->addChild(node.get());
        }
        _renderer.renderFrame();
        if (star) {
            if (auto* program = dynamic_cast<const osg::Program*>(
                    node->asGroup()->getChild(0)->getStateSet()->getAttribute(
                        osg::StateAttribute::PROGRAM)))
                ShaderLibrary::requireLinked(
                    *program, *_renderer.viewer()->getCamera()->getGraphicsContext()->getState());
        }
        HdrImage image = _renderer.readHdr();
        if (node) _root->removeChild(node.get());
        return image;
    }

    ShaderLibrary _shaders;
    OffscreenRenderer _renderer;
    osg::ref_ptr<osg::Group> _root;
    osg::ref_ptr<NebulaDrawable> _nebula;
    bool _bloom = false;
};

StarSprite starAt(const glm::dvec3& position, double absMag = 0.0, double bv = 0.3)
{
    return StarSprite{position, absMag, starColourFromBv(bv)};
}

void expectBandsNear(const glm::dvec3& got, const glm::dvec3& expected, double relative,
                     const char* what)
{
    for (int b = 0; b < 3; ++b)
        EXPECT_NEAR(got[b], expected[b], relative * expected[b])
            << what << " band " << b << ": got " << got[b] << ", expected " << expected[b]
            << " (error " << 100.0 * (got[b] / expected[b] - 1.0) << " %)";
}

struct SlabCase {
    const char* name;
    glm::dvec3 position;
};

// 5 %: the requirement. What remains is the vertex shader's 64-steps-per-edge midpoint
// march (exact for constant density) and float rounding: well under 1 %.
TEST(StarCompositing, FrontInsideBehindSlabMatchCpuTransmittancePerBand)
{
    ASSERT_TRUE(haveGlContext());
    StarScene scene(true);
    const NebulaSettings slab = slabSettings();
    const SlabCase cases[] = {
        {"front", glm::dvec3(-15.0, -4.0, 1.0)},  // between camera and slab
        {"inside", glm::dvec3(0.0, 1.0, -1.0)},   // halfway through the slab
        {"behind", glm::dvec3(15.0, 4.0, 2.0)},   // the whole slab in front of it
    };
    for (const SlabCase& c : cases) {
        const StarSprite star = starAt(c.position);
        const double tauV = kDensityScale * lengthInside(slab, kEye, star.positionPc) / slab.sizePc;
        const glm::dvec3 transmittance = glm::exp(-tauV * kRatio);
        const glm::dvec3 expected = expectedFlux(star, transmittance);
        const glm::dvec3 got = scene.renderedFlux(star);
        std::printf(
            "[ StarCompositing ] %-6s tau_V %.4f  flux error per band R %+.1e%% G %+.1e%% "
            "B %+.1e%%\n",
            c.name, tauV, 100.0 * (got.r / expected.r - 1.0), 100.0 * (got.g / expected.g - 1.0),
            100.0 * (got.b / expected.b - 1.0));
        expectBandsNear(got, expected, 0.05, c.name);
        if (std::string(c.name) == "front") {
            EXPECT_EQ(tauV, 0.0);
        } else {
            // Reddened: blue loses more than red, relative to the star's own colour.
            EXPECT_LT(got.b / star.colour.b, got.r / star.colour.r) << c.name;
        }
    }
}

// 2 %: the brief's bound. The point-spread is normalised over exactly the pixels it covers, so
// only float summation is left; the faint star (minimum sprite size) and several sub-pixel
// positions check that the normalisation does not depend on size or phase.
TEST(StarCompositing, SpriteFluxIsTheStarsFlux)
{
    ASSERT_TRUE(haveGlContext());
    StarScene scene(false);
    for (double absMag : {-3.0, 0.0, 6.0, 12.0}) {
        for (double shift : {0.0, 0.013, 0.041}) {
            const StarSprite star = starAt(glm::dvec3(0.0, shift, 0.5 * shift), absMag, 1.2);
            const glm::dvec3 expected = expectedFlux(star, glm::dvec3(1.0));
            expectBandsNear(scene.renderedFlux(star), expected, 0.02, "energy");
        }
    }
}

// [stars] bloom widens bright stars' halos and boxes (up to 48 px): the sprite still sums to the
// star's flux, 2 % as above (the box stays inside the 192 x 128 image for these stars).
TEST(StarCompositing, BloomKeepsEveryStarsFlux)
{
    ASSERT_TRUE(haveGlContext());
    StarScene scene(false, true);
    for (double absMag : {-6.0, -3.0, 0.0, 6.0}) {
        const StarSprite star = starAt(glm::dvec3(0.0, 0.013, 0.02), absMag, 1.2);
        expectBandsNear(scene.renderedFlux(star), expectedFlux(star, glm::dvec3(1.0)), 0.02,
                        "bloom energy");
    }
}

// 2 %: as above; both sprites conserve energy, so the ratio is the inverse-square law.
TEST(StarCompositing, TwiceTheDistanceIsAQuarterOfTheFlux)
{
    ASSERT_TRUE(haveGlContext());
    StarScene scene(false);
    const glm::dvec3 direction = glm::normalize(glm::dvec3(1.0, 0.1, -0.05));
    const glm::dvec3 near = scene.renderedFlux(starAt(kEye + 20.0 * direction));
    const glm::dvec3 far = scene.renderedFlux(starAt(kEye + 40.0 * direction));
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(far[b] / near[b], 0.25, 0.02 * 0.25) << "band " << b;
}

// The wiring: [[star]] entries of a scene reach the image through buildSceneGraph, with
// [stars] brightness applied. 2 % as for the energy test.
TEST(StarCompositing, SceneStarEntriesAreDrawn)
{
    ASSERT_TRUE(haveGlContext());
    Scene scene;
    scene.stars.present = true;
    scene.stars.brightness = 1.0;
    scene.starList.push_back(StarSettings{"a", glm::dvec3(0.0, 0.5, 0.0), 1.0, 0.0});
    ShaderLibrary shaders;
    BuiltScene built = buildSceneGraph(scene, preferredVolumeTextureFormat(), shaders);
    ASSERT_EQ(built.starFields.size(), 1u);
    OffscreenRenderer renderer(kWidth, kHeight, 1.0, shaders);
    renderer.setSceneContent(built.root.get());
    renderer.setCamera(CameraPose{kEye, glm::dvec3(0.0), glm::dvec3(0.0, 0.0, 1.0)}, kFovDeg);
    renderer.renderFrame();
    const HdrImage image = renderer.readHdr();
    glm::dvec3 sum(0.0);
    for (size_t i = 0; i < image.rgba.size(); i += 4)
        for (int b = 0; b < 3; ++b) sum[b] += image.rgba[i + b];
    const StarSprite star = starAt(scene.starList[0].position, 1.0, 0.0);
    expectBandsNear(sum, 2.0 * expectedFlux(star, glm::dvec3(1.0)), 0.02, "scene star");

    scene.stars.enabled = false;
    EXPECT_TRUE(buildSceneGraph(scene, preferredVolumeTextureFormat(), shaders).starFields.empty());
}

}  // namespace
}  // namespace nebula::test
