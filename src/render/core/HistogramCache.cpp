#include "render/core/HistogramCache.h"

#include <algorithm>
#include <chrono>
#include <exception>
#include <osg/Depth>
#include <osg/Geometry>
#include <osg/Notify>
#include <vector>

#include "render/core/GlEnums.h"
#include "render/core/ShaderLibrary.h"

namespace nebula {

namespace {

// Covers the viewport under identity matrices (fullscreen.vert.glsl).
osg::ref_ptr<osg::Geometry> viewportQuad()
{
    osg::ref_ptr<osg::Geometry> quad = new osg::Geometry;
    osg::ref_ptr<osg::Vec3Array> corners = new osg::Vec3Array;
    for (const auto& c :
         {osg::Vec3(-1, -1, 0), osg::Vec3(1, -1, 0), osg::Vec3(1, 1, 0), osg::Vec3(-1, 1, 0)})
        corners->push_back(c);
    quad->setVertexArray(corners.get());
    quad->addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLE_FAN, 0, 4));
    quad->setUseDisplayList(false);
    quad->setUseVertexBufferObjects(true);
    quad->setCullingActive(false);
    return quad;
}

}  // namespace

// The camera may outlive the cache (something else can hold the scene root): the cache clears
// the pointer when it goes.
class HistogramCache::ReadbackCallback : public osg::Camera::DrawCallback {
public:
    explicit ReadbackCallback(HistogramCache* cache) : _cache(cache) {}
    void operator()(osg::RenderInfo& renderInfo) const override
    {
        if (!_cache) return;
        // Exceptions never cross an OSG traversal: a failed measurement keeps the old range.
        try {
            _cache->measure(*renderInfo.getState());
        } catch (const std::exception& e) {
            OSG_WARN << "[HistogramCache] measurement failed: " << e.what() << std::endl;
        }
    }
    HistogramCache* _cache;
};

HistogramCache::HistogramCache(osg::Texture2D* hdr, const ShaderLibrary& shaders)
{
    const int width = std::max(1, hdr->getTextureWidth());
    const int height = std::max(1, hdr->getTextureHeight());
    _stride = (std::max(width, height) + kMaxSamplesPerEdge - 1) / kMaxSamplesPerEdge;
    _sampleWidth = (width + _stride - 1) / _stride;
    _sampleHeight = (height + _stride - 1) / _stride;

    _samples = new osg::Texture2D;
    _samples->setTextureSize(_sampleWidth, _sampleHeight);
    _samples->setInternalFormat(GL_RGBA32F_ARB);
    _samples->setSourceFormat(GL_RGBA);
    _samples->setSourceType(GL_FLOAT);
    _samples->setFilter(osg::Texture::MIN_FILTER, osg::Texture::NEAREST);
    _samples->setFilter(osg::Texture::MAG_FILTER, osg::Texture::NEAREST);

    _camera = new osg::Camera;
    _camera->setName("HistogramCache");
    // Before the post pass (order 0), so a frame's measurement already normalises that frame.
    _camera->setRenderOrder(osg::Camera::POST_RENDER, -1);
    _camera->setRenderTargetImplementation(osg::Camera::FRAME_BUFFER_OBJECT);
    _camera->attach(osg::Camera::COLOR_BUFFER0, _samples.get());
    _camera->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
    _camera->setViewport(0, 0, _sampleWidth, _sampleHeight);
    _camera->setViewMatrix(osg::Matrix::identity());
    _camera->setProjectionMatrix(osg::Matrix::identity());
    _camera->setClearMask(0);  // every texel is written
    _camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
    _camera->addChild(viewportQuad().get());
    _camera->setNodeMask(0u);
    _callback = new ReadbackCallback(this);
    _camera->setPostDrawCallback(_callback.get());

    osg::StateSet* state = _camera->getOrCreateStateSet();
    state->setAttributeAndModes(
        shaders.program("histogram_sample", "fullscreen.vert.glsl", "histogram_sample.frag.glsl"));
    state->setTextureAttributeAndModes(0, hdr);
    state->addUniform(new osg::Uniform("u_hdr", 0));
    state->addUniform(new osg::Uniform("u_stride", _stride));
    state->addUniform(new osg::Uniform("u_bandScale", osg::Vec3(1, 1, 1)));
    state->setAttributeAndModes(new osg::Depth(osg::Depth::ALWAYS, 0.0, 1.0, false));
    state->setMode(GL_BLEND, osg::StateAttribute::OFF | osg::StateAttribute::OVERRIDE);
    state->setMode(GL_CULL_FACE, osg::StateAttribute::OFF);
    state->setMode(GL_LIGHTING, osg::StateAttribute::OFF);

    _range = NormalizationRange{};  // identity until the first measurement
}

HistogramCache::~HistogramCache() { _callback->_cache = nullptr; }

void HistogramCache::setSettings(const HistogramSettings& settings)
{
    if (settings.lowPercentile != _settings.lowPercentile ||
        settings.highPercentile != _settings.highPercentile)
        _updateRequested = true;
    _settings = settings;
}

void HistogramCache::setBandScale(const glm::dvec3& scale)
{
    _camera->getStateSet()->getUniform("u_bandScale")->set(osg::Vec3(scale.r, scale.g, scale.b));
}

void HistogramCache::beforeFrame()
{
    const bool due =
        (_active || _measureEveryFrame) && (!_hasRange || _updateRequested || _measureEveryFrame);
    _camera->setNodeMask(due ? ~0u : 0u);
}

void HistogramCache::measure(osg::State& state)
{
    const auto start = std::chrono::steady_clock::now();
    if (!_samples->getTextureObject(state.getContextID())) return;  // never drawn
    std::vector<float> rgba(size_t(_sampleWidth) * _sampleHeight * 4);
    // Bound through osg::State, so OSG knows unit 0 changed and re-binds the post pass's input.
    state.applyTextureAttribute(0, _samples.get());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, rgba.data());
    ++_readbacks;

    _histogram = measureHistogram(rgba.data(), rgba.size() / 4, _settings);
    if (!_hasRange || _updateRequested) {
        _range = normalizationRange(_histogram);
        _hasRange = true;
        _updateRequested = false;
    }
    _lastMeasurementMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    // Masked off again at once: a frame drawn without beforeFrame() must not measure twice.
    if (!_measureEveryFrame) _camera->setNodeMask(0u);
    if (_listener) _listener(_histogram, _range);
}

void HistogramCache::requireLinkedProgram(osg::State& state) const
{
    if (_readbacks == 0) return;
    if (auto* program = dynamic_cast<const osg::Program*>(
            _camera->getStateSet()->getAttribute(osg::StateAttribute::PROGRAM)))
        ShaderLibrary::requireLinked(*program, state);
}

}  // namespace nebula
