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

#include "data/StarOctreeFile.h"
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

// The limit at a field of view: magLimit + 5 log10(referenceFov / fov) (Stellarium's law; a star
// at the limit keeps its on-screen brightness, the sprite's radiance being its flux over a pixel's
// solid angle, which goes as fov^2). referenceFov or fov <= 0: magLimit.
double starOctreeMagLimit(double magLimit, double referenceFovDeg, double fovDeg);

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
    // whole field), which moves the limit (starOctreeMagLimit).
    void setFieldOfView(double degrees) { _fovDeg = degrees; }
    double magLimit() const
    {
        return starOctreeMagLimit(_settings.magLimit, _settings.magLimitFovDeg, _fovDeg);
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
    friend struct StarOctreeCull;
};

}  // namespace nebula
