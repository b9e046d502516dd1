#include "render/core/OffscreenRenderer.h"

#include <algorithm>
#include <cmath>
#include <osg/GL>
#include <osgViewer/GraphicsWindow>

#include "render/core/CameraProjection.h"
#include "render/core/GlEnums.h"
#include "render/core/HistogramCache.h"
#include "render/core/PostProcess.h"

namespace nebula {

namespace {

// Reads level 0 of a texture; GL rows start at the bottom, ours at the top.
template <class T>
std::vector<T> readTexture(osg::State& state, osg::Texture2D* texture, GLenum type, int width,
                           int height)
{
    std::vector<T> bottomUp(size_t(width) * height * 4);
    osg::Texture::TextureObject* object = texture->getTextureObject(state.getContextID());
    if (!object) return bottomUp;
    glBindTexture(GL_TEXTURE_2D, object->id());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, type, bottomUp.data());
    glBindTexture(GL_TEXTURE_2D, 0);
    // We bound a texture behind OSG's back: make it re-apply its own next frame.
    state.dirtyAllAttributes();

    std::vector<T> topDown(bottomUp.size());
    const size_t rowLength = size_t(width) * 4;
    for (int row = 0; row < height; ++row)
        std::copy_n(bottomUp.begin() + (height - 1 - row) * rowLength, rowLength,
                    topDown.begin() + row * rowLength);
    return topDown;
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(int width, int height, double resolutionScale,
                                     const ShaderLibrary& shaders)
    : _width(width), _height(height)
{
    const bool scaled = resolutionScale < 1.0;
    const int renderWidth = scaled ? std::max(1, int(std::lround(width * resolutionScale))) : width;
    const int renderHeight =
        scaled ? std::max(1, int(std::lround(height * resolutionScale))) : height;
    _viewer = new osgViewer::Viewer;
    _viewer->setThreadingModel(osgViewer::Viewer::SingleThreaded);
    _viewer->setUpViewerAsEmbeddedInWindow(0, 0, renderWidth, renderHeight);
    _viewer->setKeyEventSetsDone(0);
    _viewer->setReleaseContextAtEndOfFrameHint(false);

    _hdr = new osg::Texture2D;
    _hdr->setTextureSize(renderWidth, renderHeight);
    _hdr->setInternalFormat(GL_RGBA32F_ARB);
    _hdr->setSourceFormat(GL_RGBA);
    _hdr->setSourceType(GL_FLOAT);
    // Linear filtering is what up-samples a scaled render; at full size texels are fetched 1:1.
    const auto filter = scaled ? osg::Texture::LINEAR : osg::Texture::NEAREST;
    _hdr->setFilter(osg::Texture::MIN_FILTER, filter);
    _hdr->setFilter(osg::Texture::MAG_FILTER, filter);
    _hdr->setWrap(osg::Texture::WRAP_S, osg::Texture::CLAMP_TO_EDGE);
    _hdr->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);

