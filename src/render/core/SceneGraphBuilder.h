#pragma once
// Scene (validated plain structs) -> OSG scene graph. Generates each nebula's volume (sharing
// volumes between nebulae with identical generator parameters) and keeps the CPU copies so
// callers (tests, the CPU reference, `nebula info`) can use exactly what was uploaded. Adds the
// star fields last, attenuated by every nebula.

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <osg/Group>
#include <osg/MatrixTransform>
#include <stdexcept>
#include <string>
#include <vector>

#include "data/NebulaVolume.h"
#include "physics/scattering_table.h"
#include "physics/star_transmittance.h"
#include "render/sky/MilkyWayBackground.h"
#include "render/sky/StarField.h"
#include "render/sky/StarOctreeField.h"
#include "render/volume/NebulaDrawable.h"
#include "scene/Scene.h"

namespace nebula {

class MultipleScattering;
class ReflectionNebulaDrawable;
class ShaderLibrary;

// The Monte-Carlo scattering table of each band (R, V, B).
using BandTables = std::array<std::shared_ptr<const ScatteringTable>, 3>;

struct NebulaNode {
    osg::ref_ptr<osg::MatrixTransform> transform;  // texture space -> world (pc)
    osg::ref_ptr<NebulaDrawable> drawable;  // a ReflectionNebulaDrawable for reflection_emission
    std::shared_ptr<const NebulaVolume> volume;
    // reflection_emission only: per star, the transmittance at the finest level, and the
    // Monte-Carlo table per band (R, V, B) the band table was made from.
    std::vector<StarTransmittanceField> transmittance;
    BandTables tables;
    // A nebula file of several time steps (ScenePlayback streams them): its path and the time
    // of each step; the drawable is then compiled to blend two steps and volume holds step 0.
    // Empty for generated and single-step nebulae.
    std::string dataPath;
    std::vector<double> stepTimesMyr;
    bool evolves() const { return stepTimesMyr.size() > 1; }
    // With [lod], for a nebula that does not evolve: the textures of its impostor level
    // (LodSettings::impostorLevel), shared by the impostor and by the full drawable, which draws
    // them until its full resolution is resident (FullResolutionResidency sweeps and uploads it
    // in the background); transmittance then stays empty. Null volume otherwise: the drawable
    // holds the finest level from the start.
    TimeStepTextures coarse;
    int coarseResolution = 0;
    // With multiple_scattering: its transport solve (attachMultipleScattering), bound to every
    // reflection drawable of the nebula by setMediumOf; null otherwise.
    std::shared_ptr<MultipleScattering> multipleScattering;
    bool defersFullResolution() const { return coarse.volume.valid(); }
};

// Where the Monte-Carlo scattering tables come from: (albedo, g, file named by the scene or
// "") -> table. The app reads the file or a cache and computes what is missing; tests build
// small tables in memory. Throws SceneDataError for a bad or mismatched file.
using ScatteringTableSource = std::function<std::shared_ptr<const ScatteringTable>(
    double albedo, double g, const std::string& file)>;

struct BuiltScene {
    osg::ref_ptr<osg::Group> root;
    std::vector<NebulaNode> nebulae;  // in scene-file order
    // The [stars] catalogue (origin the Sun) and the [[star]] entries (origin their mean), each
    // attenuated by the nebulae; empty without stars or with [stars] enabled = false.
    std::vector<osg::ref_ptr<StarField>> starFields;
    // The field of the [[star]] entries and the nebulae's own visible stars (sceneStarSprites),
    // also in starFields; null when there are none.
    osg::ref_ptr<StarField> sceneStarField;
    // The field of the [stars] catalogue's stars (catalogStarSprites), also in starFields; its
    // limit follows each frame's field of view (StarField::setCutLimit); null when none.
    osg::ref_ptr<StarField> catalogStarField;
    // The [stars] catalogue when it is a star octree (streamed; then the catalogue StarField holds
    // only the named stars the scene places, and starFields holds the empty field whose nebulae
    // the octree's nodes draw with).
    osg::ref_ptr<StarOctreeField> starOctree;
    // The [milky_way] background; null without [milky_way] or with enabled = false.
    osg::ref_ptr<MilkyWayBackground> milkyWay;
};

// The sprites of a scene: catalogue stars no fainter than mag_limit (from the Sun), then the
// [[star]] entries. Throws std::runtime_error naming the file when the catalogue cannot be read.
// For a star octree, only the named stars Scene::catalogStars places (its field draws the rest).
// Sorted by StarSprite::cutMag.
std::vector<StarSprite> catalogStarSprites(const Scene& scene);
std::vector<StarSprite> sceneStarSprites(const Scene& scene);
// The sprite of a reflection nebula's illuminating star (one of effectiveIlluminatingStars):
// none when it is not visible, or a catalogue star (its sprite is the catalogue's).
std::optional<StarSprite> nebulaStarSprite(const NebulaSettings& nebula,
                                           const NebulaStarSettings& star);
// Its index among sceneStarSprites(scene), or -1.
int sceneStarSpriteIndex(const Scene& scene, size_t nebula, size_t star);
// A star octree's records that catalogStarSprites draws (placed), sorted: its field hides them.
std::vector<uint64_t> starOctreeHiddenRecords(const Scene& scene);

// A file the scene names (a star catalogue) is missing or wrong: the user's to fix.
class SceneDataError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The optics, table and stars of `settings` on a reflection/emission drawable of `node`.
void setMediumOf(ReflectionNebulaDrawable& drawable, const NebulaNode& node,
                 const NebulaSettings& settings);

// Whether buildSceneGraph defers full resolution (NebulaNode::coarse): with [lod] enabled.
bool defersFullResolution(const Scene& scene);

// A drawable of the nebula's kind over node.coarse: what a nebula whose full resolution is
// deferred draws first, and what its impostor draws.
osg::ref_ptr<NebulaDrawable> makeCoarseDrawable(const NebulaNode& node,
                                                const NebulaSettings& settings,
                                                const ShaderLibrary& shaders);

// Called after each nebula is set up (done of total), so a scene of many thousands can say how
// far it is; called from the building thread.
using SetUpProgress = std::function<void(size_t done, size_t total)>;

// Throws SceneDataError for bad files the scene refers to, and for a scene too large for the
// memory budget (data/MemoryBudget.h). A scene with reflection_emission nebulae needs `tables`
// (std::logic_error without).
BuiltScene buildSceneGraph(const Scene& scene, VolumeTextureFormat textureFormat,
                           const ShaderLibrary& shaders, const ScatteringTableSource& tables = {},
                           const SetUpProgress& progress = {});

}  // namespace nebula
