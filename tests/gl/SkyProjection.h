#pragma once
// For GL tests that check where something lands on screen: the pinhole camera the renderer
// builds (OSG's look-at and symmetric perspective, as gluLookAt/gluPerspective), in double.

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "render/core/FrameImages.h"
#include "scene/CameraPath.h"

namespace nebula::test {

struct ScreenPoint {
    glm::dvec2 pixel{0.0};  // x from the left, y from the top; pixel (i, j) spans [i, i+1)
    bool inFront = false;
};

inline ScreenPoint projectDirection(const CameraPose& pose, double fovYDegrees, int width,
                                    int height, const glm::dvec3& direction)
{
    const glm::dvec3 f = pose.forward();
    const glm::dvec3 u = pose.trueUp();
    const glm::dvec3 r = glm::cross(f, u);
    const double z = glm::dot(direction, f);
    const double tanHalf = std::tan(0.5 * fovYDegrees * 3.14159265358979323846 / 180.0);
    const double aspect = double(width) / height;
    const double ndcX = glm::dot(direction, r) / z / (tanHalf * aspect);
    const double ndcY = glm::dot(direction, u) / z / tanHalf;
    return {{0.5 * (ndcX + 1.0) * width, 0.5 * (1.0 - ndcY) * height}, z > 0.0};
}

inline ScreenPoint projectPoint(const CameraPose& pose, double fovYDegrees, int width, int height,
                                const glm::dvec3& world)
{
    return projectDirection(pose, fovYDegrees, width, height, world - pose.eye);
}

// Brightness-weighted centre (same pixel convention) of `channel` over pixels above `floor`.
inline glm::dvec2 brightCentroid(const HdrImage& image, int channel, double floor, double& weight)
{
    glm::dvec2 sum(0.0);
    weight = 0.0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const double v = image.rgba[(size_t(y) * image.width + x) * 4 + channel] - floor;
            if (v <= 0.0) continue;
            sum += v * glm::dvec2(x + 0.5, y + 0.5);
            weight += v;
        }
    return weight > 0.0 ? sum / weight : glm::dvec2(-1.0);
}

// Brightness-weighted centre (same pixel convention) of R+G+B over the pixels within `radius`
// of `around`: one star's sprite among much fainter ones.
inline glm::dvec2 centroidNear(const HdrImage& image, const glm::dvec2& around, int radius)
{
    glm::dvec2 sum(0.0);
    double weight = 0.0;
    const int cx = int(std::floor(around.x)), cy = int(std::floor(around.y));
    for (int y = std::max(0, cy - radius); y <= std::min(image.height - 1, cy + radius); ++y)
        for (int x = std::max(0, cx - radius); x <= std::min(image.width - 1, cx + radius); ++x) {
            const float* p = &image.rgba[(size_t(y) * image.width + x) * 4];
            const double v = double(p[0]) + p[1] + p[2];
            sum += v * glm::dvec2(x + 0.5, y + 0.5);
            weight += v;
        }
    return weight > 0.0 ? sum / weight : glm::dvec2(-1.0);
}

}  // namespace nebula::test
