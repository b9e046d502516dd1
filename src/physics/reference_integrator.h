#pragma once
// Double-precision CPU ray integrator: the same image the GL ray caster makes, computed without
// GL, to test it against. Same camera model, same ray-box entry, same segment rule and jitter;
// what differs is precision (double vs float) and that it can take many more steps.

#include <cstdint>
#include <functional>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "physics/emission_absorption.h"

namespace nebula {

// Samples the volume at texture coordinates uvw in [0,1]^3 (voxel centres at (i+0.5)/n,
// clamp-to-edge, trilinear: OpenGL's GL_LINEAR on a 3D texture).
using VolumeSampleFunction = std::function<VoxelSample(const glm::dvec3& uvw)>;

struct ReferenceVolume {
    VolumeSampleFunction sample;
    glm::dmat4 worldFromTexture{1.0};  // maps the unit cube [0,1]^3 into world space (pc)
    EmissionAbsorption optics;
};

struct PinholeCamera {
    glm::dvec3 eye{0.0};
    glm::dvec3 forward{0.0, 0.0, -1.0};  // unit
    glm::dvec3 up{0.0, 1.0, 0.0};        // unit, orthogonal to forward
    double fovYDegrees = 50.0;
    int width = 256;
    int height = 256;
};

struct IntegratorOptions {
    int stepsPerUnit = 128;  // segments per cube edge (texture space), as the GL caster
    bool jitter = false;     // per-pixel start offset; false: offset 0.5
    uint32_t jitterSeed = 0;
    bool earlyTermination = true;
};

struct HdrImage {
    int width = 0;
    int height = 0;
    std::vector<float> rgba;  // top row first; alpha = 1 - mean transmittance
    glm::dvec3 pixel(int x, int row) const;
};

// Unit direction of the ray through the centre of GL pixel (x, yFromBottom).
glm::dvec3 pixelRayDirection(const PinholeCamera& camera, double x, double yFromBottom);

// Radiance and transmittance along one world-space ray through one volume.
struct RayResult {
    glm::dvec3 radiance{0.0};
    glm::dvec3 transmittance{1.0};
};
RayResult integrateRay(const ReferenceVolume& volume, const glm::dvec3& origin,
                       const glm::dvec3& unitDir, double jitter, const IntegratorOptions& options);

// The order in which volumes whose unit cubes `worldFromTexture` places are composited: back to
// front by the depth of each cube's centre along camera.forward, as OSG's depth-sorted
// transparent bin orders the nebula drawables; stable, so equal depths keep the caller's order.
// Both CPU references (renderReference, renderReflectionReference) use it.
std::vector<size_t> backToFrontOrder(const std::vector<glm::dmat4>& worldFromTexture,
                                     const PinholeCamera& camera);

// Renders volumes over a black background. Volumes are composited back to front by the depth of
// their centres along camera.forward, as OSG's depth-sorted bin orders them. Threaded over rows.
HdrImage renderReference(const std::vector<ReferenceVolume>& volumes, const PinholeCamera& camera,
                         const IntegratorOptions& options);

}  // namespace nebula
