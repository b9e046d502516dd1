#pragma once
// Interactive physics: when a reflection nebula's dust (density scale, albedo, g, R_V) or a
// star's position changes, its illumination is swept again on a background thread while frames
// keep drawing the old one, and swapped in on the first frame after it is ready (thesis 3.3.1
// precomputed it once; the sandbox lets a user move the star). Changes that need no new sweep
// (a star's luminosity or temperature, emission colours and strengths, band exposure) apply at
// once, also while a sweep runs (the sweep's result does not depend on them). One request in
// flight at a time; a newer request made meanwhile replaces the queued one.
//
// With multiple scattering the transport solve is made again in the same task
// (MultipleScattering; a luminosity or temperature change only recombines its fields, at once);
// with [lod] to its impostor level (impostor re-made) and its finest level wherever it is
// resident (setDeferredLight).
//
// Cost (at nice 19, on the cores the frames leave: backgroundSweepThreads): one O(N^3) sweep per
// star (128^3, one star: ~0.2-0.5 s on 2 cores, see `nebula bench --time-illumination`; multiple
// scattering adds its solve, ~1-2 s a star at 32^3) plus the upload of the new volume textures.

#include <future>
#include <memory>
#include <optional>
#include <vector>

#include "physics/reflection_optics.h"
#include "render/core/SceneGraphBuilder.h"
#include "render/stream/TimeStepPrefetcher.h"
#include "render/volume/MultipleScattering.h"
#include "render/volume/ReflectionNebulaDrawable.h"

namespace nebula {

class FullResolutionResidency;
class ImpostorManager;
class StarField;

// Where else the light of a nebula whose full resolution [lod] defers is drawn
// (SceneRenderer::deferredLight gathers them).
struct DeferredLight {
    size_t sceneIndex = 0;
    ImpostorManager* impostors = nullptr;          // its impostor: new drawable textures, re-made
    FullResolutionResidency* residency = nullptr;  // null when the impostor level is the finest
    std::vector<StarField*> starFields;            // dim the stars behind it
};

class IlluminationUpdater {
public:
    // node: a reflection/emission nebula of a BuiltScene; optics and stars as it was built.
    IlluminationUpdater(NebulaNode& node, const ReflectionEmissionOptics& optics,
                        const std::vector<IlluminatingStar>& stars, double sizePc,
                        VolumeTextureFormat format, ScatteringTableSource tables);
    ~IlluminationUpdater();

    // Needed, before the first request, for a nebula whose full resolution [lod] defers
    // (NebulaNode::defersFullResolution): its impostor level is swept again too and goes to the
    // impostor and the residency, which also receives the finest level's new light.
    void setDeferredLight(DeferredLight links);

    // Asks for new optics and stars (same number of stars). Returns true when a background
    // sweep was started or queued, false when the change was applied at once.
    bool request(const ReflectionEmissionOptics& optics,
                 const std::vector<IlluminatingStar>& stars);

    // Multiple scattering on or off (`multiple_scattering`). Off applies at once: the drawables
    // drop the diffuse light, a solve under way is dropped when it lands. On starts a sweep with
    // the transport solve (queued behind one under way); until it lands the nebula shows single
    // scattering. Returns true when a sweep was started or queued.
    bool setMultipleScattering(bool on);

    // Call once per frame (before drawing): swaps in a finished sweep and starts a queued one.
    // True when new illumination was swapped in this call.
    bool poll();

    bool busy() const { return _running.valid(); }
    // Blocks until nothing is running or queued (tests, and before writing a final frame).
    void finish();

private:
    struct Result {
        std::vector<StarTransmittanceField> transmittance;
        DiffuseLightFields multipleScattering;  // the transport solve's, with multiple scattering
        BandTables tables;
        BandScatteringTable bandTable;  // made in the background too
        // Deferred full resolution: the impostor level and the finest, packed for their textures.
        PreparedTimeStep coarse, finest;
    };
    struct Request {
        ReflectionEmissionOptics optics;
        std::vector<IlluminatingStar> stars;
    };
    void start(const Request& request);
    void applyUniforms(const Request& request);
    void apply(const Request& request, Result result);
    void applyDeferred(const Request& request, const Result& result);
    ReflectionNebulaDrawable* impostorDrawable() const;

    NebulaNode& _node;
    ReflectionNebulaDrawable* _drawable;
    double _sizePc;
    VolumeTextureFormat _format;
    ScatteringTableSource _tables;
    Request _current;  // what is drawn (or being computed for)
    std::future<Result> _running;
    Request _runningRequest;
    std::optional<Request> _queued;
    std::optional<DeferredLight> _deferred;
};

}  // namespace nebula
