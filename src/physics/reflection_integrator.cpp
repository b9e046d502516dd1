#include "physics/reflection_integrator.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>
#include <glm/vec4.hpp>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>

#include "physics/compositing.h"
#include "physics/extinction.h"
#include "physics/parallel.h"
#include "physics/ray_box.h"

namespace nebula {

ReflectionSampleFunction trilinearReflectionSampler(const DensityGridView& density,
                                                    const DensityGridView& eHa,
                                                    const DensityGridView& eO3)
{
    // sampleDensity is the GL_LINEAR / CLAMP_TO_EDGE rule of illumination.h and reads 0 from
    // an empty view, so a missing emission channel costs nothing to describe.
    return [density, eHa, eO3](const glm::dvec3& uvw) {
        return ReflectionSample{sampleDensity(density, uvw), sampleDensity(eHa, uvw),
                                sampleDensity(eO3, uvw)};
    };
}

glm::dvec3 sampleStarTransmittance(const StarTransmittanceField& field, const glm::dvec3& uvw)
{
    const int n[3] = {field.nx, field.ny, field.nz};
    if (n[0] <= 0 || n[1] <= 0 || n[2] <= 0) return glm::dvec3(1.0);
    int i0[3], i1[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
        // Index space: centres at integers; clamp-to-edge holds the edge values out to the faces.
        const double q = std::clamp(uvw[a] * n[a] - 0.5, 0.0, double(n[a] - 1));
        i0[a] = std::min(int(q), n[a] - 1);
        i1[a] = std::min(i0[a] + 1, n[a] - 1);
        f[a] = q - i0[a];
    }
    // tau is interpolated, then exponentiated per band: what the shader does with the
    // texture's tau channel (star_transmittance.h).
    auto lerp = [](double a, double b, double t) { return a + t * (b - a); };
    auto row = [&](int y, int z) {
        return lerp(field.tauAt(i0[0], y, z), field.tauAt(i1[0], y, z), f[0]);
    };
    const double c0 = lerp(row(i0[1], i0[2]), row(i1[1], i0[2]), f[1]);
    const double c1 = lerp(row(i0[1], i1[2]), row(i1[1], i1[2]), f[1]);
    return field.transmittanceFromTau(lerp(c0, c1, f[2]));
}

namespace {

// The caster cannot check these (it trusts its uniforms), so the mirror does: a mismatch would
// give a plausible but wrong image.
void validate(const ReflectionVolume& v, const ReflectionTables& t)
{
    if (!t.table || !t.band) throw std::invalid_argument("reflection integrator: tables missing");
    if (int(v.stars.size()) > kMaxIlluminatingStars)
        throw std::invalid_argument("reflection integrator: more than " +
                                    std::to_string(kMaxIlluminatingStars) + " stars");
    if (v.stars.size() != v.transmittance.size())
        throw std::invalid_argument("reflection integrator: one transmittance field per star");
    if (t.band->tauBins != t.table->tauBins() ||
        t.band->thetaBins != t.table->thetaBins() * kBandColumnsPerTableColumn)
        throw std::invalid_argument("reflection integrator: band table not made from table");
    const glm::dvec3 relExt = relativeExtinctionRgb(v.optics.R_V);
    for (int b = 0; b < 3; ++b) {
        if (std::fabs(t.band->relativeExtinction[b] - relExt[b]) > 1e-9 * relExt[b])
            throw std::invalid_argument("reflection integrator: band table made for another R_V");
    }
    // g is per band and may come from three tables (reflection_optics.h), which the band table
    // does not record; the albedo is common to all of them.
    if (std::fabs(t.table->params.albedo - v.optics.albedo) > 1e-12)
        throw std::invalid_argument("reflection integrator: table made for another albedo");
}

// Per-volume constants of the shading, computed once per ray instead of per sample.
struct Shading {
    glm::dvec3 relExt;
    double albedo;
    double rMinPc[kMaxIlluminatingStars];
    glm::dvec3 exposure;
};

Shading makeShading(const ReflectionVolume& v)
{
    Shading s;
    s.relExt = relativeExtinctionRgb(v.optics.R_V);
    s.albedo = clampAlbedo(v.optics.albedo);
    for (size_t i = 0; i < v.transmittance.size(); ++i) {
        const StarTransmittanceField& f = v.transmittance[i];
        const DensityGridView grid{f.nx, f.ny, f.nz, nullptr};  // only its size is read
        s.rMinPc[i] = minimumStarDistance(grid) * v.sizePc;
    }
    for (int b = 0; b < 3; ++b) s.exposure[b] = std::exp2(v.optics.bandExposure[b]);
    return s;
}

RayResult integrateValidated(const ReflectionVolume& volume, const ReflectionTables& tables,
                             const glm::dvec3& origin, const glm::dvec3& unitDir, double jitter,
                             const IntegratorOptions& options)
{
    // Texture space, as integrateRay: densityScale and cell are per cube edge.
    const glm::dmat4 textureFromWorld = glm::inverse(volume.worldFromTexture);
    const glm::dvec4 o4 = textureFromWorld * glm::dvec4(origin, 1.0);
    const glm::dvec3 o = glm::dvec3(o4) / o4.w;
    const glm::dvec3 dir = glm::normalize(glm::dvec3(textureFromWorld * glm::dvec4(unitDir, 0.0)));

    RayResult result;
    const RaySpan span = intersectRayBox(o, dir, glm::dvec3(0.0), glm::dvec3(1.0));
    if (!span.hit) return result;

    const Shading sh = makeShading(volume);
    const ReflectionEmissionOptics& op = volume.optics;
    const double step = 1.0 / options.stepsPerUnit;
    RadianceAccumulator acc;
    for (long k = 0;; ++k) {
        // Segment rule of the emission-absorption caster: a_k = tEnter + k * step, last one cut
        // at the exit, one sample at fraction `jitter` of each.
        const double a = span.tEnter + k * step;
        if (a >= span.tExit) break;
        const double length = std::min(step, span.tExit - a);
        const glm::dvec3 x = o + dir * (a + jitter * length);
        const ReflectionSample s = volume.sample(x);

        // 2.5.1, as the view ray sees it (reflection_optics.h: the opacity control)
        const glm::dvec3 sigmaSct = op.viewOpacity * op.densityScale * s.density * sh.relExt;
        const glm::dvec3 sigmaOpt = sigmaSct / sh.albedo;  // tau_opt = tau_sct / a
        glm::dvec3 j = op.haStrength * s.eHa * op.haColor + op.o3Strength * s.eO3 * op.o3Color;
        if (s.density > 0.0) {
            // tau_cell of the V band selects the table row; the other bands' rows are folded
            // into Q_b (reflection_optics.h "The band table").
            const double tauCellV = op.densityScale * s.density * volume.cell;
            for (size_t i = 0; i < volume.stars.size(); ++i) {
                const IlluminatingStar& star = volume.stars[i];
                const glm::dvec3 fromStar = x - star.positionTex;
                const double rTex = glm::length(fromStar);
                // At the star itself the light has no direction; any cos theta is a set of
                // measure zero, 0 keeps it finite.
                const double cosTheta = rTex > 0.0 ? glm::dot(fromStar / rTex, -dir) : 0.0;
                const glm::dvec3 lIll = illuminationFromTransmittance(
                    star.luminosityRgb, rTex * volume.sizePc, sh.rMinPc[i],
                    sampleStarTransmittance(volume.transmittance[i], x));  // eq. 2.6
                const glm::dvec3 q =
                    lookupBandScattering(*tables.band, *tables.table, tauCellV, cosTheta);
                j += lIll * q * sigmaSct;  // eq. 2.8: L_ill P / cell, P / cell = Q sigma_sct
            }
        }
        acc.addSegment(j, sigmaOpt, length);  // eq. 2.9 on the segment, exactly
        if (options.earlyTermination && acc.opaque(kEarlyTerminationTransmittance)) break;
    }
    result.radiance = acc.radiance * sh.exposure;
    result.transmittance = acc.transmittance;
    return result;
}

}  // namespace

RayResult integrateReflectionRay(const ReflectionVolume& volume, const ReflectionTables& tables,
                                 const glm::dvec3& origin, const glm::dvec3& unitDir, double jitter,
                                 const IntegratorOptions& options)
{
    validate(volume, tables);
    return integrateValidated(volume, tables, origin, unitDir, jitter, options);
}

HdrImage renderReflectionReference(const std::vector<ReflectionVolume>& volumes,
                                   const ReflectionTables& tables, const PinholeCamera& camera,
                                   const IntegratorOptions& options)
{
    for (const ReflectionVolume& v : volumes) validate(v, tables);

    HdrImage image;
    image.width = camera.width;
    image.height = camera.height;
    image.rgba.assign(4 * size_t(camera.width) * camera.height, 0.0f);

    // Back to front, in the order renderReference (and OSG's depth-sorted bin) uses.
    std::vector<glm::dmat4> worldFromTexture;
    for (const ReflectionVolume& v : volumes) worldFromTexture.push_back(v.worldFromTexture);
    const std::vector<size_t> order = backToFrontOrder(worldFromTexture, camera);

    auto renderRow = [&](int row) {
        const int yGL = camera.height - 1 - row;  // GL images start bottom-left
        for (int x = 0; x < camera.width; ++x) {
            const glm::dvec3 dir = pixelRayDirection(camera, x + 0.5, yGL + 0.5);
            const double u =
                options.jitter ? pixelJitter(uint32_t(x), uint32_t(yGL), options.jitterSeed) : 0.5;
            glm::dvec3 colour(0.0), transmittance(1.0);
            for (size_t i : order) {
                const RayResult r =
                    integrateValidated(volumes[i], tables, camera.eye, dir, u, options);
                colour = r.radiance + r.transmittance * colour;  // "over", far to near
                transmittance *= r.transmittance;
            }
            float* p = &image.rgba[4 * (size_t(row) * camera.width + x)];
            p[0] = float(colour.r);
            p[1] = float(colour.g);
            p[2] = float(colour.b);
            p[3] = float(1.0 - (transmittance.r + transmittance.g + transmittance.b) / 3.0);
        }
    };

    // Rows handed out one at a time (rows through a nebula cost far more than rows that miss).
    parallelFor(camera.height, [&](int64_t row) { renderRow(int(row)); });
    return image;
}

}  // namespace nebula
