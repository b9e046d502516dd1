#include "render/sky/MilkyWayBackground.h"

#include <cmath>
#include <osg/BlendFunc>
#include <osg/Depth>
#include <osg/GLExtensions>
#include <osgDB/ReadFile>

#include "data/InputFile.h"
#include "data/MemoryBudget.h"
#include "data/PngCheck.h"
#include "render/core/CameraProjection.h"
#include "render/core/GlEnums.h"
#include "render/core/ShaderLibrary.h"

namespace nebula {

namespace {

// Plain pointer, no ref_ptr: called from the constructor, where a temporary reference would
// delete the object when it goes.
void addNdcQuad(osg::Geometry* quad)
{
    osg::ref_ptr<osg::Vec3Array> corners = new osg::Vec3Array;
    for (const auto& c :
         {osg::Vec3(-1, -1, 0), osg::Vec3(1, -1, 0), osg::Vec3(1, 1, 0), osg::Vec3(-1, 1, 0)})
        corners->push_back(c);
    quad->setVertexArray(corners.get());
    quad->addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLE_FAN, 0, 4));
}

}  // namespace

osg::ref_ptr<osg::Image> readMilkyWayImage(const std::string& path, std::string& error)
{
    // Checked before OSG's plugin sees it: a FIFO would block its open, and a truncated or
    // corrupt PNG made libpng loop forever (data/PngCheck.h).
    if (const std::string special = regularFileProblem(path); !special.empty()) {
        error = path + ": cannot read the Milky Way image: " + special;
        return nullptr;
    }
    const PngCheck png = checkPngStructure(path);
    if (!png.problem.empty()) {
        error = path + ": cannot read the Milky Way image: " + png.problem;
        return nullptr;
    }
    // Decoded RGBA, mip-mapped on the GPU (4/3), and the driver's copy: 4 * 2.5 bytes a texel.
    if (png.isPng) {
        const std::string tooLarge =
            memoryBudgetProblem(saturatingMultiply(std::uint64_t(png.width) * png.height, 10),
                                path + ": the " + std::to_string(png.width) + "x" +
                                    std::to_string(png.height) + " Milky Way image");
        if (!tooLarge.empty()) {
            error = tooLarge;
            return nullptr;
        }
    }
    osg::ref_ptr<osg::Image> image = osgDB::readRefImageFile(path);
    if (!image || !image->data() || image->s() < 2 || image->t() < 1) {
        error = path + ": cannot read the Milky Way image (expected a PNG or JPEG file)";
        return nullptr;
    }
    const GLenum format = image->getPixelFormat();
    const bool known = format == GL_RGB || format == GL_RGBA || format == GL_LUMINANCE;
    if (image->getDataType() != GL_UNSIGNED_BYTE || !known) {
        error = path + ": the Milky Way image must be 8-bit RGB, RGBA or grey (sRGB-encoded)";
        return nullptr;
    }
    return image;
}

MilkyWayBackground::MilkyWayBackground(osg::Image* image, const ShaderLibrary& shaders)
{
    setName("MilkyWayBackground");
    setUseDisplayList(false);
    setUseVertexBufferObjects(true);
    // The quad is in NDC, not in the world: it covers the screen wherever the camera is.
    setCullingActive(false);
    addNdcQuad(this);

    _texture = new osg::Texture2D(image);
    // Decoded to linear by the GPU before filtering and mip-mapping, so averages are of radiance.
    _texture->setInternalFormat(image->getPixelFormat() == GL_RGBA ? GL_SRGB8_ALPHA8 : GL_SRGB8);
    _texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR_MIPMAP_LINEAR);
    _texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    _texture->setWrap(osg::Texture::WRAP_S, osg::Texture::REPEAT);         // RA wraps around
    _texture->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);  // the poles do not
    // No anisotropic filtering: the shader sizes the footprint itself (milky_way.frag.glsl).
    _texture->setResizeNonPowerOfTwoHint(false);
    _texture->setUnRefImageDataAfterApply(true);

    osg::StateSet* state = getOrCreateStateSet();
    state->setAttributeAndModes(
        shaders.program("milky_way", "milky_way.vert.glsl", "milky_way.frag.glsl"));
    state->setTextureAttributeAndModes(0, _texture.get());
    state->addUniform(new osg::Uniform("u_sky", 0));
    state->setAttributeAndModes(new osg::BlendFunc(GL_ONE, GL_ONE));
    state->setAttributeAndModes(new osg::Depth(osg::Depth::ALWAYS, 0.0, 1.0, false));
    state->setMode(GL_DEPTH_TEST, osg::StateAttribute::OFF);
    state->setMode(GL_CULL_FACE, osg::StateAttribute::OFF);
    state->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    state->setRenderBinDetails(kMilkyWayRenderBin, "RenderBin");
    setBrightness(0.0);
}

void MilkyWayBackground::setBrightness(double stops)
{
    getOrCreateStateSet()
        ->getOrCreateUniform("u_scale", osg::Uniform::FLOAT)
        ->set(float(std::exp2(stops)));
}

void MilkyWayBackground::drawImplementation(osg::RenderInfo& renderInfo) const
{
    osg::State& state = *renderInfo.getState();
    const osg::Program::PerContextProgram* program = state.getLastAppliedProgramObject();
    if (!program) return;
    // Eye-space point of NDC (x, y) on the plane z_eye = -1, in double: the inverse projection
    // taken at z_ndc = 0 and rescaled, so no far-plane cancellation (near 1e-4, far 1e7) enters.
    const osg::Matrixd eyeFromClip = osg::Matrixd::inverse(state.getProjectionMatrix());
    const osg::Matrixd worldFromEye = osg::Matrixd::inverse(state.getModelViewMatrix());
    auto worldRay = [&](double x, double y) {
        const osg::Vec4d p = osg::Vec4d(x, y, 0.0, 1.0) * eyeFromClip;
        const osg::Vec3d eye = osg::Vec3d(p.x(), p.y(), p.z()) / -p.z();  // z_eye = -1
        return osg::Matrixd::transform3x3(eye, worldFromEye);  // rotation only: a direction
    };
    const osg::Vec3d centre = worldRay(0.0, 0.0);
    const osg::Vec3d perX = worldRay(1.0, 0.0) - centre;
    const osg::Vec3d perY = worldRay(0.0, 1.0) - centre;

    osg::GLExtensions* gl = state.get<osg::GLExtensions>();
    auto set = [&](const char* name, const osg::Vec3d& v) {
        const GLint location = program->getUniformLocation(osg::Uniform::getNameID(name));
        if (location >= 0) gl->glUniform3f(location, float(v.x()), float(v.y()), float(v.z()));
    };
    set("u_dirCentre", centre);
    set("u_dirPerX", perX);
    set("u_dirPerY", perY);
    if (applyProjectionUniforms(renderInfo, program).kind != ProjectionKind::Planar) {
        const GLint location =
            program->getUniformLocation(osg::Uniform::getNameID("u_worldFromEyeDir"));
        if (location >= 0) {
            GLfloat m[9];  // OSG's row-vector matrix as GL's column-major: the rotation part
            for (int row = 0; row < 3; ++row)
                for (int col = 0; col < 3; ++col)
                    m[row * 3 + col] = GLfloat(worldFromEye(row, col));
            gl->glUniformMatrix3fv(location, 1, GL_FALSE, m);
        }
    }
    osg::Geometry::drawImplementation(renderInfo);
}

}  // namespace nebula
