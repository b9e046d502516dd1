#include "render/NebulaDrawable.h"

#include <osg/BlendFunc>
#include <osg/CullFace>
#include <osg/Depth>
#include <osg/GLExtensions>
#include <osg/Image>

#include <stdexcept>
#include <string>

#include "data/VolumeBounds.h"
#include "render/ShaderLibrary.h"

#ifndef GL_SRC1_COLOR
#define GL_SRC1_COLOR 0x88F9
#endif
#ifndef GL_RG
#define GL_RG 0x8227
#endif
#ifndef GL_RG32F
#define GL_RG32F 0x8230
#endif
#ifndef GL_RG16F
#define GL_RG16F 0x822F
#endif

namespace nebula {

namespace {

template <class Texel, class Convert>
void interleave(const VolumeLevel& level, Texel* texels, Convert convert)
{
    const auto& density = level.density.values();
    const auto& emission = level.emission.values();
    for (size_t i = 0; i < density.size(); ++i) {
        texels[2 * i] = convert(density[i]);
        texels[2 * i + 1] = convert(emission[i]);
    }
}

// Linear filtering, clamp to edge (what the CPU references mirror), no mipmaps.
osg::ref_ptr<osg::Texture3D> volumeTextureOf(osg::ref_ptr<osg::Image> image)
{
    osg::ref_ptr<osg::Texture3D> texture = new osg::Texture3D(image.get());
    texture->setFilter(osg::Texture::MIN_FILTER, osg::Texture::LINEAR);
    texture->setFilter(osg::Texture::MAG_FILTER, osg::Texture::LINEAR);
    texture->setWrap(osg::Texture::WRAP_S, osg::Texture::CLAMP_TO_EDGE);
    texture->setWrap(osg::Texture::WRAP_T, osg::Texture::CLAMP_TO_EDGE);
    texture->setWrap(osg::Texture::WRAP_R, osg::Texture::CLAMP_TO_EDGE);
    texture->setResizeNonPowerOfTwoHint(false);
    // The CPU copy is needed again only if the context is lost; keep memory bounded.
    texture->setUnRefImageDataAfterApply(true);
    return texture;
}

}  // namespace

VolumeTextureFormat preferredVolumeTextureFormat()
{
    const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string name = renderer ? renderer : "";
    for (const char* software : {"llvmpipe", "softpipe", "SwiftShader"})
        if (name.find(software) != std::string::npos) return VolumeTextureFormat::Float;
    return VolumeTextureFormat::Half;
}

osg::ref_ptr<osg::Texture3D> makeVolumeTexture(const VolumeLevel& level, VolumeTextureFormat format)
{
    const int n = level.resolution();
    osg::ref_ptr<osg::Image> image = new osg::Image;
    if (format == VolumeTextureFormat::Half) {
        image->allocateImage(n, n, n, GL_RG, GL_HALF_FLOAT);
        image->setInternalTextureFormat(GL_RG16F);
        interleave(level, reinterpret_cast<uint16_t*>(image->data()), floatToHalfBits);
    } else {
        image->allocateImage(n, n, n, GL_RG, GL_FLOAT);
        image->setInternalTextureFormat(GL_RG32F);
        interleave(level, reinterpret_cast<float*>(image->data()),
                   [](float v) { return halfBitsToFloat(floatToHalfBits(v)); });
    }

    return volumeTextureOf(image);
}

osg::ref_ptr<osg::Texture3D> makeTexture3D(int nx, int ny, int nz, int channels,
                                           const float* texelValues, VolumeTextureFormat format)
{
    if (channels != 3 && channels != 4) throw std::invalid_argument("makeTexture3D: 3 or 4 channels");
    const size_t count = size_t(nx) * ny * nz * channels;
    const GLenum layout = channels == 3 ? GL_RGB : GL_RGBA;
    osg::ref_ptr<osg::Image> image = new osg::Image;
    if (format == VolumeTextureFormat::Half) {
        image->allocateImage(nx, ny, nz, layout, GL_HALF_FLOAT);
        image->setInternalTextureFormat(channels == 3 ? GL_RGB16F_ARB : GL_RGBA16F_ARB);
        auto* texels = reinterpret_cast<uint16_t*>(image->data());
        for (size_t i = 0; i < count; ++i) texels[i] = floatToHalfBits(texelValues[i]);
    } else {
        image->allocateImage(nx, ny, nz, layout, GL_FLOAT);
        image->setInternalTextureFormat(channels == 3 ? GL_RGB32F_ARB : GL_RGBA32F_ARB);
        auto* texels = reinterpret_cast<float*>(image->data());
        for (size_t i = 0; i < count; ++i)
            texels[i] = halfBitsToFloat(floatToHalfBits(texelValues[i]));
    }
    // RGB rows of odd widths are not 4-byte aligned.
    image->setPacking(1);
    return volumeTextureOf(image);
}

NebulaDrawable::NebulaDrawable(const VolumeLevel& level, VolumeTextureFormat format,
                               const ShaderLibrary& shaders)
    : NebulaDrawable(makeVolumeTexture(level, format), occupiedRadius(level),
                     shaders.program("nebula_raycast", "nebula_raycast.vert.glsl",
                                     "nebula_raycast.frag.glsl"))
{
    setOptics(EmissionAbsorption{});
}

NebulaDrawable::NebulaDrawable(osg::ref_ptr<osg::Texture3D> volume, double occupiedRadius,
                               osg::ref_ptr<osg::Program> program)
    : _texture(std::move(volume)), _occupiedRadius(occupiedRadius)
{
    setName("NebulaDrawable");
    setUseDisplayList(false);
    setUseVertexBufferObjects(true);
    buildCube();
    buildState(program);
    setQuality(RayCastQuality{});
}

void NebulaDrawable::buildCube()
{
    osg::ref_ptr<osg::Vec3Array> corners = new osg::Vec3Array;
    for (int i = 0; i < 8; ++i) corners->push_back(osg::Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
    setVertexArray(corners.get());
    // Two counter-clockwise (outward-facing) triangles per face.
    const GLubyte faces[] = {0, 2, 3, 0, 3, 1,  4, 5, 7, 4, 7, 6,  0, 1, 5, 0, 5, 4,
                             2, 6, 7, 2, 7, 3,  0, 4, 6, 0, 6, 2,  1, 3, 7, 1, 7, 5};
    addPrimitiveSet(new osg::DrawElementsUByte(GL_TRIANGLES, 36, faces));
}

void NebulaDrawable::buildState(osg::ref_ptr<osg::Program> program)
{
    osg::StateSet* state = getOrCreateStateSet();
    state->setAttributeAndModes(program.get());
    state->setTextureAttributeAndModes(0, _texture.get());
    state->addUniform(new osg::Uniform("u_volume", 0));
    state->addUniform(new osg::Uniform("u_occupiedRadius", float(_occupiedRadius)));
    // Back faces only: they exist for every pixel the volume covers, camera inside or not.
    state->setAttributeAndModes(new osg::CullFace(osg::CullFace::FRONT));
    // dst = radiance + transmittance * dst, per band (dual-source blending, GL 3.3).
    state->setAttributeAndModes(new osg::BlendFunc(GL_ONE, GL_SRC1_COLOR));
    state->setAttributeAndModes(new osg::Depth(osg::Depth::ALWAYS, 0.0, 1.0, false));
    state->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
    state->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
}

void NebulaDrawable::setVolumeTexture(osg::ref_ptr<osg::Texture3D> volume)
{
    _texture = std::move(volume);
    getOrCreateStateSet()->setTextureAttributeAndModes(0, _texture.get());
}

void NebulaDrawable::setOptics(const EmissionAbsorption& optics)
{
    osg::StateSet* state = getOrCreateStateSet();
    auto vec3 = [](const glm::dvec3& v) { return osg::Vec3(v.x, v.y, v.z); };
    state->getOrCreateUniform("u_densityScale", osg::Uniform::FLOAT)->set(float(optics.densityScale));
    state->getOrCreateUniform("u_extinctionRatio", osg::Uniform::FLOAT_VEC3)->set(vec3(optics.extinctionRatio));
    state->getOrCreateUniform("u_dustColor", osg::Uniform::FLOAT_VEC3)->set(vec3(optics.dustColor));
    state->getOrCreateUniform("u_emissionColor", osg::Uniform::FLOAT_VEC3)->set(vec3(optics.emissionColor));
    state->getOrCreateUniform("u_emissionStrength", osg::Uniform::FLOAT)->set(float(optics.emissionStrength));
}

void NebulaDrawable::setQuality(const RayCastQuality& quality)
{
    osg::StateSet* state = getOrCreateStateSet();
    state->getOrCreateUniform("u_stepLength", osg::Uniform::FLOAT)->set(1.0f / float(quality.steps));
    state->getOrCreateUniform("u_jitterEnabled", osg::Uniform::BOOL)->set(quality.jitter);
    setJitterSeed(quality.jitterSeed);
}

void NebulaDrawable::setJitterSeed(uint32_t seed)
{
    getOrCreateStateSet()->getOrCreateUniform("u_jitterSeed", osg::Uniform::UNSIGNED_INT)->set(unsigned(seed));
}

void NebulaDrawable::drawImplementation(osg::RenderInfo& renderInfo) const
{
    osg::State& state = *renderInfo.getState();
    const osg::Matrixd textureFromEye = osg::Matrixd::inverse(state.getModelViewMatrix());
    const osg::Vec3d eyeTex = osg::Vec3d(0.0, 0.0, 0.0) * textureFromEye;
    const osg::Program::PerContextProgram* program = state.getLastAppliedProgramObject();
    if (program) {
        static const unsigned nameId = osg::Uniform::getNameID("u_cameraTex");
        const GLint location = program->getUniformLocation(nameId);
        if (location >= 0)
            state.get<osg::GLExtensions>()->glUniform3f(location, float(eyeTex.x()),
                                                        float(eyeTex.y()), float(eyeTex.z()));
    }
    osg::Geometry::drawImplementation(renderInfo);
}

}  // namespace nebula
