#include "scene/AutoExposure.h"

#include <algorithm>
#include <cmath>

namespace nebula {

std::optional<double> frameLog2Luminance(const HdrImage& image)
{
    std::vector<float> luminance;
    luminance.reserve(image.rgba.size() / 4);
    for (size_t i = 0; i + 3 < image.rgba.size(); i += 4) {
        const float y =
            0.2126f * image.rgba[i] + 0.7152f * image.rgba[i + 1] + 0.0722f * image.rgba[i + 2];
        if (std::isfinite(y) && y > 0.0f) luminance.push_back(y);
    }
    if (luminance.empty()) return std::nullopt;
    std::vector<float> sorted = luminance;
    const size_t at = std::min(sorted.size() - 1, size_t(0.99 * double(sorted.size())));
    std::nth_element(sorted.begin(), sorted.begin() + long(at), sorted.end());
    const double floor = double(sorted[at]) * std::exp2(-10.0);
    double sum = 0.0;
    size_t count = 0;
    for (const float y : luminance)
        if (y >= floor) {
            sum += std::log2(double(y));
            ++count;
        }
    return sum / double(count);  // count >= 1: the percentile pixel itself
}

AutoExposure::AutoExposure(double key, double adaptationSeconds, double framesPerSecond)
    : _log2Key(std::log2(key))
{
    const double adaptationFrames = adaptationSeconds * framesPerSecond;
    _step = std::max(1, int(std::lround(adaptationFrames / 4.0)));
    // Ages up to three adaptation times: the weights left out sum to e^-3 = 5 % of the whole.
    _window = int(std::ceil(3.0 * adaptationFrames / _step)) + 1;
    _decay = std::exp(-double(_step) / std::max(adaptationFrames, 1e-9));
}

std::vector<int> AutoExposure::probeFrames(int frame) const
{
    // Grid points k - 1 and k, each averaging _window points back.
    const int k = frame / _step;
    std::vector<int> frames;
    for (int g = std::max(0, k - 1 - (_window - 1)); g <= k; ++g) frames.push_back(g * _step);
    return frames;
}

double AutoExposure::adaptedAtGridPoint(
    int k, const std::function<std::optional<double>(int)>& probe) const
{
    double sum = 0.0, weights = 0.0, weight = 1.0;
    for (int age = 0; age < _window; ++age, weight *= _decay) {
        const int g = std::max(0, k - age);  // before frame 0, the first probe stands in
        sum += weight * probe(g * _step).value_or(_log2Key);
        weights += weight;
    }
    return sum / weights;
}

double AutoExposure::exposureStops(int frame,
                                   const std::function<std::optional<double>(int)>& probe) const
{
    const int k = frame / _step;
    const double t = double(frame - k * _step) / _step;
    const double now = adaptedAtGridPoint(k, probe);
    const double before = k > 0 ? adaptedAtGridPoint(k - 1, probe) : now;
    const double adapted = before + t * (now - before);
    return std::clamp(_log2Key - adapted, -20.0, 20.0);
}

}  // namespace nebula
