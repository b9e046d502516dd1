#include "app/HistogramCsv.h"

#include <cstdio>
#include <fstream>

#include "app/ExitCodes.h"
#include "data/TemporaryFiles.h"

namespace nebula {

namespace {

// Enough digits to round-trip a float sample; radiances span decades, hence %g.
std::string number(double v)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", v);
    return text;
}

template <class Values>
std::string channels(const Values& values)
{
    std::string out;
    for (int c = 0; c < kHistogramChannels; ++c) out += "," + number(double(values[c]));
    return out;
}

}  // namespace

HistogramCsv::HistogramCsv() : _text("frame,row,lo,hi,r,v,b,luminance\n") {}

void HistogramCsv::addFrame(int frame, const ImageHistogram& measured,
                            const NormalizationRange& inUse)
{
    const std::string f = std::to_string(frame);
    for (size_t b = 0; b + 1 < measured.binEdges.size(); ++b) {
        std::string counts;
        for (int c = 0; c < kHistogramChannels; ++c)
            counts +=
                "," + std::to_string(b < measured.counts[c].size() ? measured.counts[c][b] : 0u);
        _text += f + ",bin," + number(measured.binEdges[b]) + "," +
                 number(measured.binEdges[b + 1]) + counts + "\n";
    }
    _text += f + ",black,," + channels(measured.blackCounts) + "\n";
    _text += f + ",percentile_low,," + channels(measured.low) + "\n";
    _text += f + ",percentile_high,," + channels(measured.high) + "\n";
    _text += f + ",normalization_min,," + channels(inUse.Kmin) + "\n";
    _text += f + ",normalization_max,," + channels(inUse.Kmax) + "\n";
    _text += f + ",samples," + number(measured.settings.lowPercentile) + "," +
             number(measured.settings.highPercentile) + "," + std::to_string(measured.sampleCount) +
             ",,,\n";
}

void HistogramCsv::write(const std::string& path) const
{
    writeAtomically(path, [&](const std::string& tmp) {
        std::ofstream out(tmp, std::ios::binary);
        out << _text;
        out.close();
        if (!out) throw InputError("--histogram: cannot write " + path);
    });
}

}  // namespace nebula
