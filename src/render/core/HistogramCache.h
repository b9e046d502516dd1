#pragma once
// Measures the frame's histogram on demand and keeps the normalisation range (K_min, K_max of
// thesis eq. 3.1) until asked again. The thesis (3.4.3) found a per-frame readback too slow and
// "only read the buffer for one frame and use these values until the user demands an update";
// so do we, with a smaller readback: a measurement draws one point sample per block of the HDR
// frame into a float target of at most kMaxSamplesPerEdge^2 texels, reads that back, and
// computes the histogram on the CPU (physics/histogram.h). Frames without a measurement draw and
// read nothing: the sampling camera is masked off before culling, so steady frames pay nothing.
//
// A measurement happens on the first frame that needs one, after requestHistogramUpdate(), and on
// every frame in measure-every-frame mode (`nebula render --histogram`: data per frame); only the
// first and the requested ones replace the range in use, so an animation is not re-normalised
// frame by frame. Used from the GL thread (single-threaded viewer).

#include <functional>
#include <glm/vec3.hpp>
#include <osg/Camera>
#include <osg/Texture2D>

#include "physics/histogram.h"

namespace nebula {

class ShaderLibrary;

class HistogramCache {
public:
    // measured: this measurement; inUse: the range the post pass should normalise with.
    using Listener =
        std::function<void(const ImageHistogram& measured, const NormalizationRange& inUse)>;

    static constexpr int kMaxSamplesPerEdge = 128;

    // hdr: the frame as drawn (render size), before post-processing.
    HistogramCache(osg::Texture2D* hdr, const ShaderLibrary& shaders);
    ~HistogramCache();
    HistogramCache(const HistogramCache&) = delete;
    HistogramCache& operator=(const HistogramCache&) = delete;

    // A POST_RENDER camera ordered before the post pass: add it to the scene root.
    osg::Camera* camera() const { return _camera.get(); }

    // Whether anything uses the histogram (normalisation, overlay); inactive caches never measure.
    void setActive(bool active) { _active = active; }
    void setMeasureEveryFrame(bool everyFrame) { _measureEveryFrame = everyFrame; }
    // New percentiles request an update; a new band scale does not (the cached range stays until
    // requestHistogramUpdate(), as the thesis kept it).
    void setSettings(const HistogramSettings& settings);
    // The post pass's band exposure, so the samples are what is normalised.
    void setBandScale(const glm::dvec3& scale);
    void setListener(Listener listener) { _listener = std::move(listener); }

    // Measure again on the next frame and adopt the new range.
    void requestHistogramUpdate() { _updateRequested = true; }

    // Call before each frame: unmasks the sampling camera only when a measurement is due.
    void beforeFrame();

    bool hasRange() const { return _hasRange; }
    const ImageHistogram& histogram() const { return _histogram; }  // the latest measurement
    const NormalizationRange& range() const { return _range; }      // the range in use
    int readbackCount() const { return _readbacks; }
    double lastMeasurementMs() const { return _lastMeasurementMs; }  // readback + CPU histogram
    int sampleWidth() const { return _sampleWidth; }
    int sampleHeight() const { return _sampleHeight; }
    int sampleStride() const { return _stride; }

    // Throws if the sampling program failed to link; only once it has drawn (readbackCount > 0).
    void requireLinkedProgram(osg::State& state) const;

private:
    class ReadbackCallback;
    void measure(osg::State& state);  // from the camera's post-draw callback

    osg::ref_ptr<osg::Camera> _camera;
    osg::ref_ptr<osg::Texture2D> _samples;
    osg::ref_ptr<ReadbackCallback> _callback;
    int _stride = 1;
    int _sampleWidth = 1;
    int _sampleHeight = 1;

    HistogramSettings _settings;
    bool _active = false;
    bool _measureEveryFrame = false;
    bool _updateRequested = false;
    bool _hasRange = false;
    ImageHistogram _histogram;
    NormalizationRange _range;
    int _readbacks = 0;
    double _lastMeasurementMs = 0.0;
    Listener _listener;
};

}  // namespace nebula
