#pragma once
// `nebula render --histogram FILE.csv`: the histogram of every frame as one long-format CSV
// (one row per bin, then the summary rows), written atomically once all frames are done.
//
//   frame,row,lo,hi,r,v,b,luminance
//   0,bin,0.00123,0.00135,12,40,3,37      counts of samples in [lo, hi) (log2-spaced edges)
//   0,black,,,800,790,805,780             samples <= 0: in no bin, not in the percentiles
//   0,percentile_low,,,...                this frame's K_min per band and of the luminance
//   0,percentile_high,,,...               this frame's K_max
//   0,normalization_min,,,...             the cached K_min the post pass used (HistogramCache)
//   0,normalization_max,,,...
//
// Samples are the sampled HDR frame (HistogramCache: one texel per block, band exposure
// applied); a `samples` row gives the percentiles asked for in lo and hi (percent) and the
// number of samples in r.

#include <string>

#include "physics/histogram.h"

namespace nebula {

class HistogramCsv {
public:
    HistogramCsv();
    void addFrame(int frame, const ImageHistogram& measured, const NormalizationRange& inUse);
    const std::string& text() const { return _text; }
    // Atomically (writeAtomically, data/TemporaryFiles.h); throws InputError when it cannot be
    // written.
    void write(const std::string& path) const;

private:
    std::string _text;
};

}  // namespace nebula
