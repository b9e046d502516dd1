#pragma once
// A star octree (data/StarOctreeFile.h) drawn as the flat catalogue is (StarField's sprites, the
// same shader, bloom and brightness, dimmed by the same nebulae), streamed under a memory budget
// (render/stream/StarOctreeStreamer.h). A scene's [stars] catalog names the .octree file.
//
// From its cull traversal (the camera is known there), every frame: the nodes that may hold a
// star of apparent V <= mag_limit seen from the camera (selectStarOctreeNodes, brightest first)
// are asked of the streamer; nodes it has loaded become children, one StarField each about its
// node's centre (so positions stay camera-relative in double: StarField.h on precision), at most
// kMaxStarsBuiltPerFrame stars a frame so a burst of loads does not hitch one frame; nodes it
// evicted are dropped. Each field cuts its stars at the limit from the camera in the shader, so
// the stars drawn are exactly those bright enough (when their nodes are in): a node is loaded
// whole when its brightest star may be visible. With waitForData (offline rendering) every
// admitted node is in before the frame is drawn.
//
// Unlike the flat catalogue, mag_limit here is seen from the camera, not from the Sun: flying
// away from the Sun, nearby faint stars appear and distant ones fade, as they would. At the Sun
// the two agree.

#include <map>
#include <memory>
#include <osg/Group>
#include <osg/MatrixTransform>
#include <string>

#include "data/StarOctreeFile.h"
#include "physics/star_sprite.h"
#include "render/sky/StarField.h"
#include "render/stream/StarOctreeStreamer.h"

namespace nebula {

class ShaderLibrary;

struct StarOctreeFieldSettings {
    double magLimit = 7.0;        // apparent V from the camera, at a field of magLimitFovDeg
    double magLimitFovDeg = 0.0;  // 0: the limit does not depend on the field of view
    double brightness = 0.0;
    bool bloom = false;
    uint64_t budgetBytes = uint64_t(512) << 20;
    bool background = true;           // false: every load on the cull thread (tests)
    StarOctreeSpriteOptions sprites;  // the epoch; the records drawn elsewhere
};

// What a frame shows, for the view cone (StarOctreeViewCone) its nodes are culled to.
struct StarOctreeFrameView {
    std::string projection = "perspective";  // as [camera] projection
    glm::dvec3 forward{0.0, 0.0, -1.0};      // world, unit
    double fovYDeg = 50.0;                   // perspective: vertical field
    double aspect = 1.0;                     // width / height
    double ndcShiftX = 0.0;                  // a stereo eye's off-axis shift
    double fisheyeFovDeg = 180.0;            // fisheye: the angle across the dome's circle
    double tiltDeg = 0.0;                    // fisheye: the dome's tilt (the cone widens by it)
    int heightPx = 1;                        // the image's height (a dome: its circle's diameter)
    double spriteRadiusPx = 48.0;            // the largest sprite (physics/star_sprite.h)
};
// The cone about `forward` holding every direction the frame shows: a perspective view's half
// diagonal (its off-axis shift included), a fisheye's half field and tilt; widened by the
// largest sprite (spriteRadiusPx at the frame's widest pixel, so a star just outside the frame
// whose sprite reaches in is kept) and 2 degrees, so that a turning camera finds the nodes just
// outside already streamed. The whole sky for a 360 and an orthographic view.
StarOctreeViewCone starOctreeViewCone(const StarOctreeFrameView& view);

class StarOctreeField : public osg::Group {
public:
    static constexpr uint64_t kMaxStarsBuiltPerFrame = 1u << 19;

    StarOctreeField(std::shared_ptr<const StarOctreeFile> file,
                    const StarOctreeFieldSettings& settings, const ShaderLibrary& shaders);

    // Every node draws with `shared`'s nebulae and view opacity (StarField::useNebulaeOf): a
    // field of no stars in BuiltScene::starFields, which everything that updates star fields
    // updates (a time step streamed in, a full resolution made resident, new light).
    void shareNebulaeOf(osg::ref_ptr<const StarField> shared) { _shared = std::move(shared); }
    void setWaitForData(bool wait) { _wait = wait; }
    // The field of view of the frames drawn next (vertical, degrees; a dome's or a 360 view's
    // whole field), which moves the limit (starMagLimitAtField).
    void setFieldOfView(double degrees) { _fovDeg = degrees; }
    // The cone the next frames' nodes are culled to (the default: the whole sky).
    void setViewCone(const StarOctreeViewCone& cone) { _cone = cone; }
    double magLimit() const
    {
        return starMagLimitAtField(_settings.magLimit, _settings.magLimitFovDeg, _fovDeg);
    }

    // What the cull callback does, with the camera in world coordinates (pc): select, stream,
    // swap children. Public for tests and benchmarks.
    void update(const glm::dvec3& eyeWorld);

    StarOctreeStreamStats stats() const { return _streamer->stats(); }
    uint64_t residentNodes() const { return _children.size(); }
    uint64_t drawnNodes() const { return _drawn; }  // resident and wanted this frame
    // The first node that failed to load (file, node, star, field); "" when none has.
    const std::string& firstError() const { return _firstError; }
    const StarOctreeFile& file() const { return *_file; }

private:
    std::shared_ptr<const StarOctreeFile> _file;
    StarOctreeFieldSettings _settings;
    osg::ref_ptr<osg::Program> _program;
    std::unique_ptr<StarOctreeStreamer> _streamer;
    std::map<uint32_t, osg::ref_ptr<osg::MatrixTransform>> _children;  // by octree node
    bool _wait = false;
    osg::ref_ptr<const StarField> _shared;
    uint64_t _drawn = 0;
    std::string _firstError;
    unsigned _lastFrame = ~0u;
    double _fovDeg = 0.0;  // 0: not told (the limit as given)
    StarOctreeViewCone _cone;
    friend struct StarOctreeCull;
};

}  // namespace nebula
