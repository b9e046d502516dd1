#include "render/core/SceneRenderer.h"

#include <algorithm>

#include "data/InputError.h"
#include "physics/star_sprite.h"
#include "render/core/HistogramCache.h"
#include "render/core/PostGrading.h"
#include "render/lod/ImpostorManager.h"
#include "render/volume/MultipleScattering.h"
#include "scene/CameraPath.h"
#include "scene/EmissionDefaults.h"
#include "scene/HiiRegionCache.h"
#include "scene/PhotographCache.h"
#include "scene/SceneStarCatalog.h"
#include "scene/SkyOverlayContent.h"

namespace nebula {

ScatteringTableSource processTableCache()
{
    static ScatteringTableCache cache;
    return [](double albedo, double g, const std::string& file) {
        try {
            return cache.table(albedo, g, file);
        } catch (const InputError& e) {
            throw SceneDataError(e.what());
        }
    };
}

// The scene with its [nebula.hii_region] and [nebula.photograph] nebulae made (or found) as
// cached nebula files.
static Scene withGeneratedData(const Scene& scene)
{
    try {
        return withEmissionDefaults(withPhotographFiles(withHiiRegionFiles(scene, false), false));
    } catch (const InputError& e) {
        throw SceneDataError(scene.sourcePath + ": " + e.what());
    }
}

SceneRenderer::SceneRenderer(const Scene& scene, ScatteringTableSource tables,
                             const SetUpProgress& progress)
    : _scene(withGeneratedData(scene)),
      _camera(_scene),
      _built(buildSceneGraph(_scene, preferredVolumeTextureFormat(), _shaders,
                             tables ? tables : processTableCache(), progress))
{
    _renderer = std::make_unique<OffscreenRenderer>(scene.render.width, scene.render.height,
                                                    scene.render.resolutionScale, _shaders);
    attachMultipleScattering(_built, _scene);
    _playback = std::make_unique<ScenePlayback>(_built, _scene, preferredVolumeTextureFormat());
    // [lod]: small nebulae as impostors (ImpostorManager.h); before the graph is handed over.
    _impostors = attachImpostors(_built, _scene, preferredVolumeTextureFormat(), _shaders);
    if (_impostors)
        _residency = attachFullResolutionResidency(_built, _scene, *_impostors,
                                                   preferredVolumeTextureFormat());
    setExactTime(_exactTime);
    setOpacity(scene.render.opacity);
    if (_scene.render.autoExposure)
        _autoExposure = std::make_unique<AutoExposure>(_scene.render.autoExposureKey,
                                                       _scene.render.autoExposureSeconds,
                                                       _scene.animation.framesPerSecond);
    if (_impostors && !_playback->empty())
        _playback->followImpostors(_built, _scene, *_impostors, preferredVolumeTextureFormat());
    _renderer->setSceneContent(_built.root.get());
    _renderer->setProjection(immersiveProjectionOf(_scene.camera));
    _renderer->setBackground(scene.render.background);
    _renderer->setToneMapping(scene.render.exposure, scene.render.toneMap);
    _renderer->setPostGrading(postGradingFrom(scene.render));
    if (SkyOverlayLoad overlay = skyOverlayContent(_scene); overlay.ok)
        _renderer->setSkyOverlay(std::move(overlay.content));
    else
        throw SceneDataError(_scene.sourcePath + ": " + overlay.error);
    // The separation and the convergence follow the distance to the nearest object unless fixed.
    _stereo = stereoLayoutOf(_scene.camera.stereo) != StereoLayout::Off;
    if (_stereo && (!_scene.camera.eyeSeparationPc || !_scene.camera.convergencePc))
        _stereoTargets = navigationTargets(_scene);
}

void SceneRenderer::setBandExposure(const glm::dvec3& stops)
{
    _scene.render.bandExposure = stops;
    _renderer->setPostGrading(postGradingFrom(_scene.render));
}

void SceneRenderer::setHistogram(HistogramNormalization mode, double lowPercentile,
                                 double highPercentile, bool overlay)
{
    _scene.render.histogramNormalization = mode;
    _scene.render.histogramLowPercentile = lowPercentile;
    _scene.render.histogramHighPercentile = highPercentile;
    _scene.render.histogramOverlay = overlay;
    _renderer->setPostGrading(postGradingFrom(_scene.render));
}

SceneRenderer::~SceneRenderer()
{
    osg::State* state = _renderer->viewer()->getCamera()->getGraphicsContext()->getState();
    if (_impostors) _impostors->releaseGLObjects(state);
    _shaders.releaseGLObjects(state);
}

void SceneRenderer::setLod(const LodSettings& lod)
{
    if (!_impostors) return;
    LodSettings next = lod;
    next.present = _scene.lod.present;
    next.enabled = _scene.lod.enabled;
    next.impostorLevel = _scene.lod.impostorLevel;
    _scene.lod = next;
    _impostors->setSettings(next);
    _replay.reset();  // a sequence replays with the new rules from frame 0
    if (_residency)
        _residency->setBudgetBytes(size_t(next.fullResolutionBudgetMib * 1024.0 * 1024.0));
}

void SceneRenderer::setOpacity(double k)
{
    // Every caster in the graph (the nebulae, their multiple-scattering passes) and the
    // impostors' own drawables, which the impostor captures draw outside it.
    struct SetOpacity : osg::NodeVisitor {
        double k;
        explicit SetOpacity(double value) : osg::NodeVisitor(TRAVERSE_ALL_CHILDREN), k(value) {}
        void apply(osg::Drawable& drawable) override
        {
            if (auto* nebula = dynamic_cast<NebulaDrawable*>(&drawable)) nebula->setViewOpacity(k);
        }
    } visitor(k);
    _built.root->accept(visitor);
    if (_impostors)
        for (size_t i = 0; i < _impostors->size(); ++i) {
            _impostors->nebula(i).coarse->accept(visitor);
            _impostors->invalidate(i);
        }
    for (const osg::ref_ptr<StarField>& field : _built.starFields) field->setViewOpacity(k);
}

DeferredLight SceneRenderer::deferredLight(size_t nebula) const
{
    if (!_impostors) throw std::logic_error("SceneRenderer::deferredLight: the scene has no [lod]");
    DeferredLight links;
    links.sceneIndex = nebula;
    links.impostors = _impostors.get();
    links.residency = _residency.get();
    for (const osg::ref_ptr<StarField>& field : _built.starFields)
        links.starFields.push_back(field.get());
    return links;
}

void SceneRenderer::setExactTime(bool exact)
{
    _exactTime = exact;
    if (_residency) _residency->setWaitForData(exact);
    if (_built.starOctree) _built.starOctree->setWaitForData(exact);
}

SceneRenderer::FrameCamera SceneRenderer::cameraOfFrame(int frame) const
{
    const FrameView view = _camera.at(frame);
    FrameCamera camera;
    camera.pose = view.pose;
    camera.fovYDeg = view.fovDegrees;
    camera.orthoHeightPc = _scene.camera.orthographic() ? _scene.camera.orthoHeightPc : 0.0;
    camera.exposureStops = view.exposureStops.value_or(_scene.render.exposure);
    camera.overlayOpacity = view.overlayOpacity.value_or(1.0);
    return camera;
}

LodCamera SceneRenderer::lodCameraOfFrame(int frame) const
{
    const FrameCamera camera = cameraOfFrame(frame);
    LodCamera lod;
    lod.eye = camera.pose.eye;
    lod.forward = camera.pose.forward();
    lod.up = camera.pose.trueUp();
    lod.fovYDeg = camera.fovYDeg;
    lod.orthoHeight = camera.orthoHeightPc;
    lod.aspect = double(_scene.render.width) / _scene.render.height;  // as OffscreenRenderer's
    lod.viewportHeightPx = _renderer->renderHeight();
    lod.viewportWidthPx = _renderer->renderWidth();
    lod.projection = _renderer->projection();
    return lod;
}

void SceneRenderer::renderFrame(int frame)
{
    if (!_sequenceMode) {
        const FrameCamera camera = cameraOfFrame(frame);
        renderFrame(frame, camera.pose);
        return;
    }
    FrameCamera camera = cameraOfFrame(frame);
    if (_autoExposure) {
        // The probes first (each a sequence frame of its own), then this frame at their exposure.
        camera.exposureStops += _autoExposure->exposureStops(
            frame, [this](int probe) { return probeLuminance(probe); });
    }
    _lastExposureStops = camera.exposureStops;
    drawSequenceFrame(frame, camera);
}

std::optional<double> SceneRenderer::probeLuminance(int probe)
{
    if (const auto cached = _probeLuminance.find(probe); cached != _probeLuminance.end())
        return cached->second;
    // The HDR image is the same at any exposure (the post pass applies it after), so the probe
    // is drawn at the scene's; from the scene's camera, whichever stereo eye is being drawn.
    const std::optional<EyeSide> eye = _stereoEye;
    _stereoEye.reset();
    drawSequenceFrame(probe, cameraOfFrame(probe));
    _stereoEye = eye;
    const std::optional<double> measured = frameLog2Luminance(_renderer->readHdr());
    _probeLuminance.emplace(probe, measured);
    return measured;
}

void SceneRenderer::drawSequenceFrame(int frame, const FrameCamera& camera)
{
    // The histogram normalisation range is kept from the frame that measured it, the first one
    // drawn: that must be frame 0 whichever frame a process starts with. Frame 0 is drawn
    // first for it (its images are then overwritten by frame `frame`'s).
    const PostGrading grading = postGradingFrom(_scene.render);
    if (frame != 0 && !_renderer->histogramCache().hasRange() &&
        (grading.normalization != HistogramNormalization::Off || grading.overlay))
        drawSequenceFrame(0, cameraOfFrame(0));
    if (_impostors) {
        if (!_replay) _replay = std::make_unique<ImpostorReplay>(_scene.lod, _impostors->spheres());
        const std::vector<LodDecision>& decisions =
            _replay->decide(frame, [this](int64_t f) { return lodCameraOfFrame(int(f)); });
        _impostors->setScriptedFrame(_renderer->viewer()->getCamera(), decisions, _replay->views(),
                                     _replay->states());
    }
    drawFrame(frame, camera);
}

void SceneRenderer::renderFrame(int frame, const CameraPose& camera)
{
    FrameCamera c = cameraOfFrame(frame);
    c.pose = camera;
    drawFrame(frame, c);
}

std::optional<double> SceneRenderer::clockTimeOfFrame(int frame) const
{
    if (_playback->empty()) return std::nullopt;
    if (_fixedClockTime) return _fixedClockTime;
    if (const std::optional<double> keyed = _camera.at(frame).clockMyr) return keyed;
    return _playback->clockTimeAtFrame(frame);
}

StereoRig SceneRenderer::stereoRigOfFrame(int frame) const
{
    return stereoRigOf(_scene.camera, cameraOfFrame(frame).pose, _stereoTargets);
}

SceneRenderer::EyeView SceneRenderer::eyeViewOfFrame(int frame, EyeSide side) const
{
    return eyeViewOf(cameraOfFrame(frame), side);
}

SceneRenderer::EyeView SceneRenderer::eyeViewOf(const FrameCamera& camera, EyeSide side) const
{
    if (_scene.camera.projection == "equirectangular")
        return EyeView{camera.pose, 0.0};  // ODS: one centre
    const double aspect = double(_scene.render.width) / _scene.render.height;
    const StereoEye eye = stereoEye(stereoRigOf(_scene.camera, camera.pose, _stereoTargets), side,
                                    camera.pose, camera.fovYDeg, aspect);
    EyeView view;
    view.pose = camera.pose;
    view.pose.eye += eye.offsetPc;  // parallel axes: look-at moves with the eye
    view.pose.lookAt += eye.offsetPc;
    view.ndcShiftX = eye.ndcShiftX;
    return view;
}

void SceneRenderer::drawFrame(int frame, const FrameCamera& camera)
{
    double ndcShiftX = 0.0;  // a stereo eye's off-axis shift, which widens the star cull
    if (_stereoEye && _scene.camera.projection == "equirectangular") {
        // Omni-directional stereo: the eye's rays start on its circle (Projection.h).
        ImmersiveProjection ods = immersiveProjectionOf(_scene.camera);
        ods.odsEyeOffsetPc = 0.5 * double(static_cast<int>(*_stereoEye)) *
                             stereoRigOf(_scene.camera, camera.pose, _stereoTargets).separationPc;
        _renderer->setProjection(ods);
        _renderer->setCamera(camera.pose, camera.fovYDeg, camera.orthoHeightPc);
    } else if (_stereoEye) {
        const EyeView eye = eyeViewOf(camera, *_stereoEye);
        ndcShiftX = eye.ndcShiftX;
        _renderer->setCamera(eye.pose, camera.fovYDeg, camera.orthoHeightPc, eye.ndcShiftX);
    } else {
        if (_stereo) _renderer->setProjection(immersiveProjectionOf(_scene.camera));  // no eye's
        _renderer->setCamera(camera.pose, camera.fovYDeg, camera.orthoHeightPc);
    }
    // Set every frame, so that a keyed exposure carries nothing over to the next frame.
    _renderer->setToneMapping(camera.exposureStops, _scene.render.toneMap);
    _renderer->setSkyOverlayOpacity(camera.overlayOpacity);
    if (const std::optional<double> clock = clockTimeOfFrame(frame)) {
        try {
            _playback->setClockTime(*clock, _exactTime);
        } catch (const std::runtime_error& e) {
            throw SceneDataError(e.what());  // a step of a nebula file that cannot be read
        }
    }
    // The limit follows a perspective frame's field of view (flights zoom frame by frame).
    if (_built.catalogStarField)
        _built.catalogStarField->setCutLimit(sceneStarMagLimit(_scene, camera.fovYDeg));
    if (_built.starOctree) {
        const std::string& projection = _scene.camera.projection;
        _built.starOctree->setFieldOfView(starLimitFieldOfView(_scene, camera.fovYDeg));
        StarOctreeViewCone cone;  // the whole sky
        if (_scene.stars.cullToView) {
            StarOctreeFrameView view;
            view.projection = projection;
            view.forward = camera.pose.forward();
            view.fovYDeg = camera.fovYDeg;
            view.aspect = double(_scene.render.width) / _scene.render.height;
            view.ndcShiftX = ndcShiftX;
            view.fisheyeFovDeg = _scene.camera.fisheyeFovDeg;
            view.tiltDeg = _scene.camera.tiltDeg;
            view.spriteRadiusPx = _scene.stars.bloom ? kStarBloomMaxRadiusPx : kStarMaxRadiusPx;
            view.heightPx = projection == "fisheye"
                                ? std::min(_scene.render.width, _scene.render.height)
                                : _scene.render.height;
            cone = starOctreeViewCone(view);
        }
        _built.starOctree->setViewCone(cone);
    }
    _renderer->renderFrame();
    // An offline frame must not silently lack a damaged node's stars (interactive use warns).
    if (_exactTime && _built.starOctree)
        if (const std::string error = _built.starOctree->firstError(); !error.empty())
            throw SceneDataError(_scene.sourcePath + ": stars.catalog: " + error);
    if (!_checkedPrograms) {
        // Programs are compiled during the first frame; a broken (live-edited) shader must be
        // an error, not a black image.
        osg::State& state = *_renderer->viewer()->getCamera()->getGraphicsContext()->getState();
        for (const NebulaNode& node : _built.nebulae)
            if (auto* program = dynamic_cast<const osg::Program*>(
                    node.drawable->getStateSet()->getAttribute(osg::StateAttribute::PROGRAM))) {
                // With [lod] a nebula drawn only as an impostor never compiles its full program.
                if (_impostors && !program->getPCP(state)) continue;
                ShaderLibrary::requireLinked(*program, state);
            }
        for (const osg::ref_ptr<StarField>& field : _built.starFields)
            if (auto* program = dynamic_cast<const osg::Program*>(
                    field->getStateSet()->getAttribute(osg::StateAttribute::PROGRAM)))
                ShaderLibrary::requireLinked(*program, state);
        if (_built.milkyWay)
            if (auto* program = dynamic_cast<const osg::Program*>(
                    _built.milkyWay->getStateSet()->getAttribute(osg::StateAttribute::PROGRAM)))
                ShaderLibrary::requireLinked(*program, state);
        _renderer->requireLinkedPrograms();
        _checkedPrograms = true;
    }
}

FrameImages SceneRenderer::readFrame() const
{
    return FrameImages{_renderer->readHdr(), _renderer->readLdr()};
}

FrameImages SceneRenderer::render(int frame)
{
    renderFrame(frame);
    return readFrame();
}

}  // namespace nebula
