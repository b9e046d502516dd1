#include "render/sky/SkyOverlay.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <osg/BlendFunc>
#include <osg/Depth>
#include <osg/LineWidth>

#include "physics/photometry_stars.h"

#define STB_EASY_FONT_IMPLEMENTATION
#include <stb/stb_easy_font.h>

namespace nebula {
namespace {

// Pieces per segment: a constellation line spans up to ~40 deg; in 1/32 of that a fisheye's
// curve departs from its chord by < 0.1 px at 1024 px.
constexpr int kPiecesPerSegment = 32;
// Colours (straight alpha, blended over the tone-mapped image): muted, as planetaria draw them.
const osg::Vec4 kLineColour(0.30f, 0.45f, 0.75f, 0.6f);
const osg::Vec4 kConstellationColour(0.45f, 0.60f, 0.90f, 0.8f);
const osg::Vec4 kStarColour(0.85f, 0.85f, 0.70f, 0.8f);
const osg::Vec4 kNebulaColour(0.90f, 0.60f, 0.60f, 0.8f);
// A bitmap letter of stb_easy_font is ~7 px tall; scaled to stay readable on big frames.
double textScale(int height) { return std::max(1.0, std::round(height / 540.0)); }

osg::ref_ptr<osg::Geometry> dynamicGeometry(GLenum mode)
{
    osg::ref_ptr<osg::Geometry> g = new osg::Geometry;
    g->setUseDisplayList(false);
    g->setUseVertexBufferObjects(true);
    g->setDataVariance(osg::Object::DYNAMIC);
    g->setCullingActive(false);
    g->setVertexArray(new osg::Vec3Array);
    g->setColorArray(new osg::Vec4Array, osg::Array::BIND_PER_VERTEX);
    g->addPrimitiveSet(new osg::DrawArrays(mode, 0, 0));
    return g;
}

void setVertices(osg::Geometry& g, osg::Vec3Array* v, osg::Vec4Array* c)
{
    g.setVertexArray(v);
    g.setColorArray(c, osg::Array::BIND_PER_VERTEX);
    static_cast<osg::DrawArrays*>(g.getPrimitiveSet(0))->setCount(GLsizei(v->size()));
    g.dirtyBound();
}

}  // namespace

OverlayProjector::OverlayProjector(const OverlayView& view, int width, int height)
    : _view(view),
      _width(width),
      _height(height),
      _eyeFromWorld(glm::lookAt(view.pose.eye, view.pose.lookAt, view.pose.up))
{
    const double aspect = double(width) / height;
    if (view.orthoHeightPc > 0.0) {
        _ndcPerUnit =
            glm::dvec2(1.0 / (0.5 * view.orthoHeightPc * aspect), 1.0 / (0.5 * view.orthoHeightPc));
    } else {
        const double f = 1.0 / std::tan(0.5 * view.fovYDegrees * M_PI / 180.0);
        _ndcPerUnit = glm::dvec2(f / aspect, f);
    }
}

std::optional<glm::dvec2> OverlayProjector::operator()(const glm::dvec3& p) const
{
    const glm::dvec3 e(_eyeFromWorld * glm::dvec4(p, 1.0));
    if (_view.projection.kind != ProjectionKind::Planar)
        return pixelOfEyePoint(_view.projection, e, _width, _height);
    if (e.z >= 0.0) return std::nullopt;  // behind the camera (what it looks away from)
    const glm::dvec2 along =
        _view.orthoHeightPc > 0.0 ? glm::dvec2(e.x, e.y) : glm::dvec2(e.x, e.y) / -e.z;
    glm::dvec2 ndc = along * _ndcPerUnit;
    ndc.x += _view.ndcShiftX;
    return glm::dvec2((ndc.x * 0.5 + 0.5) * _width, (0.5 - ndc.y * 0.5) * _height);
}

SkyOverlay::SkyOverlay(SkyOverlayContent content, osg::Texture2D* ldrTarget, int width, int height)
    : _content(std::move(content)), _width(width), _height(height)
{
    _camera = new osg::Camera;
    _camera->setName("SkyOverlay");
    // After the post pass (render order 0 of POST_RENDER): on the tone-mapped image.
    _camera->setRenderOrder(osg::Camera::POST_RENDER, 1);
    _camera->setRenderTargetImplementation(osg::Camera::FRAME_BUFFER_OBJECT);
    _camera->attach(osg::Camera::COLOR_BUFFER0, ldrTarget);
    _camera->setReferenceFrame(osg::Transform::ABSOLUTE_RF);
    _camera->setViewport(0, 0, width, height);
    _camera->setViewMatrix(osg::Matrix::identity());
    // Pixel coordinates, y down as images are read back.
    _camera->setProjectionMatrixAsOrtho2D(0.0, width, height, 0.0);
    _camera->setClearMask(0);
    _camera->setComputeNearFarMode(osg::CullSettings::DO_NOT_COMPUTE_NEAR_FAR);
    osg::StateSet* state = _camera->getOrCreateStateSet();
    state->setAttributeAndModes(new osg::BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA));
    state->setMode(GL_BLEND, osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE);
    state->setAttributeAndModes(new osg::Depth(osg::Depth::ALWAYS, 0.0, 1.0, false));
    state->setMode(GL_DEPTH_TEST, osg::StateAttribute::OFF);
    state->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    state->setMode(GL_CULL_FACE, osg::StateAttribute::OFF);
    state->setAttributeAndModes(new osg::LineWidth(float(textScale(height))));
    _lines = dynamicGeometry(GL_LINES);
    _text = dynamicGeometry(GL_QUADS);
    _camera->addChild(_lines.get());
    _camera->addChild(_text.get());
}

