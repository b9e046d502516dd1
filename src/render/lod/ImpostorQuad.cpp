#include "render/lod/ImpostorQuad.h"

#include <osg/BlendFunc>
#include <osg/Depth>

#include "render/core/CameraProjection.h"
#include "render/core/GlEnums.h"
#include "render/core/ShaderLibrary.h"

namespace nebula {

osg::ref_ptr<osg::Program> makeImpostorQuadProgram(const ShaderLibrary& shaders)
{
    return shaders.program("impostor_quad", "impostor_quad.vert.glsl", "impostor_quad.frag.glsl");
}

ImpostorQuad::ImpostorQuad(osg::Texture2D* radiance, osg::Texture2D* transmittance,
                           osg::ref_ptr<osg::Program> program)
{
    setName("ImpostorQuad");
    setUseDisplayList(false);
    setUseVertexBufferObjects(true);
    osg::ref_ptr<osg::Vec3Array> corners = new osg::Vec3Array;
    for (const auto& c :
         {osg::Vec3(-1, -1, 0), osg::Vec3(1, -1, 0), osg::Vec3(1, 1, 0), osg::Vec3(-1, 1, 0)})
        corners->push_back(c);
    setVertexArray(corners.get());
    addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLE_FAN, 0, 4));

    osg::StateSet* state = getOrCreateStateSet();
    state->setAttributeAndModes(program.get());
    state->setTextureAttributeAndModes(0, radiance);
    state->setTextureAttributeAndModes(1, transmittance);
    state->addUniform(new osg::Uniform("u_radiance", 0));
    state->addUniform(new osg::Uniform("u_transmittance", 1));
    // The same compositing and depth state as NebulaDrawable: it stands in for one.
    state->setAttributeAndModes(new osg::BlendFunc(GL_ONE, GL_SRC1_COLOR));
    state->setAttributeAndModes(new osg::Depth(osg::Depth::ALWAYS, 0.0, 1.0, false));
    state->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
    state->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    // Its winding turns with the eye; both sides are the image.
    state->setMode(GL_CULL_FACE, osg::StateAttribute::OFF);
    // OSG's default state tests alpha > 0, and in a cross-fade this pass writes alpha 0 (it
    // leaves the transmittance, whose mean the alpha carries, to the full ray cast).
    state->setMode(GL_ALPHA_TEST, osg::StateAttribute::OFF);
    setCapture(osg::Vec3d(0, 0, 1), 1.0);
    setWeight(1.0);
}

void ImpostorQuad::setCapture(const osg::Vec3d& up, double halfSize)
{
    osg::StateSet* state = getOrCreateStateSet();
    state->getOrCreateUniform("u_captureUp", osg::Uniform::FLOAT_VEC3)->set(osg::Vec3(up));
    state->getOrCreateUniform("u_halfSize", osg::Uniform::FLOAT)->set(float(halfSize));
}

void ImpostorQuad::setWeight(double weight)
{
    getOrCreateStateSet()->getOrCreateUniform("u_weight", osg::Uniform::FLOAT)->set(float(weight));
}

}  // namespace nebula

namespace nebula {

void ImpostorQuad::drawImplementation(osg::RenderInfo& renderInfo) const
{
    applyProjectionUniforms(renderInfo, renderInfo.getState()->getLastAppliedProgramObject());
    osg::Geometry::drawImplementation(renderInfo);
}

}  // namespace nebula
