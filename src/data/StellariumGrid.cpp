#include "data/StellariumGrid.h"

#include <algorithm>
#include <cmath>

namespace nebula {
namespace {

// The writer's own vector operations, spelled out so the bits match its output: normalising
// multiplies by the reciprocal length rather than dividing.
glm::dvec3 normalised(const glm::dvec3& v)
{
    const double l = 1.0 / std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    return {v.x * l, v.y * l, v.z * l};
}

glm::dvec3 cross(const glm::dvec3& a, const glm::dvec3& b)
{
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

double dot(const glm::dvec3& a, const glm::dvec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

struct Icosahedron {
    glm::dvec3 corner[12];
    Icosahedron()
    {
        const double g = 0.5 * (1.0 + std::sqrt(5.0));
        const double b = 1.0 / std::sqrt(1.0 + g * g);
        const double a = b * g;
        const glm::dvec3 corners[12] = {{a, -b, 0.0}, {a, b, 0.0}, {-a, b, 0.0}, {-a, -b, 0.0},
                                        {0.0, a, -b}, {0.0, a, b}, {0.0, -a, b}, {0.0, -a, -b},
                                        {-b, 0.0, a}, {b, 0.0, a}, {b, 0.0, -a}, {-b, 0.0, -a}};
        std::copy(corners, corners + 12, corner);
    }
};

// Zone i of level 0 is the face with these corners (indices into Icosahedron::corner).
constexpr int kFaces[20][3] = {{1, 0, 10}, {0, 1, 9},  {0, 9, 6},   {9, 8, 6},   {0, 7, 10},
                               {6, 7, 0},  {7, 6, 3},  {6, 8, 3},   {11, 10, 7}, {7, 3, 11},
                               {3, 2, 11}, {2, 3, 8},  {10, 11, 4}, {2, 4, 11},  {5, 4, 2},
                               {2, 8, 5},  {4, 1, 10}, {4, 5, 1},   {5, 9, 1},   {8, 9, 5}};

using Visit = std::function<void(std::uint64_t, const StellariumZone&)>;

void descend(int levelsLeft, std::uint64_t index, const glm::dvec3& c0, const glm::dvec3& c1,
             const glm::dvec3& c2, const Visit& visit)
{
    if (levelsLeft == 0) {
        static const glm::dvec3 north(0.0, 0.0, 1.0);
        StellariumZone z;
        z.corner[0] = c0;
        z.corner[1] = c1;
        z.corner[2] = c2;
        z.centre = normalised(c0 + c1 + c2);
        z.axis0 = normalised(cross(north, z.centre));
        z.axis1 = cross(z.centre, z.axis0);
        visit(index, z);
        return;
    }
    const glm::dvec3 e0 = normalised(c1 + c2);
    const glm::dvec3 e1 = normalised(c2 + c0);
    const glm::dvec3 e2 = normalised(c0 + c1);
    index *= 4;
    descend(levelsLeft - 1, index + 0, c0, e2, e1, visit);
    descend(levelsLeft - 1, index + 1, e2, c1, e0, visit);
    descend(levelsLeft - 1, index + 2, e1, e0, c2, visit);
    descend(levelsLeft - 1, index + 3, e0, e1, e2, visit);
}

}  // namespace

void StellariumGrid::visitZones(int level, const Visit& visit)
{
    if (level < 0 || level > kMaxLevel) return;
    static const Icosahedron ico;  // constant after construction: not mutable state
    for (int i = 0; i < 20; ++i) {
        descend(level, std::uint64_t(i), ico.corner[kFaces[i][0]], ico.corner[kFaces[i][1]],
                ico.corner[kFaces[i][2]], visit);
    }
}

double StellariumGrid::positionScale(int level)
{
    double scale = 0.0;
    visitZones(level, [&](std::uint64_t, const StellariumZone& z) {
        for (const glm::dvec3& c : z.corner) {
            // The writer's expression: 1 / sqrt(1 - mu0^2 - mu1^2) is 1 / (c . centre).
            const double mu0 = dot(c - z.centre, z.axis0);
            const double mu1 = dot(c - z.centre, z.axis1);
            const double f = 1.0 / std::sqrt(1.0 - mu0 * mu0 - mu1 * mu1);
            scale = std::max({scale, std::fabs(mu0) * f, std::fabs(mu1) * f});
        }
    });
    return scale;
}

}  // namespace nebula
