#include "render/sky/StarField.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>
#include <osg/BlendFunc>
#include <osg/Depth>
#include <osg/GLExtensions>
#include <osg/Point>
#include <osg/PointSprite>
#include <stdexcept>
#include <string>

#include "physics/star_sprite.h"
#include "render/core/CameraProjection.h"
#include "render/core/GlEnums.h"
#include "render/core/ShaderLibrary.h"

namespace nebula {

SplitPosition splitPosition(const glm::dvec3& p)
{
    // Through volatile: Debian's GCC 12 at -O2 vectorises x and y and folds
    // double(float(v)) - v to 0 (the low parts came out 0 for x and y, kept for z; seen in
    // the object code), which put the 1e-5 pc camera back on a 3.8e-6 pc grid.
    volatile float high[3] = {float(p.x), float(p.y), float(p.z)};
    osg::Vec3 split[2];
    for (int i = 0; i < 3; ++i) {
        const float h = high[i];
        split[0][i] = h;
        split[1][i] = float(p[i] - double(h));
    }
    return {split[0], split[1]};
}

namespace {

// Stars come after OSG's depth-sorted transparent bin (number 10), where the nebulae are: they
// carry their own transmittance, so they are added on top, never blended under a nebula.
constexpr int kStarRenderBin = 20;

}  // namespace

osg::ref_ptr<osg::Program> starSpriteProgram(const ShaderLibrary& shaders)
{
    return shaders.program("star_sprite", "star_sprite.vert.glsl", "star_sprite.frag.glsl");
}

StarField::StarField(const std::vector<StarSprite>& stars, const glm::dvec3& originPc,
                     const ShaderLibrary& shaders)
    : StarField(stars, originPc, starSpriteProgram(shaders))
{
}

void StarField::setStar(size_t index, const StarSprite& star)
{
    auto* positions = dynamic_cast<osg::Vec3Array*>(getVertexArray());
    auto* colours = dynamic_cast<osg::Vec3Array*>(getColorArray());
    auto* magnitudeAndLow = dynamic_cast<osg::Vec4Array*>(getTexCoordArray(0));
    if (!positions || !colours || !magnitudeAndLow || index >= positions->size())
        throw std::out_of_range("StarField::setStar: no star " + std::to_string(index));
    const SplitPosition split = splitPosition(star.positionPc - _origin);
    (*positions)[index] = split.high;
    (*colours)[index] = osg::Vec3(float(star.colour.x), float(star.colour.y), float(star.colour.z));
    (*magnitudeAndLow)[index] =
        osg::Vec4(float(star.absMag), split.low.x(), split.low.y(), split.low.z());
    positions->dirty();
    colours->dirty();
    magnitudeAndLow->dirty();
}

StarField::StarField(const std::vector<StarSprite>& stars, const glm::dvec3& originPc,
                     osg::ref_ptr<osg::Program> program)
    : _origin(originPc), _count(unsigned(stars.size()))
{
    setName("StarField");
    setUseDisplayList(false);
    setUseVertexBufferObjects(true);
    // The sprites' extent is in pixels, not in the bound; never cull the field as a whole.
    setCullingActive(false);

    osg::ref_ptr<osg::Vec3Array> positions = new osg::Vec3Array;
    osg::ref_ptr<osg::Vec3Array> colours = new osg::Vec3Array;
    // x: absolute V magnitude; yzw: the low part of the position. One texture-coordinate array
    // (as before this held the magnitude alone): a second array would stay enabled in GL's
    // client state for drawables after the field that know nothing of it.
    osg::ref_ptr<osg::Vec4Array> magnitudeAndLow = new osg::Vec4Array;
    if (std::any_of(stars.begin(), stars.end(),
                    [](const StarSprite& s) { return std::isfinite(s.cutMag); })) {
        _cutMags.reserve(stars.size());
        for (const StarSprite& s : stars) _cutMags.push_back(s.cutMag);
        if (!std::is_sorted(_cutMags.begin(), _cutMags.end()))
            throw std::invalid_argument("StarField: stars must come sorted by cutMag");
    }
    positions->reserve(stars.size());
    colours->reserve(stars.size());
    magnitudeAndLow->reserve(stars.size());
    for (const StarSprite& star : stars) {
        const SplitPosition split = splitPosition(star.positionPc - _origin);
        positions->push_back(split.high);
        colours->push_back(
            osg::Vec3(float(star.colour.x), float(star.colour.y), float(star.colour.z)));
        magnitudeAndLow->push_back(
            osg::Vec4(float(star.absMag), split.low.x(), split.low.y(), split.low.z()));
    }
    setVertexArray(positions.get());
    setColorArray(colours.get(), osg::Array::BIND_PER_VERTEX);
    setTexCoordArray(0, magnitudeAndLow.get(), osg::Array::BIND_PER_VERTEX);
    addPrimitiveSet(new osg::DrawArrays(GL_POINTS, 0, GLsizei(stars.size())));

    osg::StateSet* state = getOrCreateStateSet();
    state->setAttributeAndModes(program.get());
    state->setMode(GL_VERTEX_PROGRAM_POINT_SIZE, osg::StateAttribute::ON);
    state->setTextureAttributeAndModes(0, new osg::PointSprite, osg::StateAttribute::ON);
    state->setAttribute(new osg::Point(1.0f));
    state->setAttributeAndModes(new osg::BlendFunc(GL_ONE, GL_ONE));
    state->setAttributeAndModes(new osg::Depth(osg::Depth::ALWAYS, 0.0, 1.0, false));
    state->setMode(GL_DEPTH_TEST, osg::StateAttribute::OFF);
    state->setMode(GL_LIGHTING, osg::StateAttribute::OFF);
    state->setRenderBinDetails(kStarRenderBin, "RenderBin");
    for (int i = 0; i < kMaxNebulae; ++i)
        state->addUniform(new osg::Uniform(("u_nebulaVolume" + std::to_string(i)).c_str(), i));
}

void StarField::setBrightness(double stops) { _brightness = stops; }

void StarField::setCutLimit(double limit)
{
    const unsigned drawn =
        _cutMags.empty() ? _count
                         : unsigned(std::upper_bound(_cutMags.begin(), _cutMags.end(), limit) -
                                    _cutMags.begin());
    static_cast<osg::DrawArrays*>(getPrimitiveSet(0))->setCount(GLsizei(drawn));
}

unsigned StarField::drawnStarCount() const
{
    return unsigned(static_cast<const osg::DrawArrays*>(getPrimitiveSet(0))->getCount());
}

void StarField::setNebulae(std::vector<StarFieldNebula> nebulae) { _nebulae = std::move(nebulae); }

void StarField::setNebulaVolume(size_t index, osg::ref_ptr<osg::Texture3D> volume)
{
    if (index >= _nebulae.size())
        throw std::out_of_range("StarField::setNebulaVolume: no such nebula");
    _nebulae[index].volume = std::move(volume);
}

void StarField::setNebulaExtinction(size_t index, double densityScale, const glm::dvec3& ratio)
{
    if (index >= _nebulae.size())
        throw std::out_of_range("StarField::setNebulaExtinction: no such nebula");
    _nebulae[index].densityScale = densityScale;
    _nebulae[index].extinctionRatio = ratio;
}

void StarField::drawImplementation(osg::RenderInfo& renderInfo) const
{
    osg::State& state = *renderInfo.getState();
    const osg::Program::PerContextProgram* program = state.getLastAppliedProgramObject();
    if (!program) return;
    osg::GLExtensions* gl = state.get<osg::GLExtensions>();
    const GLuint handle = program->getHandle();
    auto location = [&](const std::string& name) {
        return gl->glGetUniformLocation(handle, name.c_str());
    };

    // Camera in the field's frame, in double: the model-view matrix holds world -> eye with the
    // field's translation; its inverse maps the eye back exactly enough for pc-scale distances.
    const osg::Matrixd localFromEye = osg::Matrixd::inverse(state.getModelViewMatrix());
    const osg::Vec3d eye = osg::Vec3d(0.0, 0.0, 0.0) * localFromEye;
    const glm::dvec3 eyeLocal(eye.x(), eye.y(), eye.z());
    const glm::dvec3 eyeWorld = eyeLocal + _origin;
    const SplitPosition eyeSplit = splitPosition(eyeLocal);
    gl->glUniform3f(location("u_cameraHigh"), eyeSplit.high.x(), eyeSplit.high.y(),
                    eyeSplit.high.z());
    gl->glUniform3f(location("u_cameraLow"), eyeSplit.low.x(), eyeSplit.low.y(), eyeSplit.low.z());
    // The model-view's rotation alone (eye = R (local - eyeLocal)): the translation, up to
    // hundreds of pc, never reaches float.
    const osg::Matrixd& modelView = state.getModelViewMatrix();
    GLfloat rotation[9];
    for (int column = 0; column < 3; ++column)
        for (int row = 0; row < 3; ++row)
            rotation[column * 3 + row] = GLfloat(modelView(column, row));
    gl->glUniformMatrix3fv(location("u_eyeFromLocalRotation"), 1, GL_FALSE, rotation);
    const osg::Viewport* viewport = state.getCurrentViewport();
    if (viewport)
        gl->glUniform4f(location("u_viewport"), float(viewport->x()), float(viewport->y()),
                        float(viewport->width()), float(viewport->height()));
    gl->glUniform1f(location("u_fluxFactor"), float(std::exp2(_brightness) * kStarFluxScale));
    gl->glUniform1i(location("u_bloom"), _bloom ? 1 : 0);
    // No limit as a finite float the comparison never meets (an infinite uniform is not
    // portable GLSL).
    gl->glUniform1f(location("u_magLimit"), std::isfinite(_magLimit)
                                                ? float(_magLimit)
                                                : std::numeric_limits<float>::max());

    // A star octree's node draws with its octree's shared field's nebulae (useNebulaeOf).
    const StarField& source = _nebulaSource ? *_nebulaSource : *this;
    const std::vector<StarFieldNebula>& nebulae = source._nebulae;
    const double viewOpacity = source._viewOpacity;
    const std::vector<size_t> chosen = nearestNebulae(nebulae, eyeWorld, kMaxNebulae);
    const int count = int(chosen.size());
    gl->glUniform1i(location("u_nebulaCount"), count);
    const glm::dmat4 worldFromLocal = glm::translate(glm::dmat4(1.0), _origin);
    for (int i = 0; i < count; ++i) {
        const StarFieldNebula& n = nebulae[chosen[size_t(i)]];
        const glm::dmat4 textureFromWorld = glm::inverse(n.worldFromTexture);
        const glm::mat4 texFromLocal(textureFromWorld * worldFromLocal);
        const glm::dvec3 cameraTex(textureFromWorld * glm::dvec4(eyeWorld, 1.0));
        const std::string index = "[" + std::to_string(i) + "]";
        gl->glUniformMatrix4fv(location("u_texFromLocal" + index), 1, GL_FALSE,
                               &texFromLocal[0][0]);
        gl->glUniform3f(location("u_cameraTex" + index), float(cameraTex.x), float(cameraTex.y),
                        float(cameraTex.z));
        gl->glUniform1f(location("u_densityScale" + index), float(viewOpacity * n.densityScale));
        gl->glUniform3f(location("u_extinctionRatio" + index), float(n.extinctionRatio.x),
                        float(n.extinctionRatio.y), float(n.extinctionRatio.z));
        state.applyTextureAttribute(unsigned(i), n.volume.get());
    }
    const ImmersiveProjection projection = applyProjectionUniforms(renderInfo, program);
    const GLint seamPass = location("u_seamPass");
    if (seamPass >= 0) gl->glUniform1i(seamPass, 0);
    osg::Geometry::drawImplementation(renderInfo);
    if (projection.kind == ProjectionKind::Equirectangular && seamPass >= 0) {
        // A sprite that crosses the left or right edge is drawn again one image width over, so
        // its light wraps around the seam (all other stars leave this pass before their
        // transmittance march).
        gl->glUniform1i(seamPass, 1);
        osg::Geometry::drawImplementation(renderInfo);
    }
}

std::vector<size_t> nearestNebulae(const std::vector<StarFieldNebula>& nebulae,
                                   const glm::dvec3& eyeWorld, size_t count)
{
    std::vector<std::pair<double, size_t>> byDistance;
    for (size_t i = 0; i < nebulae.size(); ++i) {
        const StarFieldNebula& n = nebulae[i];
        if (!n.volume) continue;
        const glm::dvec3 centre(n.worldFromTexture * glm::dvec4(0.5, 0.5, 0.5, 1.0));
        const glm::dvec3 corner(n.worldFromTexture * glm::dvec4(0.0, 0.0, 0.0, 1.0));
        const double radius = glm::length(corner - centre);
        byDistance.emplace_back(std::max(0.0, glm::length(eyeWorld - centre) - radius), i);
    }
    std::stable_sort(byDistance.begin(), byDistance.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<size_t> chosen;
    for (size_t k = 0; k < std::min(count, byDistance.size()); ++k)
        chosen.push_back(byDistance[k].second);
    return chosen;
}

osg::ref_ptr<osg::MatrixTransform> makeStarFieldNode(StarField* field)
{
    const glm::dvec3& o = field->origin();
    osg::ref_ptr<osg::MatrixTransform> node =
        new osg::MatrixTransform(osg::Matrixd::translate(o.x, o.y, o.z));
    node->setName("StarField");
    node->addChild(field);
    return node;
}

}  // namespace nebula
