#pragma once
// A scene ready to render frames: its scene graph and an offscreen renderer sized to the
// scene's [render] settings. Needs a current GL context (EglContext) on the calling thread.
// Scattering tables come from ScatteringTableCache unless a source is given.

#include <memory>

#include "app/ScatteringTableCache.h"
#include "render/FrameImages.h"
#include "render/ImpostorManager.h"
#include "render/OffscreenRenderer.h"
#include "render/SceneGraphBuilder.h"
#include "render/ShaderLibrary.h"
#include "scene/Scene.h"

namespace nebula {

class SceneRenderer {
public:
    // Tables come from `tables` (a process-wide cache when null).
    explicit SceneRenderer(const Scene& scene, ScatteringTableSource tables = {});

    // Renders animation frame `frame` (camera from cameraPoseAtFrame) without reading it back.
    void renderFrame(int frame);
    FrameImages readFrame() const;
    FrameImages render(int frame);

    const Scene& scene() const { return _scene; }
    const BuiltScene& built() const { return _built; }
    OffscreenRenderer& renderer() { return *_renderer; }
    // The [lod] manager; null without [lod] (or with enabled = false).
    ImpostorManager* impostors() const { return _impostors.get(); }

private:
    Scene _scene;
    ShaderLibrary _shaders;
    BuiltScene _built;
    std::unique_ptr<OffscreenRenderer> _renderer;
    bool _checkedPrograms = false;
    osg::ref_ptr<ImpostorManager> _impostors;
};

}  // namespace nebula
