#include "tessellation.hpp"

#include <algorithm>
#include <cmath>

namespace cpp_host {

namespace {

Mesh tessellate_segment(const Segment &s, int steps, float rings_per_unit) {
    const float tau = 6.2831855f;
    float length = std::sqrt((s.r1 - s.r0) * (s.r1 - s.r0) + (s.y1 - s.y0) * (s.y1 - s.y0));
    int rings = std::clamp(static_cast<int>(std::ceil(length * rings_per_unit)), 1, 256);
    Mesh mesh;
    mesh.vertices.resize(3 * static_cast<size_t>(rings + 1) * steps);
    mesh.indices.resize(3 * static_cast<size_t>(2) * rings * steps);
    for (int k = 0; k <= rings; k++) {
        float f = static_cast<float>(k) / static_cast<float>(rings);
        float r = s.r0 + f * (s.r1 - s.r0), y = s.y0 + f * (s.y1 - s.y0);
        for (int i = 0; i < steps; i++) {
            float angle = tau * static_cast<float>(i) / static_cast<float>(steps);
            float *v = mesh.vertices.data() + 3 * (static_cast<size_t>(k) * steps + i);
            v[0] = r * std::cos(angle);
            v[1] = y;
            v[2] = r * std::sin(angle);
        }
    }
    auto index = [steps](int k, int i) { return static_cast<unsigned>(k * steps + i % steps); };
    unsigned *t = mesh.indices.data();
    for (int k = 0; k < rings; k++) {
        for (int i = 0; i < steps; i++) {
            unsigned a[6] = {index(k, i), index(k + 1, i), index(k + 1, i + 1),
                             index(k, i), index(k + 1, i + 1), index(k, i + 1)};
            std::copy(a, a + 6, t);
            t += 6;
        }
    }
    return mesh;
}

}  // namespace

std::vector<Mesh> tessellate_profile(const std::vector<Segment> &segments, int steps, float rings_per_unit) {
    std::vector<Mesh> meshes;
    for (const Segment &segment : segments) meshes.push_back(tessellate_segment(segment, steps, rings_per_unit));
    return meshes;
}

Mesh ground_square(float y, float half, V3 centre) {
    const float h = half, cx = centre.x, cz = centre.z;
    return Mesh{{cx - h, y, cz - h, cx + h, y, cz - h, cx + h, y, cz + h, cx - h, y, cz + h}, {0, 2, 1, 0, 3, 2}};
}

}  // namespace cpp_host