    osg::Camera* camera = _viewer->getCamera();
    camera->setRenderTargetImplementation(osg::Camera::FRAME_BUFFER_OBJECT);
    camera->attach(osg::Camera::COLOR_BUFFER0, _hdr.get());
    camera->setViewport(0, 0, renderWidth, renderHeight);
    camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
    camera->setClearMask(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    // Volumes are small against the near/far range; never cull them by OSG's small-feature rule.
    camera->setCullingMode(camera->getCullingMode() & ~osg::CullSettings::SMALL_FEATURE_CULLING);
    _planarCulling = camera->getCullingMode();

    _post = std::make_unique<PostProcess>(_hdr.get(), width, height, scaled, shaders);
    _histogram = std::make_unique<HistogramCache>(_hdr.get(), shaders);
    PostProcess* post = _post.get();
    _histogram->setListener(
        [post](const ImageHistogram& measured, const NormalizationRange& inUse) {
            post->setNormalizationRange(inUse);
            post->setOverlayHistogram(measured, inUse);
        });
    _content = new osg::Group;
    _root = new osg::Group;
    _root->addChild(_content.get());
    _root->addChild(_histogram->camera());
    _root->addChild(_post->camera());
    _viewer->setSceneData(_root.get());
    setBackground(glm::dvec3(0.0));
}

OffscreenRenderer::~OffscreenRenderer() = default;

void OffscreenRenderer::setSceneContent(osg::Node* content)
{
    _content->removeChildren(0, _content->getNumChildren());
    if (content) _content->addChild(content);
}

void OffscreenRenderer::setCamera(const CameraPose& pose, double fovYDegrees, double orthoHeightPc,
                                  double ndcShiftX)
{
    _overlayView.pose = pose;
    _overlayView.fovYDegrees = fovYDegrees;
    _overlayView.orthoHeightPc = orthoHeightPc;
    _overlayView.ndcShiftX = ndcShiftX;
    osg::Camera* camera = _viewer->getCamera();
    auto vec = [](const glm::dvec3& v) { return osg::Vec3d(v.x, v.y, v.z); };
    camera->setViewMatrixAsLookAt(vec(pose.eye), vec(pose.lookAt), vec(pose.up));
    const double aspect = double(_width) / _height;
    if (orthoHeightPc > 0.0) {
        const double h = 0.5 * orthoHeightPc, w = h * aspect;
        // From the camera forward only, as the perspective view: what lies behind it is not seen.
        camera->setProjectionMatrixAsOrtho(-w, w, -h, h, 0.0, kFarPc);
    } else {
        camera->setProjectionMatrixAsPerspective(fovYDegrees, aspect, kNearPc, kFarPc);
    }
    // OSG's row vectors: clip * T adds ndcShiftX * w to x, i.e. ndcShiftX to x after the divide.
    if (ndcShiftX != 0.0)
        camera->setProjectionMatrix(camera->getProjectionMatrix() *
                                    osg::Matrixd::translate(ndcShiftX, 0.0, 0.0));
}

void OffscreenRenderer::setProjection(const ImmersiveProjection& projection)
{
    _projection = projection;
    _overlayView.projection = projection;
    osg::Camera* camera = _viewer->getCamera();
    setCameraProjection(*camera, projection);
    // Every direction can be in view: no frustum (the matrix's) may cull what is behind it.
    camera->setCullingMode(
        projection.kind == ProjectionKind::Planar ? _planarCulling : osg::CullSettings::NO_CULLING);
}

void OffscreenRenderer::setBackground(const glm::dvec3& radiance)
{
    // Alpha 0: nothing drawn yet, so alpha ends as the coverage of what the frame draws.
    _viewer->getCamera()->setClearColor(osg::Vec4(radiance.x, radiance.y, radiance.z, 0.0));
}

void OffscreenRenderer::setToneMapping(double exposureStops, ToneMap op)
{
    _post->setExposure(exposureStops);
    _post->setToneMap(op);
}

void OffscreenRenderer::setPostGrading(const PostGrading& grading)
{
    _post->setBandExposure(grading.bandExposureStops);
    _post->setNormalization(grading.normalization);
    _post->setOverlay(grading.overlay);
    _histogram->setBandScale(bandExposureScale(grading.bandExposureStops));
    _histogram->setSettings(grading.histogram);
    _histogram->setActive(grading.normalization != HistogramNormalization::Off || grading.overlay);
}

void OffscreenRenderer::setSkyOverlay(SkyOverlayContent content)
{
    if (_overlay) _root->removeChild(_overlay->camera());
    _overlay.reset();
    if (content.empty()) return;
    _overlay =
        std::make_unique<SkyOverlay>(std::move(content), _post->ldrOutput(), _width, _height);
    _root->addChild(_overlay->camera());
}

void OffscreenRenderer::renderFrame()
{
    if (_overlay) _overlay->update(_overlayView);
    _histogram->beforeFrame();
    _viewer->frame();
    glFinish();
}

void OffscreenRenderer::requireLinkedPrograms() const
{
    osg::State& state = *_viewer->getCamera()->getGraphicsContext()->getState();
    _post->requireLinkedProgram(state);
    _histogram->requireLinkedProgram(state);
}

HdrImage OffscreenRenderer::readHdr() const
{
    osg::State& state = *_viewer->getCamera()->getGraphicsContext()->getState();
    HdrImage image;
    image.width = _width;
    image.height = _height;
    image.rgba = readTexture<float>(state, _post->hdrOutput(), GL_FLOAT, _width, _height);
    return image;
}

LdrImage OffscreenRenderer::readLdr() const
{
    osg::State& state = *_viewer->getCamera()->getGraphicsContext()->getState();
    LdrImage image;
    image.width = _width;
    image.height = _height;
    image.rgba = readTexture<uint8_t>(state, _post->ldrOutput(), GL_UNSIGNED_BYTE, _width, _height);
    return image;
}

void OffscreenRenderer::setResolutionScale(double resolutionScale)
{
    // As the constructor sizes it.
    const bool scaled = resolutionScale < 1.0;
    const int renderWidth =
        scaled ? std::max(1, int(std::lround(_width * resolutionScale))) : _width;
    const int renderHeight =
        scaled ? std::max(1, int(std::lround(_height * resolutionScale))) : _height;
    if (renderWidth == _hdr->getTextureWidth() && renderHeight == _hdr->getTextureHeight()) return;
    _hdr->setTextureSize(renderWidth, renderHeight);
    const auto filter = scaled ? osg::Texture::LINEAR : osg::Texture::NEAREST;
    _hdr->setFilter(osg::Texture::MIN_FILTER, filter);
    _hdr->setFilter(osg::Texture::MAG_FILTER, filter);
    _hdr->dirtyTextureObject();
    osg::Camera* camera = _viewer->getCamera();
    camera->setViewport(0, 0, renderWidth, renderHeight);
    camera->dirtyAttachmentMap();  // a new FBO around the re-made texture
    if (osg::Uniform* upsample = _post->camera()->getOrCreateStateSet()->getUniform("u_upsample"))
        upsample->set(scaled);
}

int OffscreenRenderer::renderWidth() const { return _hdr->getTextureWidth(); }
int OffscreenRenderer::renderHeight() const { return _hdr->getTextureHeight(); }

}  // namespace nebula
