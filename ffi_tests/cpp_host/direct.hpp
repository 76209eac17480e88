// The direct integrator: one camera ray per pixel and one shadow ray to the directional light,
// every hit shaded through the C ABI's material batches per tile, as `aniso render` renders;
// it prints the highlight centres of the top and the side.
#pragma once

#include "api.hpp"
#include "embree.hpp"
#include "scene.hpp"

#include <string>

namespace cpp_host {

// Renders on `threads` threads, writes `out` and prints the lines scripts parse.
void render_direct(const Api &api, const SpecularModel &model, const Scene &scene, const Embree &embree,
                   unsigned threads, const std::string &out);

}  // namespace cpp_host
