#pragma once
// What the viewer's panel (and a --script) changes in the scene, applied live to the window's
// SceneRenderer and kept as an edited copy of the Scene, which "save scene" writes
// (scene/SceneSaving.h). Render settings apply at once (uniforms, the post pass); a nebula's
// dust or a star's position is swept again in the background by an IlluminationUpdater (one
// per nebula, made on its first change), while frames keep drawing the old light; a star's
// luminosity or temperature and the emission apply at once.
//
// Editable: reflection/emission nebulae that do not evolve in time (a time step brings its own
// light: ScenePlayback), and of their stars the [[nebula.star]] entries, or the default star of
// a nebula without them (an edit makes it a [[nebula.star]] of the edited scene, which "save
// scene" writes), except where a photograph's fit chose it; a catalogue star keeps the
// catalogue's position. A visible star's sprite follows (its place, magnitude and colour), except
// a catalogue star's, which is the catalogue's.

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "render/core/SceneRenderer.h"

namespace nebula {

class LiveSceneEdits {
public:
    explicit LiveSceneEdits(SceneRenderer& renderer);
    ~LiveSceneEdits();

    const Scene& original() const { return _original; }
    const Scene& edited() const { return _edited; }

    // "" when nebula i's optics can be edited, else why not (shown on the panel).
    std::string whyNotEditable(size_t nebula) const;
    // The stars of nebula i the panel edits: its [[nebula.star]] entries, or its default star
    // made explicit; none when a photograph's fit chose the star.
    std::vector<NebulaStarSettings> editableStars(size_t nebula) const;
    // Whether star j of nebula i may be moved (not a catalogue star).
    bool starMovable(size_t nebula, size_t star) const;

    // The nebula's dust, emission, band exposure and [[nebula.star]] values from `settings`
    // (the rest of it is ignored); true when a background sweep was started or queued.
    bool setNebula(size_t nebula, const NebulaSettings& settings);
    void setExposure(double stops);
    void setToneMap(ToneMap op);
    void setOpacity(double k);
    void setBandExposure(const glm::dvec3& stops);
    // Histogram normalisation (thesis 3.4.3): mode, K_min / K_max percentiles, the overlay.
    void setHistogram(HistogramNormalization mode, double lowPercentile, double highPercentile,
                      bool overlay);
    // Measure the normalisation range again on the next frame (the thesis's "update").
    void measureHistogramAgain();
    // [lod] thresholds, impostor size, refresh rules and budget (SceneRenderer::setLod).
    void setLod(const LodSettings& lod);
    // The full quality the dynamic resolution refines to ([render] steps, resolution_scale).
    void setSteps(int steps) { _edited.render.steps = steps; }
    void setResolutionScale(double scale) { _edited.render.resolutionScale = scale; }

    // Once per frame, before drawing: swaps in finished sweeps. True when one was swapped in.
    bool poll();
    bool busy() const;
    // Blocks until every sweep is in (screenshots, save, the end).
    void finish();

    // Seconds from each change to the frame that first showed it, for the benchmark figures:
    // uniform changes are shown by the next frame, sweeps when swapped in.
    const std::vector<double>& uniformLatencies() const { return _uniformLatencies; }
    const std::vector<double>& sweepLatencies() const { return _sweepLatencies; }
    // Call after each frame is drawn.
    void frameDrawn();

private:
    using Clock = std::chrono::steady_clock;
    IlluminationUpdater& updaterOf(size_t nebula);

    SceneRenderer& _renderer;
    Scene _original, _edited;
    std::vector<std::unique_ptr<IlluminationUpdater>> _updaters;  // by nebula; null until used
    std::vector<Clock::time_point> _pendingUniform;               // changes the next frame shows
    std::vector<Clock::time_point> _swappedIn;  // requests of sweeps swapped in this frame
    std::vector<std::optional<Clock::time_point>> _pendingSweep;  // by nebula
    std::vector<double> _uniformLatencies, _sweepLatencies;
};

}  // namespace nebula
