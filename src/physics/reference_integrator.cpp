#include "physics/reference_integrator.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec4.hpp>
#include <numeric>
#include <thread>

#include "physics/compositing.h"
#include "physics/parallel.h"
#include "physics/ray_box.h"

namespace nebula {

glm::dvec3 HdrImage::pixel(int x, int row) const
{
    const size_t i = 4 * (static_cast<size_t>(row) * width + x);
    return {rgba[i], rgba[i + 1], rgba[i + 2]};
}

glm::dvec3 pixelRayDirection(const PinholeCamera& camera, double x, double yFromBottom)
{
    // Same basis as a gluLookAt view matrix, so GL and CPU agree on which way is right.
    const glm::dvec3 right = glm::normalize(glm::cross(camera.forward, camera.up));
    const glm::dvec3 trueUp = glm::cross(right, camera.forward);
    const double aspect = static_cast<double>(camera.width) / camera.height;
    const double tanHalf = std::tan(glm::radians(camera.fovYDegrees) / 2.0);
    const double ndcX = 2.0 * x / camera.width - 1.0;
    const double ndcY = 2.0 * yFromBottom / camera.height - 1.0;
    return glm::normalize(camera.forward + right * (ndcX * tanHalf * aspect) +
                          trueUp * (ndcY * tanHalf));
}

RayResult integrateRay(const ReferenceVolume& volume, const glm::dvec3& origin,
                       const glm::dvec3& unitDir, double jitter, const IntegratorOptions& options)
{
    // March in texture space: optical depths (densityScale) are defined per cube edge there,
    // so a stretched or rotated box changes the path length in texture units, not the optics.
    const glm::dmat4 textureFromWorld = glm::inverse(volume.worldFromTexture);
    const glm::dvec4 o4 = textureFromWorld * glm::dvec4(origin, 1.0);
    const glm::dvec3 o = glm::dvec3(o4) / o4.w;
    const glm::dvec3 dir = glm::normalize(glm::dvec3(textureFromWorld * glm::dvec4(unitDir, 0.0)));

    RayResult result;
    const RaySpan span = intersectRayBox(o, dir, glm::dvec3(0.0), glm::dvec3(1.0));
    if (!span.hit) return result;

    // Fixed steps anchored at the entry point, the last one shortened to end exactly at the
    // exit, one sample per segment at fraction `jitter` of it (0.5: midpoint rule).
    const double step = 1.0 / options.stepsPerUnit;
    RadianceAccumulator acc;
    for (long k = 0;; ++k) {
        const double a = span.tEnter + k * step;
        if (a >= span.tExit) break;
        const double length = std::min(step, span.tExit - a);
        const VoxelSample s = volume.sample(o + dir * (a + jitter * length));
        acc.addSegment(source(volume.optics, s), extinction(volume.optics, s), length);
        if (options.earlyTermination && acc.opaque(kEarlyTerminationTransmittance)) break;
    }
    result.radiance = acc.radiance;
    result.transmittance = acc.transmittance;
    return result;
}

std::vector<size_t> backToFrontOrder(const std::vector<glm::dmat4>& worldFromTexture,
                                     const PinholeCamera& camera)
{
    std::vector<size_t> order(worldFromTexture.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::vector<double> depth(worldFromTexture.size());
    for (size_t i = 0; i < worldFromTexture.size(); ++i) {
        const glm::dvec4 c = worldFromTexture[i] * glm::dvec4(0.5, 0.5, 0.5, 1.0);
        depth[i] = glm::dot(glm::dvec3(c) / c.w - camera.eye, camera.forward);
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return depth[a] > depth[b]; });
    return order;
}

HdrImage renderReference(const std::vector<ReferenceVolume>& volumes, const PinholeCamera& camera,
                         const IntegratorOptions& options)
{
    HdrImage image;
    image.width = camera.width;
    image.height = camera.height;
    image.rgba.assign(4 * static_cast<size_t>(camera.width) * camera.height, 0.0f);

    std::vector<glm::dmat4> worldFromTexture;
    for (const ReferenceVolume& v : volumes) worldFromTexture.push_back(v.worldFromTexture);
    const std::vector<size_t> order = backToFrontOrder(worldFromTexture, camera);

    auto renderRow = [&](int row) {
        const int yGL = camera.height - 1 - row;  // GL images start bottom-left
        for (int x = 0; x < camera.width; ++x) {
            const glm::dvec3 dir = pixelRayDirection(camera, x + 0.5, yGL + 0.5);
            const double u = options.jitter
                                 ? pixelJitter(static_cast<uint32_t>(x), static_cast<uint32_t>(yGL),
                                               options.jitterSeed)
                                 : 0.5;
            glm::dvec3 colour(0.0);
            glm::dvec3 transmittance(1.0);
            for (size_t i : order) {
                // "over" from far to near: C = C_near + T_near * C_far
                const RayResult r = integrateRay(volumes[i], camera.eye, dir, u, options);
                colour = r.radiance + r.transmittance * colour;
                transmittance *= r.transmittance;
            }
            float* p = &image.rgba[4 * (static_cast<size_t>(row) * camera.width + x)];
            p[0] = static_cast<float>(colour.r);
            p[1] = static_cast<float>(colour.g);
            p[2] = static_cast<float>(colour.b);
            p[3] = static_cast<float>(1.0 -
                                      (transmittance.r + transmittance.g + transmittance.b) / 3.0);
        }
    };

    // Rows are handed out one at a time: cost varies a lot between rows that miss and rows
    // that cross a volume, so static slices would leave threads idle.
    parallelFor(camera.height, [&](int64_t row) { renderRow(int(row)); });
    return image;
}

}  // namespace nebula
