#include "data/PhotoField.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <stdexcept>
#include <string>

#include "physics/coordinates.h"
#include "physics/tone_mapping.h"  // srgbToLinear

namespace nebula {

namespace {

// Bilinear between pixel centres of the decoded photograph; false outside it.
bool samplePhoto(const std::vector<glm::dvec3>& linear, int w, int h, const glm::dvec2& p,
                 glm::dvec3& out)
{
    if (!(p.x >= 0.0 && p.y >= 0.0 && p.x <= w && p.y <= h)) return false;
    const double x = std::clamp(p.x - 0.5, 0.0, double(w - 1));
    const double y = std::clamp(p.y - 0.5, 0.0, double(h - 1));
    const int x0 = int(x), y0 = int(y);
    const int x1 = std::min(x0 + 1, w - 1), y1 = std::min(y0 + 1, h - 1);
    const double fx = x - x0, fy = y - y0;
    const auto at = [&](int xi, int yi) { return linear[size_t(yi) * size_t(w) + size_t(xi)]; };
    out = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) +
          fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
    return true;
}

double smoothstep(double e0, double e1, double x)
{
    const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

double percentile(std::vector<double> values, double q)
{
    if (values.empty()) return 0.0;
    const size_t k = std::min(values.size() - 1, size_t(q * double(values.size())));
    std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(k), values.end());
    return values[k];
}

}  // namespace

PhotoField photoField(const RgbImage& photo, const PhotographMapping& mapping, double raDeg,
                      double decDeg, double sizePc, double distancePc,
                      const PhotoFieldOptions& options)
{
    if (photo.width <= 0 || photo.height <= 0 ||
        photo.rgb.size() != size_t(photo.width) * size_t(photo.height) * 3)
        throw std::invalid_argument("photoField: empty or inconsistent image");
    if (mapping.widthPx() != photo.width || mapping.heightPx() != photo.height)
        throw std::invalid_argument(
            "photoField: the mapping was built for a " + std::to_string(mapping.widthPx()) + "x" +
            std::to_string(mapping.heightPx()) + " image, not " + std::to_string(photo.width) +
            "x" + std::to_string(photo.height));
    if (!(sizePc > 0.0) || !(distancePc > 0.0) || options.size < 1 || options.size > 4096 ||
        options.supersample < 1 || options.supersample > 16)
        throw std::invalid_argument("photoField: sizes must be positive (size 1..4096)");

    // Decoded once: 256 values.
    double table[256];
    const double scale = std::exp2(options.brightness);
    for (int v = 0; v < 256; ++v) table[v] = srgbToLinear(v / 255.0) * scale;
    std::vector<glm::dvec3> linear(size_t(photo.width) * size_t(photo.height));
    for (size_t i = 0; i < linear.size(); ++i)
        linear[i] = {table[photo.rgb[3 * i]], table[photo.rgb[3 * i + 1]],
                     table[photo.rgb[3 * i + 2]]};

    const SkyBasis sky = skyBasis(raDeg, decDeg);
    const double w = sizePc / distancePc;

    const int n = options.size, s = options.supersample;
    PhotoField field;
    field.size = n;
    field.radiance.assign(size_t(n) * size_t(n), glm::dvec3(0.0));
    size_t inside = 0;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            glm::dvec3 sum(0.0);
            for (int sj = 0; sj < s; ++sj)
                for (int si = 0; si < s; ++si) {
                    const double xi = ((i + (si + 0.5) / s) / n - 0.5) * w;
                    const double eta = (0.5 - (j + (sj + 0.5) / s) / n) * w;
                    const Equatorial at =
                        raDecFromVector(sky.toward - xi * sky.east + eta * sky.north);
                    glm::dvec3 value;
                    if (samplePhoto(linear, photo.width, photo.height,
                                    mapping.skyToPixel(at.raDeg, at.decDeg), value)) {
                        sum += value;
                        ++inside;
                    }
                }
            field.radiance[size_t(j) * size_t(n) + size_t(i)] = sum / double(s * s);
        }
    field.coverage = double(inside) / double(size_t(n) * size_t(n) * size_t(s) * size_t(s));

    if (options.subtractBackground) {
        for (int band = 0; band < 3; ++band) {
            std::vector<double> values;
            values.reserve(field.radiance.size());
            for (const glm::dvec3& v : field.radiance) values.push_back(v[band]);
            field.background[band] = percentile(values, 0.05);
        }
        for (glm::dvec3& v : field.radiance) v = glm::max(v - field.background, glm::dvec3(0.0));
    }
    if (options.edgeFade > 0.0) {
        const double f = std::min(options.edgeFade, 0.5);
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const double x = (i + 0.5) / n, y = (j + 0.5) / n;
                const double fade = options.roundFade
                                        ? smoothstep(0.0, f, 0.5 - std::hypot(x - 0.5, y - 0.5))
                                        : smoothstep(0.0, f, std::min(x, 1.0 - x)) *
                                              smoothstep(0.0, f, std::min(y, 1.0 - y));
                field.radiance[size_t(j) * size_t(n) + size_t(i)] *= fade;
            }
    }
    return field;
}

}  // namespace nebula
