#include "render/volume/NebulaDrawable.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <osg/BlendFunc>
#include <osg/CullFace>
#include <osg/Depth>
#include <osg/GLExtensions>
#include <osg/Image>
#include <osg/Viewport>
#include <stdexcept>
#include <string>

#include "data/VolumeBounds.h"
#include "render/core/CameraProjection.h"
#include "render/core/GlEnums.h"
#include "render/core/ShaderLibrary.h"

namespace nebula {

namespace {

// Linear filtering, clamp to edge (what the CPU references mirror), no mipmaps.
osg::ref_ptr<osg::Texture3D> volumeTextureOf(osg::ref_ptr<osg::Image> image)
{
    osg::ref_ptr<osg::Texture3D> texture =
        image ? new osg::Texture3D(image.get()) : new osg::Texture3D;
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

TexelChannels densityEmissionChannels(const VolumeLevel& level)
{
    return {level.density.values().data(), level.emission.values().data()};
}

osg::ref_ptr<osg::Texture3D> makeVolumeTexture(const VolumeLevel& level, VolumeTextureFormat format)
{
    const int n = level.resolution();
    return makeTexture3D(n, n, n, 2,
                         interleavedTexelUpload(densityEmissionChannels(level),
                                                level.density.values().size(), format),
                         format);
}

namespace {

GLenum pixelLayout(int channels)
{
    if (channels < 2 || channels > 4) throw std::invalid_argument("3D textures: 2 to 4 channels");
    return channels == 2 ? GL_RG : channels == 3 ? GL_RGB : GL_RGBA;
}

GLenum internalFormatOf(int channels, VolumeTextureFormat format)
{
    const bool half = format == VolumeTextureFormat::Half;
    if (channels == 2) return half ? GL_RG16F : GL_RG32F;
    if (channels == 3) return half ? GL_RGB16F_ARB : GL_RGB32F_ARB;
    return half ? GL_RGBA16F_ARB : GL_RGBA32F_ARB;
}

}  // namespace

float roundedToHalf(float value)
{
    uint32_t bits;
    std::memcpy(&bits, &value, 4);
    const uint32_t magnitude = bits & 0x7fffffffu;
    // Normal halves, [2^-14, 65504): round to nearest even on the 13 mantissa bits a half drops
    // (a carry moves into the exponent, as it should). Zero, subnormals, the top of the range,
    // inf and NaN take the general path.
    if (magnitude >= 0x38800000u && magnitude < 0x477fe000u) {
        bits += 0x0fffu + ((bits >> 13) & 1u);
        bits &= ~0x1fffu;
        float rounded;
        std::memcpy(&rounded, &bits, 4);
        return rounded;
    }
    return halfBitsToFloat(floatToHalfBits(value));
}

TexelUpload interleavedTexelUpload(const TexelChannels& channels, size_t count,
                                   VolumeTextureFormat format)
{
    const size_t n = channels.size();
    TexelUpload upload;
    if (format == VolumeTextureFormat::Half) {
        upload.half.resize(count * n);
        for (size_t c = 0; c < n; ++c)
            for (size_t i = 0; i < count; ++i)
                upload.half[i * n + c] = channels[c] ? floatToHalfBits(channels[c][i]) : 0;
    } else {
        upload.full.resize(count * n);
        for (size_t c = 0; c < n; ++c)
            for (size_t i = 0; i < count; ++i)
                upload.full[i * n + c] = channels[c] ? roundedToHalf(channels[c][i]) : 0.0f;
    }
    return upload;
}

osg::ref_ptr<osg::Texture3D> makeTexture3D(int nx, int ny, int nz, int channels,
                                           const TexelUpload& texels, VolumeTextureFormat format)
{
    const GLenum layout = pixelLayout(channels);
    const GLenum type = format == VolumeTextureFormat::Half ? GL_HALF_FLOAT : GL_FLOAT;
    osg::ref_ptr<osg::Image> image = new osg::Image;
    image->allocateImage(nx, ny, nz, layout, type);
    if (texels.bytes() != image->getTotalSizeInBytes() ||
        (format == VolumeTextureFormat::Half) != !texels.half.empty())
        throw std::invalid_argument("makeTexture3D: texels do not fill the texture in its format");
    std::memcpy(image->data(), texels.data(), texels.bytes());
    image->setInternalTextureFormat(internalFormatOf(channels, format));
    // RGB rows of odd widths are not 4-byte aligned.
    image->setPacking(1);
    osg::ref_ptr<osg::Texture3D> texture = volumeTextureOf(image);
    // What later sub-loads into it (a streamed time step, TimeStepUploader) are given in.
    texture->setSourceFormat(layout);
    texture->setSourceType(type);
    return texture;
}

osg::ref_ptr<osg::Texture3D> makeEmptyTexture3D(int n, int channels, VolumeTextureFormat format)
{
    osg::ref_ptr<osg::Texture3D> texture = volumeTextureOf(nullptr);
    texture->setTextureSize(n, n, n);
    texture->setInternalFormat(internalFormatOf(channels, format));
    texture->setSourceFormat(pixelLayout(channels));
    texture->setSourceType(format == VolumeTextureFormat::Half ? GL_HALF_FLOAT : GL_FLOAT);
    return texture;
}

size_t texture3DBytes(int n, int channels, VolumeTextureFormat format)
{
    return size_t(n) * n * n * channels * (format == VolumeTextureFormat::Half ? 2 : 4);
}

std::string timeBlendDefine(bool timeBlend)
{
    return timeBlend ? "#define NEBULA_TIME_BLEND 1\n" : "";
}

NebulaDrawable::NebulaDrawable(const VolumeLevel& level, VolumeTextureFormat format,
                               const ShaderLibrary& shaders, bool timeBlend)
    : NebulaDrawable(makeVolumeTexture(level, format), nebula::occupiedRadius(level),
                     shaders.program(timeBlend ? "nebula_raycast_time_blend" : "nebula_raycast",
                                     "nebula_raycast.vert.glsl", "nebula_raycast.frag.glsl",
                                     timeBlendDefine(timeBlend)),
                     timeBlend)
{
    setOptics(EmissionAbsorption{});
}

NebulaDrawable::NebulaDrawable(const TimeStepTextures& textures, const ShaderLibrary& shaders)
    : NebulaDrawable(textures.volume, textures.occupiedRadius,
                     shaders.program("nebula_raycast", "nebula_raycast.vert.glsl",
                                     "nebula_raycast.frag.glsl", timeBlendDefine(false)),
                     false)
{
    setOptics(EmissionAbsorption{});
}

NebulaDrawable::NebulaDrawable(osg::ref_ptr<osg::Texture3D> volume, double occupiedRadius,
                               osg::ref_ptr<osg::Program> program, bool timeBlend)
    : _texture(std::move(volume)), _occupiedRadius(occupiedRadius), _timeBlend(timeBlend)
{
    setName("NebulaDrawable");
    setUseDisplayList(false);
    setUseVertexBufferObjects(true);
    buildCube();
    buildState(program);
    setQuality(RayCastQuality{});
    setViewOpacity(1.0);
}

void NebulaDrawable::buildCube()
{
    osg::ref_ptr<osg::Vec3Array> corners = new osg::Vec3Array;
    for (int i = 0; i < 8; ++i) corners->push_back(osg::Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
    setVertexArray(corners.get());
    // Two counter-clockwise (outward-facing) triangles per face.
    const GLubyte faces[] = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                             2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
    addPrimitiveSet(new osg::DrawElementsUByte(GL_TRIANGLES, 36, faces));
}

void NebulaDrawable::buildState(osg::ref_ptr<osg::Program> program)
{
    osg::StateSet* state = getOrCreateStateSet();
    state->setAttributeAndModes(program.get());
    state->setTextureAttributeAndModes(0, _texture.get());
    state->addUniform(new osg::Uniform("u_volume", int(kUnitVolume)));
    if (_timeBlend) {
        // Until setTimeSteps says otherwise: the one volume, blended with itself.
        state->setTextureAttributeAndModes(kUnitVolumeNext, _texture.get());
        state->addUniform(new osg::Uniform("u_volumeNext", int(kUnitVolumeNext)));
        state->getOrCreateUniform("u_timeBlend", osg::Uniform::FLOAT)->set(0.0f);
    }
    state->addUniform(new osg::Uniform("u_occupiedRadius", float(_occupiedRadius)));
    // Back faces only: they exist for every pixel the volume covers, camera inside or not.
    state->setAttributeAndModes(new osg::CullFace(osg::CullFace::FRONT));
    // dst = radiance + transmittance * dst, per band (dual-source blending, GL 3.3).
    state->setAttributeAndModes(new osg::BlendFunc(GL_ONE, GL_SRC1_COLOR));
    state->setAttributeAndModes(new osg::Depth(osg::Depth::ALWAYS, 0.0, 1.0, false));
    state->setRenderingHint(osg::StateSet::TRANSPARENT_BIN);
    state->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    // OSG's default state tests alpha > 0, and a ray through gas without dust (emission only,
    // transmittance 1) writes alpha 0: its light would be discarded. Found on a volume
    // reconstructed from M42's photograph, whose line emission has no dust in its columns.
    state->setMode(GL_ALPHA_TEST, osg::StateAttribute::OFF);
}

void NebulaDrawable::setVolumeTexture(osg::ref_ptr<osg::Texture3D> volume)
{
    _texture = std::move(volume);
    getOrCreateStateSet()->setTextureAttributeAndModes(0, _texture.get());
}

void NebulaDrawable::setTimeSteps(const TimeStepTextures& earlier, const TimeStepTextures& later,
                                  float blend)
{
    if (!_timeBlend)
        throw std::logic_error("setTimeSteps: drawable not compiled to blend time steps");
    if (!earlier.volume || !later.volume) throw std::invalid_argument("setTimeSteps: no volume");
    osg::StateSet* state = getOrCreateStateSet();
    setVolumeTexture(earlier.volume);
    state->setTextureAttributeAndModes(kUnitVolumeNext, later.volume.get());
    state->getOrCreateUniform("u_timeBlend", osg::Uniform::FLOAT)
        ->set(std::clamp(blend, 0.0f, 1.0f));
    _occupiedRadius = std::max(earlier.occupiedRadius, later.occupiedRadius);
    state->getOrCreateUniform("u_occupiedRadius", osg::Uniform::FLOAT)->set(float(_occupiedRadius));
}

void NebulaDrawable::setResidentTextures(const TimeStepTextures& textures, int /*resolution*/)
{
    if (_timeBlend) throw std::logic_error("setResidentTextures: the drawable blends time steps");
    if (!textures.volume) throw std::invalid_argument("setResidentTextures: no volume");
    setVolumeTexture(textures.volume);
    _occupiedRadius = textures.occupiedRadius;
    getOrCreateStateSet()
        ->getOrCreateUniform("u_occupiedRadius", osg::Uniform::FLOAT)
        ->set(float(_occupiedRadius));
}

void NebulaDrawable::setOptics(const EmissionAbsorption& optics)
{
    osg::StateSet* state = getOrCreateStateSet();
    auto vec3 = [](const glm::dvec3& v) { return osg::Vec3(v.x, v.y, v.z); };
    state->getOrCreateUniform("u_densityScale", osg::Uniform::FLOAT)
        ->set(float(optics.densityScale));
    state->getOrCreateUniform("u_extinctionRatio", osg::Uniform::FLOAT_VEC3)
        ->set(vec3(optics.extinctionRatio));
    state->getOrCreateUniform("u_dustColor", osg::Uniform::FLOAT_VEC3)->set(vec3(optics.dustColor));
    state->getOrCreateUniform("u_emissionColor", osg::Uniform::FLOAT_VEC3)
        ->set(vec3(optics.emissionColor));
    state->getOrCreateUniform("u_emissionStrength", osg::Uniform::FLOAT)
        ->set(float(optics.emissionStrength));
}

void NebulaDrawable::setViewOpacity(double k)
{
    getOrCreateStateSet()->getOrCreateUniform("u_viewOpacity", osg::Uniform::FLOAT)->set(float(k));
}

void NebulaDrawable::setQuality(const RayCastQuality& quality)
{
    osg::StateSet* state = getOrCreateStateSet();
    state->getOrCreateUniform("u_stepLength", osg::Uniform::FLOAT)
        ->set(1.0f / float(quality.steps));
    state->getOrCreateUniform("u_jitterEnabled", osg::Uniform::BOOL)->set(quality.jitter);
    setJitterSeed(quality.jitterSeed);
}

void NebulaDrawable::setJitterSeed(uint32_t seed)
{
    getOrCreateStateSet()
        ->getOrCreateUniform("u_jitterSeed", osg::Uniform::UNSIGNED_INT)
        ->set(unsigned(seed));
}

osg::Geometry* NebulaDrawable::screenTriangle() const
{
    if (!_screenTriangle) {
        // Clockwise in the window, so the caster's front-face culling keeps it.
        _screenTriangle = new osg::Geometry;
        _screenTriangle->setUseDisplayList(false);
        _screenTriangle->setUseVertexBufferObjects(false);
        osg::ref_ptr<osg::Vec3Array> corners = new osg::Vec3Array;
        corners->push_back(osg::Vec3(-1.0f, -1.0f, 0.0f));
        corners->push_back(osg::Vec3(-1.0f, 3.0f, 0.0f));
        corners->push_back(osg::Vec3(3.0f, -1.0f, 0.0f));
        _screenTriangle->setVertexArray(corners.get());
        _screenTriangle->addPrimitiveSet(new osg::DrawArrays(GL_TRIANGLES, 0, 3));
    }
    return _screenTriangle.get();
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
        // An orthographic projection (last row 0 0 0 1): every ray runs along the view
        // direction, -z of the eye, in texture space; 0 for a perspective one.
        static const unsigned orthoId = osg::Uniform::getNameID("u_orthoDirTex");
        const GLint orthoLocation = program->getUniformLocation(orthoId);
        if (orthoLocation >= 0) {
            const osg::Matrixd& projection = state.getProjectionMatrix();
            osg::Vec3d dir(0.0, 0.0, 0.0);
            if (projection(3, 3) == 1.0 && projection(2, 3) == 0.0) {
                dir = osg::Vec3d(0.0, 0.0, -1.0) * textureFromEye - eyeTex;
                dir.normalize();
            }
            state.get<osg::GLExtensions>()->glUniform3f(orthoLocation, float(dir.x()),
                                                        float(dir.y()), float(dir.z()));
        }
        // Non-planar projections (render/core/CameraProjection.h): every pixel's ray comes from
        // the projection, so the whole viewport is drawn (the ray misses of the box are
        // discarded per pixel, as they are for the cube's own pixels).
        if (applyProjectionUniforms(renderInfo, program).kind != ProjectionKind::Planar) {
            static const unsigned dirId = osg::Uniform::getNameID("u_texFromEyeDir");
            const GLint dirLocation = program->getUniformLocation(dirId);
            if (dirLocation >= 0) {
                // Row-vector OSG matrix handed over as GL's column-major: the 3x3 linear part.
                GLfloat m[9];
                for (int row = 0; row < 3; ++row)
                    for (int col = 0; col < 3; ++col)
                        m[row * 3 + col] = GLfloat(textureFromEye(row, col));
                state.get<osg::GLExtensions>()->glUniformMatrix3fv(dirLocation, 1, GL_FALSE, m);
            }
            // Only the pixels whose rays can meet the cube's circumsphere are shaded (under a
            // scissor): a full-viewport pass per nebula would cost every nebula the whole frame.
            const osg::Matrixd& eyeFromTexture = state.getModelViewMatrix();
            const osg::Vec3d centre = osg::Vec3d(0.5, 0.5, 0.5) * eyeFromTexture;
            double radius = 0.0;
            for (int i = 0; i < 8; ++i)
                radius = std::max(
                    radius,
                    (osg::Vec3d(i & 1, (i >> 1) & 1, (i >> 2) & 1) * eyeFromTexture - centre)
                        .length());
            const osg::Viewport* vp = state.getCurrentViewport();
            const int w = vp ? int(vp->width()) : 1, h = vp ? int(vp->height()) : 1;
            const std::optional<WindowRect> bounds =
                windowBoundsOfSphere(currentProjection(renderInfo),
                                     glm::dvec3(centre.x(), centre.y(), centre.z()), radius, w, h);
            if (!bounds) return;
            const int x0 = int(std::floor(bounds->x0)), y0 = int(std::floor(bounds->y0));
            const int x1 = int(std::ceil(bounds->x1)), y1 = int(std::ceil(bounds->y1));
            if (x1 <= x0 || y1 <= y0) return;
            glScissor(GLint(vp ? vp->x() : 0) + x0, GLint(vp ? vp->y() : 0) + y0, x1 - x0, y1 - y0);
            glEnable(GL_SCISSOR_TEST);
            screenTriangle()->drawImplementation(renderInfo);
            glDisable(GL_SCISSOR_TEST);
            return;
        }
    }
    osg::Geometry::drawImplementation(renderInfo);
}

}  // namespace nebula
