// Triangle meshes of the scene: the revolved profile segment by segment, with rings along the
// profile (as the Rust renderer), and the path tracer's square ground.
#pragma once

#include "common.hpp"
#include "scene.hpp"

#include <vector>

namespace cpp_host {

struct Mesh {
    std::vector<float> vertices;    // x y z per vertex
    std::vector<unsigned> indices;  // three vertices per triangle
};

// One mesh per segment, in order: `steps` vertices around the axis per ring.
std::vector<Mesh> tessellate_profile(const std::vector<Segment> &segments, int steps, float rings_per_unit);

// The square of half-size `half` at height `y` around `centre`, two triangles facing up.
Mesh ground_square(float y, float half, V3 centre);

}  // namespace cpp_host
