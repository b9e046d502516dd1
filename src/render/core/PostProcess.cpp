#include "render/core/PostProcess.h"

#include <osg/Depth>
#include <osg/Geometry>

#include "render/core/HistogramOverlay.h"
#include "render/core/ShaderConstants.h"
#include "render/core/ShaderLibrary.h"

namespace nebula {

namespace {

osg::ref_ptr<osg::Geometry> fullScreenQuad()
{
    osg::ref_ptr<osg::Geometry> quad = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> corners = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec2Array> uvs = new osg::Vec2Array;
    const float xy[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (const auto& c : xy) {
        corners->push_back(osg::Vec3(c[0], c[1], 0));
        uvs->push_back(osg::Vec2(0.5f * (c[0] + 1), 0.5f * (c[1] + 1)));
    }
    quad->setVertexArray(corners.get());
    quad->setTexCoordArray(0, uvs.get());
    quad->addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLE_FAN, 0, 4));
    quad->setUseDisplayList(false);
    quad->setUseVertexBufferObjects(true);
    quad->setCullingActive(false);
    return quad;
}

osg::ref_ptr<osg::Texture2D> targetTexture(int width, int height, GLint internalFormat, GLenum type)
{
    osg::ref_ptr<osg::Texture2D> texture = new osg::Texture2D;
    texture->setTextureSize(width, height);
    texture->setInternalFormat(internalFormat);
    texture->setSourceFormat(GL_RGBA);
    texture->setSourceType(type);
    texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::NEAREST);
    texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::NEAREST);
    return texture;
}

}  // namespace

PostProcess::PostProcess(osg::Texture2D* hdrInput, int width, int height, bool upsample,
                         const ShaderLibrary& shaders)
{
    _ldr = targetTexture(width, height, GL_RGBA8, GL_UNSIGNED_BYTE);
    _hdr = targetTexture(width, height, 0x8814 /* GL_RGBA32F */, GL_FLOAT);

    _camera = new osg::Camera;
    _camera->setName("PostProcess");
    _camera->setRenderOrder(osg::Camera::POST_RENDER);
    _camera->setRenderTargetImplementation(osg::Camera::FRAME_BUFFER_OBJECT);
    _camera->attach(osg::Camera::COLOR_BUFFER0, _ldr.get());
    _camera->attach(osg::Camera::COLOR_BUFFER1, _hdr.get());
    _camera->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
    _camera->setViewport(0, 0, width, height);
    _camera->setViewMatrix(osg::Matrix::identity());
    _camera->setProjectionMatrix(osg::Matrix::identity());
    _camera->setClearMask(0);
    _camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
    _camera->addChild(fullScreenQuad().get());

    osg::StateSet* state = _camera->getOrCreateStateSet();
    state->setAttributeAndModes(
        shaders.program("post_tonemap", "fullscreen.vert.glsl", "post_tonemap.frag.glsl"));
    state->setTextureAttributeAndModes(0, hdrInput);
    state->addUniform(new osg::Uniform("u_hdr", 0));
    state->addUniform(new osg::Uniform("u_upsample", upsample));
    state->setAttributeAndModes(new osg::Depth(osg::Depth::ALWAYS, 0.0, 1.0, false));
    state->setMode(GL_BLEND, osg::StateAttribute::OFF | osg::StateAttribute::OVERRIDE);
    state->setMode(GL_CULL_FACE, osg::StateAttribute::OFF);
    state->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    setExposure(0.0);
    setToneMap(ToneMap::Aces);

    // The overlay's rectangle in GL pixels (origin bottom left; HistogramOverlay.h is top down).
    const PixelRect rect = histogramOverlayRect(width, height);
    state->addUniform(new osg::Uniform("u_overlayRect", rect.x, height - rect.y - rect.height,
                                       rect.width, rect.height));
    state->addUniform(new osg::Uniform(osg::Uniform::FLOAT, "u_overlayBars", kHistogramBins));
    state->addUniform(new osg::Uniform("u_overlayMarkers", osg::Vec2(0, 1)));
    setOverlay(false);
    setBandExposure(glm::dvec3(0.0));
    uploadNormalization();
}

void PostProcess::requireLinkedProgram(osg::State& state) const
{
    if (auto* program = dynamic_cast<const osg::Program*>(
            _camera->getStateSet()->getAttribute(osg::StateAttribute::PROGRAM)))
        ShaderLibrary::requireLinked(*program, state);
}

void PostProcess::setExposure(double exposureStops)
{
    _camera->getOrCreateStateSet()
        ->getOrCreateUniform("u_exposureScale", osg::Uniform::FLOAT)
        ->set(float(exposureScale(exposureStops)));
}

void PostProcess::setToneMap(ToneMap op)
{
    const int code = toneMapCode(op);
    _camera->getOrCreateStateSet()->getOrCreateUniform("u_toneMap", osg::Uniform::INT)->set(code);
}

void PostProcess::setBandExposure(const glm::dvec3& stops)
{
    const glm::dvec3 scale = bandExposureScale(stops);
    _camera->getOrCreateStateSet()
        ->getOrCreateUniform("u_bandScale", osg::Uniform::FLOAT_VEC3)
        ->set(osg::Vec3(scale.r, scale.g, scale.b));
}

void PostProcess::setNormalization(HistogramNormalization mode)
{
    _normalization = mode;
    uploadNormalization();
}

void PostProcess::setNormalizationRange(const NormalizationRange& range)
{
    _range = range;
    uploadNormalization();
}

void PostProcess::uploadNormalization()
{
    const int code = normalizationCode(_normalization);
    osg::StateSet* state = _camera->getOrCreateStateSet();
    state->getOrCreateUniform("u_normalization", osg::Uniform::INT)->set(code);
    const auto& m = _range.maps;
    const bool luminance = _normalization == HistogramNormalization::Luminance;
    const osg::Vec3 offset =
        luminance ? osg::Vec3(m[kChannelLuminance].offset, 0, 0)
                  : osg::Vec3(m[kChannelR].offset, m[kChannelV].offset, m[kChannelB].offset);
    const osg::Vec3 scale =
        luminance ? osg::Vec3(m[kChannelLuminance].scale, 1, 1)
                  : osg::Vec3(m[kChannelR].scale, m[kChannelV].scale, m[kChannelB].scale);
    state->getOrCreateUniform("u_normOffset", osg::Uniform::FLOAT_VEC3)->set(offset);
    state->getOrCreateUniform("u_normScale", osg::Uniform::FLOAT_VEC3)->set(scale);
}

void PostProcess::setOverlay(bool enabled)
{
    _camera->getOrCreateStateSet()
        ->getOrCreateUniform("u_overlay", osg::Uniform::BOOL)
        ->set(enabled);
}

void PostProcess::setOverlayHistogram(const ImageHistogram& histogram,
                                      const NormalizationRange& range)
{
    const OverlayGraph graph = histogramOverlayGraph(histogram, range);
    osg::StateSet* state = _camera->getOrCreateStateSet();
    osg::Uniform* bars = state->getUniform("u_overlayBars");
    for (int b = 0; b < kHistogramBins; ++b) bars->setElement(b, graph.bars[b]);
    state->getUniform("u_overlayMarkers")->set(osg::Vec2(graph.markerMin, graph.markerMax));
}

}  // namespace nebula
