#pragma once
// The [overlay] (scene/SkyOverlayContent.h) drawn into the display (LDR) image after tone mapping:
// a camera of its own that renders after the post pass into the same 8-bit texture, so the HDR
// (EXR) radiance never sees a line or a letter. Lines and labels are projected on the CPU in
// double each frame, with the frame's camera and projection (planar, orthographic, fisheye,
// equirectangular), so a figure's end lands on its star's sprite; segments are cut into pieces
// short enough to follow curved projections, and pieces behind the camera or across an
// equirectangular seam are dropped. Text is stb_easy_font's built-in bitmap font (no font file).

#include <glm/mat4x4.hpp>
#include <optional>
#include <osg/Camera>
#include <osg/Geometry>
#include <osg/Texture2D>
#include <vector>

#include "scene/CameraPath.h"
#include "scene/Projection.h"
#include "scene/SkyOverlayContent.h"

namespace nebula {

// The view an overlay frame is projected with (what OffscreenRenderer::setCamera was given).
struct OverlayView {
    CameraPose pose;
    double fovYDegrees = 50.0;
    double orthoHeightPc = 0.0;
    double ndcShiftX = 0.0;
    ImmersiveProjection projection;
    double opacity = 1.0;  // scales every colour's alpha (a flight's keyed fade)
};

// Image positions (x right, y down, pixels) of world points under one view: the view matrix and
// the perspective's scale made once per frame, not once per point.
class OverlayProjector {
public:
    OverlayProjector(const OverlayView& view, int width, int height);
    // Nothing when p is behind the camera or outside the projection.
    std::optional<glm::dvec2> operator()(const glm::dvec3& p) const;

private:
    const OverlayView& _view;
    int _width, _height;
    glm::dmat4 _eyeFromWorld;
    glm::dvec2 _ndcPerUnit;  // planar: NDC per eye-space unit (perspective: per unit of x/-z)
};

inline std::optional<glm::dvec2> overlayPixelOf(const OverlayView& view, int width, int height,
                                                const glm::dvec3& p)
{
    return OverlayProjector(view, width, height)(p);
}

class SkyOverlay {
public:
    SkyOverlay(SkyOverlayContent content, osg::Texture2D* ldrTarget, int width, int height);

    osg::Camera* camera() const { return _camera.get(); }
    // Re-projects everything for this view (before the frame is drawn).
    void update(const OverlayView& view);
    // The image positions of the segments' pieces drawn last frame (tests).
    const std::vector<glm::dvec2>& lineVertices() const { return _lineVertices; }

private:
    SkyOverlayContent _content;
    int _width, _height;
    osg::ref_ptr<osg::Camera> _camera;
    osg::ref_ptr<osg::Geometry> _lines;
    osg::ref_ptr<osg::Geometry> _text;
    std::vector<glm::dvec2> _lineVertices;
};

}  // namespace nebula
