#pragma once
// Multiple scattering of one reflection/emission nebula (`multiple_scattering = true`): the
// transport solve of physics/diffuse_light.h on a coarse grid, held as two small 3D textures
// (fluence per band, mean flow) that every reflection drawable of the nebula samples (main,
// deferred/coarse, impostor: a volume, so any view and projection sees the same light).
// docs/optics.md says what is computed and how it compares with the path tracer.
//
// The solve is per star at unit luminosity (the transport is linear in each star's light per
// band): a change of luminosity or temperature recombines the fields and re-uploads 2 x 32^3
// texels at once; dust or a moved star needs a new solve (IlluminationUpdater, background).
//
// Grid: kDiffuseLightResolution^3 (or the finest level's, if smaller), its source (the stars'
// first scattering) from the pyramid level of twice that resolution, swept for the stars.

#include <memory>
#include <osg/Texture3D>
#include <osg/observer_ptr>
#include <vector>

#include "physics/diffuse_light.h"
#include "physics/reflection_optics.h"
#include "render/core/SceneGraphBuilder.h"

namespace nebula {

class ReflectionNebulaDrawable;

constexpr int kDiffuseLightResolution = 32;

// The solve's fields of a nebula, one per star at unit luminosity in every band.
struct DiffuseLightFields {
    std::vector<DiffuseLightField> perStar;
};

// The level a solve reads its source from: the pyramid's level of twice the grid (or the
// finest), and the grid's resolution for it.
const VolumeLevel& diffuseLightSourceLevel(const NebulaVolume& volume);
int diffuseLightResolution(const VolumeLevel& source);

// Sweeps the stars through `source` and solves, per star; any thread.
DiffuseLightFields solveNebulaDiffuseLight(const VolumeLevel& source,
                                           const ReflectionEmissionOptics& optics,
                                           const std::vector<IlluminatingStar>& stars,
                                           double sizePc, int threads = 0);

// The fields combined for the stars' luminosities (no fields: n = 0, no diffuse light): fluence =
// sum_s Phi_s,b phi_s,b, flow from the summed V-band flux.
DiffuseLightField combineDiffuseLight(const DiffuseLightFields& fields,
                                      const std::vector<IlluminatingStar>& stars);

class MultipleScattering {
public:
    MultipleScattering(const VolumeLevel& source, DiffuseLightFields fields,
                       const std::vector<IlluminatingStar>& stars);

    const VolumeLevel& source() const { return _source; }
    // New fields (new dust, stars moved, or another time step whose source is `source`).
    void setFields(DiffuseLightFields fields, const std::vector<IlluminatingStar>& stars);
    void setSource(VolumeLevel source, DiffuseLightFields fields,
                   const std::vector<IlluminatingStar>& stars);
    // Luminosities or temperatures changed, positions not: at once.
    void setLuminosities(const std::vector<IlluminatingStar>& stars);

    // Binds the textures to a drawable of this nebula now and on every later change.
    void attach(ReflectionNebulaDrawable& drawable);

private:
    VolumeLevel _source;
    DiffuseLightFields _fields;
    osg::ref_ptr<osg::Texture3D> _fluence, _flow;
    std::vector<osg::observer_ptr<ReflectionNebulaDrawable>> _drawables;
};

// Solves for every reflection/emission nebula whose settings ask for multiple scattering and
// binds the result to its drawable (kept in NebulaNode::multipleScattering, which
// setMediumOf binds to the nebula's other drawables). Returns the number of nebulae.
int attachMultipleScattering(BuiltScene& built, const Scene& scene);

}  // namespace nebula