void SkyOverlay::update(const OverlayView& view)
{
    const float fade = float(std::clamp(view.opacity, 0.0, 1.0));
    auto faded = [fade](osg::Vec4 c) {
        c.a() *= fade;
        return c;
    };
    osg::ref_ptr<osg::Vec3Array> lines = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec4Array> lineColours = new osg::Vec4Array;
    _lineVertices.clear();
    const OverlayProjector pixelOf(view, _width, _height);
    const double seam = 0.5 * _width;  // an equirectangular piece this long wraps around
    for (const OverlaySegment& s : _content.segments) {
        std::optional<glm::dvec2> previous = pixelOf(s.a);
        for (int k = 1; k <= kPiecesPerSegment; ++k) {
            const glm::dvec3 p = s.a + (s.b - s.a) * (double(k) / kPiecesPerSegment);
            const std::optional<glm::dvec2> next = pixelOf(p);
            if (previous && next && glm::length(*next - *previous) < seam) {
                for (const glm::dvec2& q : {*previous, *next}) {
                    lines->push_back(osg::Vec3(float(q.x), float(q.y), 0.0f));
                    lineColours->push_back(faded(kLineColour));
                    _lineVertices.push_back(q);
                }
            }
            previous = next;
        }
    }
    setVertices(*_lines, lines.get(), lineColours.get());

    osg::ref_ptr<osg::Vec3Array> quads = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec4Array> quadColours = new osg::Vec4Array;
    const double scale = textScale(_height);
    static thread_local std::vector<char> buffer(64 * 1024);
    for (const OverlayLabel& label : _content.labels) {
        if (label.kind == OverlayLabelKind::Star) {
            const double m =
                apparentMagnitudeAt(label.absMag, glm::length(label.positionPc - view.pose.eye));
            if (!(m <= _content.starNamesMagLimit)) continue;
        }
        const std::optional<glm::dvec2> at = pixelOf(label.positionPc);
        if (!at) continue;
        std::string text = label.text.substr(0, 200);
        const int count = stb_easy_font_print(0.0f, 0.0f, text.data(), nullptr, buffer.data(),
                                              int(buffer.size()));
        // Beside a star (its sprite is up to 12 px across), centred on a figure or a nebula.
        const double textWidth = stb_easy_font_width(text.data()) * scale;
        glm::dvec2 origin = label.kind == OverlayLabelKind::Star
                                ? *at + glm::dvec2(6.0 * scale, 2.0 * scale)
                                : *at - glm::dvec2(0.5 * textWidth, 3.5 * scale);
        if (label.kind == OverlayLabelKind::Nebula) {
            // Below the nebula's bright part (a quarter of its cube), not over it.
            const glm::dvec3 below = label.positionPc - label.radiusPc * view.pose.trueUp();
            if (const std::optional<glm::dvec2> edge = pixelOf(below))
                origin.y += std::max(0.0, edge->y - at->y) + 6.0 * scale;
        }
        const osg::Vec4 colour = label.kind == OverlayLabelKind::Star     ? kStarColour
                                 : label.kind == OverlayLabelKind::Nebula ? kNebulaColour
                                                                          : kConstellationColour;
        const float* v = reinterpret_cast<const float*>(buffer.data());
        for (int q = 0; q < count * 4; ++q) {
            // stb_easy_font's vertices: x, y, z and a packed colour, 16 bytes each.
            const float* vertex = v + 4 * q;
            quads->push_back(osg::Vec3(float(origin.x + scale * vertex[0]),
                                       float(origin.y + scale * vertex[1]), 0.0f));
            quadColours->push_back(faded(colour));
        }
    }
    setVertices(*_text, quads.get(), quadColours.get());
}

}  // namespace nebula
