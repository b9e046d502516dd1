#pragma once
// Renders a scene graph into offscreen HDR and LDR textures with an osgViewer embedded in an
// already-current GL context (EGL surfaceless: there is no default framebuffer), and reads the
// frame back. One instance per context, used from the context's thread.

#include <glm/vec3.hpp>
#include <memory>
#include <osg/Texture2D>
#include <osgViewer/Viewer>

#include "physics/tone_mapping.h"
#include "render/core/FrameImages.h"
#include "render/core/PostGrading.h"
#include "render/sky/SkyOverlay.h"
#include "scene/CameraPath.h"
#include "scene/Projection.h"

namespace nebula {

class HistogramCache;
class PostProcess;
class ShaderLibrary;
class SkyOverlay;

class OffscreenRenderer {
public:
    // resolutionScale in (0, 1]: the scene is drawn at that fraction of width and height and
    // up-sampled bilinearly by the post-process (a quality setting, like the step count).
    OffscreenRenderer(int width, int height, double resolutionScale, const ShaderLibrary& shaders);
    ~OffscreenRenderer();

    void setSceneContent(osg::Node* content);
    // orthoHeightPc > 0: an orthographic view that tall (parallel rays), fovYDegrees unused.
    // ndcShiftX moves the image horizontally by that much NDC (an off-axis frustum: a stereo
    // eye's, scene/Stereo.h); what is drawn and culled follows the shifted matrix.
    void setCamera(const CameraPose& pose, double fovYDegrees, double orthoHeightPc = 0.0,
                   double ndcShiftX = 0.0);
    // Fisheye dome master or equirectangular panorama (scene/Projection.h) instead of the planar
    // view setCamera's matrix gives; Planar (the default) goes back to it. Under a non-planar
    // one the casters, the Milky Way and the stars take rays and positions from the projection
    // (render/core/CameraProjection.h) and nothing is culled by the view frustum.
    void setProjection(const ImmersiveProjection& projection);
    const ImmersiveProjection& projection() const { return _projection; }
    void setBackground(const glm::dvec3& radiance);
    void setToneMapping(double exposureStops, ToneMap op);
    // Band exposure, histogram normalisation and overlay (thesis 3.4.3).
    void setPostGrading(const PostGrading& grading);
    // The on-demand histogram measurement: requestHistogramUpdate(), the data, readback counts.
    HistogramCache& histogramCache() { return *_histogram; }

    // Constellations and names drawn over the display image (render/sky/SkyOverlay.h); an
    // empty content removes them. Projected with each frame's camera and projection.
    void setSkyOverlay(SkyOverlayContent content);
    const SkyOverlay* skyOverlay() const { return _overlay.get(); }
    // 0 hides it, 1 draws it as made (a flight's keyed fade).
    void setSkyOverlayOpacity(double opacity) { _overlayView.opacity = opacity; }

    // Renders one frame and waits for the GPU (glFinish) so timings are honest.
    void renderFrame();
    // Throws if the renderer's own (post-process) program failed; after the first frame.
    void requireLinkedPrograms() const;
    HdrImage readHdr() const;  // full size, linear (up-sampled when resolutionScale < 1)
    LdrImage readLdr() const;

    int width() const { return _width; }
    int height() const { return _height; }
    // The size the scene is drawn at (width, height times resolution_scale).
    int renderWidth() const;
    int renderHeight() const;
    // Changes resolutionScale between frames (the viewer's dynamic resolution): the scene's
    // render target is re-made at the new size and up-sampled by the post pass. The histogram
    // keeps sampling the size it was made for, so leave it at 1 where histograms are used.
    void setResolutionScale(double resolutionScale);
    osgViewer::Viewer* viewer() const { return _viewer.get(); }

    // Near and far planes (pc). No depth test is used between volumes, so a wide range costs
    // nothing; it only has to contain every back face we draw.
    static constexpr double kNearPc = 1e-4;
    static constexpr double kFarPc = 1e7;

private:
    int _width;
    int _height;
    osg::ref_ptr<osgViewer::Viewer> _viewer;
    osg::ref_ptr<osg::Texture2D> _hdr;  // at the scaled render size
    std::unique_ptr<PostProcess> _post;
    std::unique_ptr<HistogramCache> _histogram;  // after _post: its listener uses _post
    std::unique_ptr<SkyOverlay> _overlay;
    OverlayView _overlayView;  // the camera of the coming frame
    osg::ref_ptr<osg::Group> _root;
    osg::ref_ptr<osg::Group> _content;
    ImmersiveProjection _projection;
    osg::CullSettings::CullingMode _planarCulling = 0;
};

}  // namespace nebula
