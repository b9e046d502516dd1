#pragma once
// The forward model of photo reconstruction (PhotoReconstruction.h): a nebula level rendered
// with the project's own reflection/emission optics (physics/reflection_optics.h) by its CPU
// mirror (physics/reflection_integrator.h integrateReflectionRay), seen from far away.
//
// Orthographic: the nebulae a photograph shows are hundreds of parsecs away and a few parsecs
// across, so the rays through one nebula are parallel to a few 1e-2 rad (M42: 7 pc at 412 pc,
// 0.5 degrees; NGC 7000: 28 pc at 795 pc, 2 degrees). What remains of perspective, the invented
// depth seen larger near the viewer (1.5 px at 128^2 on NGC 7000), the reconstruction takes out
// by warping its result (data/PerspectiveWarp.h). The view is along -v, v = (sin phi, 0, cos phi)
// the direction toward the viewer (phi = 0: the viewer on the +z side looking along -z, the
// photograph's view); the image plane's right is (cos phi, 0, -sin phi), its up +y. Pixel (i, j)
// (row 0 the top) has its ray through the plane point centre + (x - 1/2) right + (y - 1/2) up, x =
// (i + 1/2)/W * extent + (1 - extent)/2, y = 1 - ((j + 1/2)/H * extent + (1 - extent)/2): at phi =
// 0 and extent 1 the ray of pixel (i, j) passes through cube texture coordinates x = (i + 1/2)/W,
// y = 1 - (j + 1/2)/H, the convention of ReconstructionInput. The star light is swept from the
// level's own density (star_transmittance.h computeStarTransmittance), as the renderer does when
// it loads a nebula.

#include <glm/vec3.hpp>
#include <vector>

#include "data/NebulaVolume.h"
#include "physics/reflection_integrator.h"

namespace nebula {

struct OrthographicView {
    double azimuthRad = 0.0;  // phi above, about the cube's vertical (y) axis through its centre
    int width = 32, height = 32;
    double extent = 1.0;  // the image's side in cube edges (sqrt 2 holds the whole cube at 45 deg)
};

struct ForwardModel {
    ReflectionEmissionOptics optics;
    std::vector<IlluminatingStar> stars;  // texture space, at most kMaxIlluminatingStars
    double sizePc = 1.0;
    ReflectionTables tables;  // must match optics (albedo, R_V): the integrator checks
    int stepsPerUnit = 128;   // segments per cube edge, as the GL caster's default
};

// Linear RGB radiance per pixel, row 0 the top (width * height values).
std::vector<glm::dvec3> renderOrthographic(const VolumeLevel& level, const ForwardModel& model,
                                           const OrthographicView& view);

// Per band: sum |a - b| / sum |b| over the pixels (0 where b is all zero); the sizes must agree.
glm::dvec3 relativeL1PerBand(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b);

}  // namespace nebula
