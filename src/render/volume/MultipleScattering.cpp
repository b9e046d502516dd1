#include "render/volume/MultipleScattering.h"

#include <stdexcept>

#include "render/volume/ReflectionMedium.h"
#include "render/volume/ReflectionNebulaDrawable.h"
#include "scene/NebulaOptics.h"

namespace nebula {

const VolumeLevel& diffuseLightSourceLevel(const NebulaVolume& volume)
{
    return volume.levelAtMost(2 * kDiffuseLightResolution);
}

int diffuseLightResolution(const VolumeLevel& source)
{
    return std::min(kDiffuseLightResolution, source.resolution());
}

DiffuseLightFields solveNebulaDiffuseLight(const VolumeLevel& source,
                                           const ReflectionEmissionOptics& optics,
                                           const std::vector<IlluminatingStar>& stars,
                                           double sizePc, int threads)
{
    std::vector<IlluminatingStar> unit = stars;
    for (IlluminatingStar& star : unit) star.luminosityRgb = glm::dvec3(1.0);
    const std::vector<StarTransmittanceField> light = sweepStars(source, unit, optics, threads);
    const GridF& d = source.density;
    const DensityGridView density{d.nx(), d.ny(), d.nz(), d.values().data()};
    DiffuseLightOptions options;
    options.threads = threads;
    DiffuseLightFields fields;
    for (size_t s = 0; s < unit.size(); ++s) {
        const DiffuseLightMedium medium = makeDiffuseLightMedium(
            density, {light[s]}, {unit[s]}, optics, sizePc, diffuseLightResolution(source));
        fields.perStar.push_back(solveDiffuseLight(medium, options));
    }
    return fields;
}

DiffuseLightField combineDiffuseLight(const DiffuseLightFields& fields,
                                      const std::vector<IlluminatingStar>& stars)
{
    // No fields at all: no solve (yet, or multiple scattering switched off), no diffuse light.
    DiffuseLightField out;
    if (fields.perStar.empty()) return out;
    if (fields.perStar.size() != stars.size())
        throw std::invalid_argument("combineDiffuseLight: one field per star expected");
    out.n = fields.perStar.front().n;
    const size_t voxels = size_t(out.n) * out.n * out.n;
    for (auto* m : {&out.fluence, &out.flux, &out.momentDiagonal, &out.momentOffDiagonal})
        m->assign(voxels, glm::vec3(0.0f));
    // The moments are linear in each star's light: fluence per band, the V-band moments by
    // the V luminosity.
    for (size_t s = 0; s < stars.size(); ++s) {
        const DiffuseLightField& f = fields.perStar[s];
        const glm::vec3 luminosity(stars[s].luminosityRgb);
        for (size_t v = 0; v < voxels; ++v) {
            out.fluence[v] += luminosity * f.fluence[v];
            out.flux[v] += luminosity.y * f.flux[v];
            out.momentDiagonal[v] += luminosity.y * f.momentDiagonal[v];
            out.momentOffDiagonal[v] += luminosity.y * f.momentOffDiagonal[v];
        }
        out.orders = std::max(out.orders, f.orders);
    }
    return out;
}

namespace {

// Float: the fluence spans many decades from the star outward, and the grid is small
// (32^3 x 16 B a texture).
osg::ref_ptr<osg::Texture3D> lobeTexture(int n, const std::vector<DiffuseLobe>& lobes, bool flow)
{
    TexelUpload texels;
    texels.full.resize(lobes.size() * 4);
    for (size_t i = 0; i < lobes.size(); ++i) {
        const glm::vec3 v = flow ? lobes[i].flow : lobes[i].fluence;
        texels.full[4 * i] = v.x;
        texels.full[4 * i + 1] = v.y;
        texels.full[4 * i + 2] = v.z;
        texels.full[4 * i + 3] = flow ? 0.0f : lobes[i].k2;
    }
    return makeTexture3D(n, n, n, 4, texels, VolumeTextureFormat::Float);
}

}  // namespace

MultipleScattering::MultipleScattering(const VolumeLevel& source, DiffuseLightFields fields,
                                       const std::vector<IlluminatingStar>& stars)
    : _source(source)
{
    setFields(std::move(fields), stars);
}

void MultipleScattering::setFields(DiffuseLightFields fields,
                                   const std::vector<IlluminatingStar>& stars)
{
    _fields = std::move(fields);
    setLuminosities(stars);
}

void MultipleScattering::setSource(VolumeLevel source, DiffuseLightFields fields,
                                   const std::vector<IlluminatingStar>& stars)
{
    _source = std::move(source);
    setFields(std::move(fields), stars);
}

void MultipleScattering::setLuminosities(const std::vector<IlluminatingStar>& stars)
{
    const DiffuseLightField combined = combineDiffuseLight(_fields, stars);
    if (combined.n <= 0) {
        _fluence = _flow = nullptr;
    } else {
        const std::vector<DiffuseLobe> lobes = diffuseLobes(combined);
        _fluence = lobeTexture(combined.n, lobes, false);
        _flow = lobeTexture(combined.n, lobes, true);
    }
    for (const auto& drawable : _drawables)
        if (osg::ref_ptr<ReflectionNebulaDrawable> d; drawable.lock(d))
            d->setDiffuseLight(_fluence.get(), _flow.get());
}

void MultipleScattering::attach(ReflectionNebulaDrawable& drawable)
{
    for (const auto& known : _drawables)
        if (known.get() == &drawable) {
            drawable.setDiffuseLight(_fluence.get(), _flow.get());
            return;
        }
    _drawables.emplace_back(&drawable);
    drawable.setDiffuseLight(_fluence.get(), _flow.get());
}

int attachMultipleScattering(BuiltScene& built, const Scene& scene)
{
    int attached = 0;
    for (size_t i = 0; i < built.nebulae.size() && i < scene.nebulae.size(); ++i) {
        const NebulaSettings& settings = scene.nebulae[i];
        NebulaNode& node = built.nebulae[i];
        auto* main = dynamic_cast<ReflectionNebulaDrawable*>(node.drawable.get());
        if (!main || !settings.dust.multipleScattering) continue;
        const std::vector<IlluminatingStar> stars = illuminatingStars(settings);
        const VolumeLevel& source = diffuseLightSourceLevel(*node.volume);
        node.multipleScattering = std::make_shared<MultipleScattering>(
            source,
            solveNebulaDiffuseLight(source, reflectionOptics(settings), stars, settings.sizePc),
            stars);
        node.multipleScattering->attach(*main);
        ++attached;
    }
    return attached;
}

}  // namespace nebula
