#pragma once
// HDR -> display pass: a nested camera drawing a full-screen quad that reads the HDR colour
// texture and writes exposed, tone-mapped sRGB into an 8-bit texture (thesis 3.4.3), and the
// linear HDR at output size into a float texture (for EXR), up-sampling a scaled render.

#include <glm/vec3.hpp>
#include <osg/Camera>
#include <osg/Texture2D>

#include "physics/histogram.h"
#include "physics/tone_mapping.h"

namespace nebula {

class ShaderLibrary;

class PostProcess {
public:
    // upsample: hdrInput is smaller than width x height and is read with bilinear filtering;
    // otherwise texels are fetched one to one.
    PostProcess(osg::Texture2D* hdrInput, int width, int height, bool upsample,
                const ShaderLibrary& shaders);

    osg::Camera* camera() const { return _camera.get(); }
    osg::Texture2D* ldrOutput() const { return _ldr.get(); }
    osg::Texture2D* hdrOutput() const { return _hdr.get(); }

    void requireLinkedProgram(osg::State& state) const;
    void setExposure(double exposureStops);
    void setToneMap(ToneMap op);

    // Grading before exposure (thesis 3.4.3; PostGrading.h): per-band exposure, then eq. 3.1
    // with a range HistogramCache measured. Both reach the HDR (EXR) output too; the scene
    // exposure, tone curve and overlay do not.
    void setBandExposure(const glm::dvec3& stops);
    void setNormalization(HistogramNormalization mode);
    void setNormalizationRange(const NormalizationRange& range);
    // The histogram graph in the LDR image's corner (HistogramOverlay.h).
    void setOverlay(bool enabled);
    void setOverlayHistogram(const ImageHistogram& histogram, const NormalizationRange& range);

private:
    void uploadNormalization();

    HistogramNormalization _normalization = HistogramNormalization::Off;
    NormalizationRange _range;
    osg::ref_ptr<osg::Camera> _camera;
    osg::ref_ptr<osg::Texture2D> _ldr;
    osg::ref_ptr<osg::Texture2D> _hdr;
};

}  // namespace nebula
