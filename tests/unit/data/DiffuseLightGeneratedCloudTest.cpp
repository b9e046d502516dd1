// Multiple scattering of the generator's own clouds (data/NebulaGenerator.h: turbulent fBm,
// a cavity and a swept-up shell) by the transport solve, against the path tracer: the
// heterogeneous case of docs/optics.md, with the star in the cavity as the generator means it.
// In the data tier because the generator lives here (physics cannot see it).

#include <gtest/gtest.h>

#include "../physics/diffuse_light_comparison.h"
#include "data/NebulaGenerator.h"

namespace nebula::test {
namespace {

TEST(DiffuseLightGeneratedCloud, MultipleOverSingleScatteringMatchesThePathTracer)
{
    GeneratorParams params;
    params.seed = 11;
    params.resolution = 64;
    const NebulaVolume volume = generateNebula(params);
    Cloud cloud;
    cloud.n = volume.finest().resolution();
    cloud.rho = volume.finest().density.values();
    ReflectionEmissionOptics optics;
    optics.albedo = 0.6;
    optics.g = glm::dvec3(0.6);
    optics.densityScale = 5.0;
    IlluminatingStar star;
    star.positionTex = glm::dvec3(0.5);
    star.luminosityRgb = glm::dvec3(1.0);
    const Comparison c = compare(cloud, optics, star, 32, 0.5, 32, 256);
    // The bound for the whole disc; measured 1.379 against 1.373, +0.4 % (docs/optics.md).
    EXPECT_NEAR(c.discSolve / c.discTruth, 1.0, 0.10);
    EXPECT_GE(c.minMultiple, 0.0);
}

}  // namespace
}  // namespace nebula::test
