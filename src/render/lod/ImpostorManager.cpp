#include "render/lod/ImpostorManager.h"

#include <algorithm>
#include <cmath>
#include <osg/BlendFunc>
#include <osgUtil/CullVisitor>
#include <stdexcept>

#include "data/VolumeBounds.h"
#include "render/core/CameraProjection.h"
#include "render/core/GlEnums.h"
#include "render/lod/FullResolutionResidency.h"
#include "render/lod/ImpostorNebula.h"

namespace nebula {

namespace {

// Drawn just after the full ray cast at the same centre: back-to-front sorting puts the smaller
// depth later, and a relative step this small cannot reorder it against another nebula unless
// their centres are within 1e-5 of the distance of each other.
constexpr double kQuadDepthBias = 1e-5;

}  // namespace

ImpostorManager::ImpostorManager(const LodSettings& lod, std::vector<Nebula> nebulae,
                                 osg::ref_ptr<osg::Program> quadProgram)
    : _policy(lod), _nebulae(std::move(nebulae)), _quadProgram(std::move(quadProgram))
{
}

void ImpostorManager::setSettings(const LodSettings& lod)
{
    _policy = ImpostorPolicy(lod);
    // From a fresh state, as a render of the scene with these settings starts: the hysteresis
    // of the old thresholds would otherwise keep nebulae where the new ones do not put them
    // (and captures are made at their size). Every impostor is re-made.
    _cameras.clear();
    for (size_t i = 0; i < _nebulae.size(); ++i) invalidate(i);
}

void ImpostorManager::releaseGLObjects(osg::State* state) const
{
    for (const auto& [camera, perCamera] : _cameras)
        for (const CameraNebula& mine : perCamera.nebulae)
            if (mine.capture) mine.capture->releaseGLObjects(state);
}

std::vector<double> ImpostorManager::weights(const osg::Camera* camera) const
{
    std::vector<double> out;
    const auto found = _cameras.find(camera);
    if (found == _cameras.end()) return out;
    for (const NebulaLodState& state : found->second.states)
        out.push_back(std::max(0.0, state.weight));
    return out;
}

void ImpostorManager::setScriptedFrame(const osg::Camera* camera,
                                       std::vector<LodDecision> decisions,
                                       std::vector<ImpostorView> views,
                                       std::vector<NebulaLodState> states)
{
    if (decisions.size() != _nebulae.size() || views.size() != _nebulae.size() ||
        states.size() != _nebulae.size())
        throw std::logic_error("ImpostorManager::setScriptedFrame: one entry per nebula expected");
    auto script = std::make_unique<Script>();
    script->decisions = std::move(decisions);
    script->views = std::move(views);
    script->states = std::move(states);
    _cameras[camera].script = std::move(script);
}

std::vector<LodSphere> ImpostorManager::spheres() const
{
    std::vector<LodSphere> out;
    for (const Nebula& n : _nebulae)
        out.push_back(LodSphere{glm::dvec3(n.centre.x(), n.centre.y(), n.centre.z()), n.radius});
    return out;
}

void ImpostorManager::operator()(osg::Node* node, osg::NodeVisitor* nv)
{
    auto* cv = dynamic_cast<osgUtil::CullVisitor*>(nv);
    if (!cv || !cv->getCurrentCamera() || !cv->getViewport()) {
        traverse(node, nv);
        return;
    }
    PerCamera& camera = _cameras[cv->getCurrentCamera()];
    camera.nebulae.resize(_nebulae.size());
    if (camera.script) {
        const std::unique_ptr<Script> script = std::move(camera.script);
        camera.states = script->states;
        ++camera.frame;
        noteFullResolutionWanted(*cv, script->views, script->decisions);
        _lastFrame = FrameCounts{};
        for (size_t i = 0; i < _nebulae.size(); ++i) {
            if (!script->views[i].visible) continue;
            LodDecision decision = script->decisions[i];
            const ImpostorRecord& record = script->states[i].impostor;
            CameraNebula& mine = camera.nebulae[i];
            const osg::Vec3d recordEye(record.eye.x, record.eye.y, record.eye.z);
            const osg::Vec3d recordUp(record.up.x, record.up.y, record.up.z);
            // Re-made exactly when what it holds is not the record's image (see the header).
            decision.capture =
                decision.mode != LodMode::Full && record.made &&
                !(mine.held && mine.heldEye == recordEye && mine.heldUp == recordUp &&
                  mine.heldVersion == _nebulae[i].version);
            cullNebula(*cv, i, decision, mine, recordEye, recordUp);
        }
        return;
    }

    // The eye and up in the group's frame, in double from the camera-relative model-view.
    const osg::Matrixd groupFromEye = osg::Matrixd::inverse(*cv->getModelViewMatrix());
    const osg::Vec3d eye = osg::Vec3d(0, 0, 0) * groupFromEye;
    const osg::Vec3d up = osg::Vec3d(0, 1, 0) * groupFromEye - eye;
    // Projection (1,1) is cot(fov_y / 2) for a perspective camera.
    const double focalPx = (*cv->getProjectionMatrix())(1, 1) * cv->getViewport()->height() * 0.5;
    ImmersiveProjection immersive;
    if (const osg::Camera* current = cv->getCurrentCamera())
        if (const auto* tag = dynamic_cast<const CameraProjectionTag*>(current->getUserData()))
            immersive = tag->projection;

    std::vector<ImpostorView> views(_nebulae.size());
    for (size_t i = 0; i < _nebulae.size(); ++i) {
        const Nebula& n = _nebulae[i];
        ImpostorView& v = views[i];
        v.eye = glm::dvec3(eye.x(), eye.y(), eye.z());
        v.centre = glm::dvec3(n.centre.x(), n.centre.y(), n.centre.z());
        v.radius = n.radius;
        v.focalPx = focalPx;
        v.visible = !cv->isCulled(osg::BoundingSphere(n.centre, float(n.radius)));
        if (immersive.kind != ProjectionKind::Planar) {
            // The projection's own scale at the nebula's direction (ImpostorPolicy.h).
            const osg::Vec3d eyeDir = n.centre * *cv->getModelViewMatrix();
            v.focalPx = immersiveFocalPx(immersive, glm::dvec3(eyeDir.x(), eyeDir.y(), eyeDir.z()),
                                         cv->getViewport()->width(), cv->getViewport()->height());
        }
        v.version = n.version;
    }
    const std::vector<LodDecision> decisions =
        _policy.decideFrame(views, camera.states, camera.frame++);
    noteFullResolutionWanted(*cv, views, decisions);

    _lastFrame = FrameCounts{};
    for (size_t i = 0; i < _nebulae.size(); ++i) {
        if (!views[i].visible) continue;
        cullNebula(*cv, i, decisions[i], camera.nebulae[i], eye, up);
    }
}

void ImpostorManager::noteFullResolutionWanted(const osgUtil::CullVisitor& cv,
                                               const std::vector<ImpostorView>& views,
                                               const std::vector<LodDecision>& decisions)
{
    const osg::FrameStamp* stamp = cv.getFrameStamp();
    const unsigned frameNumber = stamp ? stamp->getFrameNumber() : _lastFrameNumber + 1;
    if (frameNumber != _lastFrameNumber || _culledFrames == 0) {
        _lastFrameNumber = frameNumber;
        ++_culledFrames;
        if (_residency) _residency->beginFrame(frameNumber);
    }
    _lastWanted.resize(views.size(), -1);
    for (size_t i = 0; i < views.size(); ++i) {
        const LodDecision& decision = decisions[i];
        if (!decision.wantsFullResolution) continue;
        _lastWanted[i] = _culledFrames;
        if (_residency)
            _residency->request(i, decision.sizePx,
                                views[i].visible && decision.mode != LodMode::Impostor);
    }
}

void ImpostorManager::cullNebula(osgUtil::CullVisitor& cv, size_t i, const LodDecision& decision,
                                 CameraNebula& mine, const osg::Vec3d& eye, const osg::Vec3d& up)
{
    const Nebula& nebula = _nebulae[i];
    if (decision.mode == LodMode::Full) {
        ++_lastFrame.full;
        nebula.full->accept(cv);
        return;
    }
    if (decision.capture) {
        if (!mine.capture) {
            mine.capture =
                new ImpostorCapture(nebula.coarse.get(), _policy.settings().impostorSize);
            mine.quad = new ImpostorQuad(mine.capture->radiance(), mine.capture->transmittance(),
                                         _quadProgram);
        }
        const double halfSize =
            mine.capture->aim(eye, nebula.centre, nebula.radius, nebula.cubeRadius, up);
        mine.quad->setCapture(mine.capture->up(), halfSize);
        mine.capture->cull(cv);
        mine.held = true;
        mine.heldEye = eye;
        mine.heldUp = up;
        mine.heldVersion = nebula.version;
        ++_lastFrame.captures;
    }
    if (!mine.quad) {  // cannot happen: the policy makes an impostor before it is first shown
        nebula.full->accept(cv);
        return;
    }
    if (decision.mode == LodMode::CrossFade) {
        ++_lastFrame.crossFade;
        cv.pushStateSet(fadeState(mine, decision.impostorWeight));
        nebula.full->accept(cv);
        cv.popStateSet();
    } else {
        ++_lastFrame.impostor;
    }
    mine.quad->setWeight(decision.impostorWeight);
    addQuad(cv, nebula, *mine.quad);
}

osg::StateSet* ImpostorManager::fadeState(CameraNebula& mine, double impostorWeight)
{
    if (!mine.fade) {
        mine.fade = new osg::StateSet;
        mine.fadeColor = new osg::BlendColor;
        // dst = (1 - w) C + T dst: the constant colour scales the radiance only.
        const auto override = osg::StateAttribute::ON | osg::StateAttribute::OVERRIDE;
        mine.fade->setAttributeAndModes(new osg::BlendFunc(GL_CONSTANT_COLOR, GL_SRC1_COLOR),
                                        override);
        mine.fade->setAttributeAndModes(mine.fadeColor.get(), override);
    }
    const float keep = float(1.0 - impostorWeight);
    mine.fadeColor->setConstantColor(osg::Vec4(keep, keep, keep, keep));
    return mine.fade.get();
}

void ImpostorManager::addQuad(osgUtil::CullVisitor& cv, const Nebula& nebula, ImpostorQuad& quad)
{
    // What CullVisitor::apply(Drawable&) does, with the depth chosen here (ImpostorManager.h).
    osg::ref_ptr<osg::RefMatrix> modelView =
        new osg::RefMatrix(osg::Matrixd::translate(nebula.centre) * *cv.getModelViewMatrix());
    const double depth = -modelView->getTrans().z();
    cv.pushStateSet(quad.getStateSet());
    cv.addDrawableAndDepth(&quad, modelView.get(), float(depth * (1.0 - kQuadDepthBias)));
    cv.popStateSet();
}

osg::ref_ptr<ImpostorManager> attachImpostors(BuiltScene& built, const Scene& scene,
                                              VolumeTextureFormat format,
                                              const ShaderLibrary& shaders)
{
    if (!scene.lod.present || !scene.lod.enabled || built.nebulae.empty()) return nullptr;
    std::vector<ImpostorManager::Nebula> nebulae;
    osg::ref_ptr<osg::Group> group = new osg::Group;
    group->setName("Nebulae (LOD)");
    unsigned insertAt = built.root->getNumChildren();
    for (size_t i = 0; i < built.nebulae.size(); ++i) {
        const NebulaNode& node = built.nebulae[i];
        const osg::Matrixd& worldFromTex = node.transform->getMatrix();
        // The cube's edge in world units (worldFromTexture scales uniformly by size_pc).
        const double edge =
            (osg::Vec3d(1, 0, 0) * worldFromTex - osg::Vec3d(0, 0, 0) * worldFromTex).length();
        const double cubeRadius = 0.5 * std::sqrt(3.0) * edge;
        // The coarse level's footprint is the wider one; either is capped by the cube.
        const double occupied = std::max(occupiedRadius(node.volume->finest()),
                                         occupiedRadius(impostorLevel(node, scene.lod)));
        ImpostorManager::Nebula n;
        n.full = node.transform;
        n.coarse = makeImpostorNebula(node, scene.nebulae[i], scene, format, shaders);
        n.centre = osg::Vec3d(0.5, 0.5, 0.5) * worldFromTex;
        n.cubeRadius = cubeRadius;
        // Not 0 for an empty volume: the capture frustum needs an angle.
        n.radius = std::clamp(occupied * edge, 1e-3 * edge, cubeRadius);
        nebulae.push_back(n);
        insertAt = std::min(insertAt, built.root->getChildIndex(node.transform.get()));
        built.root->removeChild(node.transform.get());
        group->addChild(node.transform.get());
    }
    osg::ref_ptr<ImpostorManager> manager =
        new ImpostorManager(scene.lod, std::move(nebulae), makeImpostorQuadProgram(shaders));
    group->setCullCallback(manager.get());
    built.root->insertChild(insertAt, group.get());
    return manager;
}

}  // namespace nebula
