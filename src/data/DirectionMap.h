#pragma once
// Functions of direction (on the unit sphere) tabulated on a cube map and read back
// bilinearly: the generator's shapes as seen from the star, and its ionisation front.

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/vec3.hpp>
#include <vector>

namespace nebula {

// `Fields` floats per node on a grid of nodesPerEdge^2 (>= 2 x 2) nodes per cube face. Nodes
// include the face edges, so neighbouring faces hold the same directions along them, and a
// function tabulated at the nodes is read back continuously across the seams.
template <int Fields>
class DirectionMap {
public:
    using Values = std::array<float, Fields>;

    explicit DirectionMap(int nodesPerEdge)
        : _n(std::max(nodesPerEdge, 2)), _nodes(size_t(6) * _n * _n)
    {
    }

    int nodeCount() const { return int(_nodes.size()); }
    // The (unnormalised) direction of node k, and its values.
    glm::vec3 direction(int k) const
    {
        const int face = k / (_n * _n), j = (k / _n) % _n, i = k % _n;
        const int axis = face / 2;
        glm::vec3 d(0.0f);
        d[axis] = (face & 1) ? -1.0f : 1.0f;
        d[(axis + 1) % 3] = -1.0f + 2.0f * float(i) / float(_n - 1);
        d[(axis + 2) % 3] = -1.0f + 2.0f * float(j) / float(_n - 1);
        return d;
    }
    Values& node(int k) { return _nodes[size_t(k)]; }
    const Values& node(int k) const { return _nodes[size_t(k)]; }

    // `d` need not be normalised; the zero vector reads the +x face centre.
    Values operator()(const glm::vec3& d) const
    {
        const glm::vec3 a(std::fabs(d.x), std::fabs(d.y), std::fabs(d.z));
        const int axis = (a.x >= a.y && a.x >= a.z) ? 0 : (a.y >= a.z ? 1 : 2);
        const float major = std::max(a[axis], 1e-30f);
        const int face = 2 * axis + (d[axis] < 0.0f ? 1 : 0);
        const float fi = (d[(axis + 1) % 3] / major + 1.0f) * 0.5f * float(_n - 1);
        const float fj = (d[(axis + 2) % 3] / major + 1.0f) * 0.5f * float(_n - 1);
        const int i0 = std::clamp(int(fi), 0, _n - 2), j0 = std::clamp(int(fj), 0, _n - 2);
        const float u = std::clamp(fi - float(i0), 0.0f, 1.0f);
        const float v = std::clamp(fj - float(j0), 0.0f, 1.0f);
        const Values* row0 = &_nodes[(size_t(face) * _n + j0) * _n + i0];
        const Values* row1 = row0 + _n;
        Values out;
        for (int f = 0; f < Fields; ++f) {
            const float b0 = row0[0][f] + u * (row0[1][f] - row0[0][f]);
            const float b1 = row1[0][f] + u * (row1[1][f] - row1[0][f]);
            out[f] = b0 + v * (b1 - b0);
        }
        return out;
    }

private:
    int _n;
    std::vector<Values> _nodes;
};

}  // namespace nebula
