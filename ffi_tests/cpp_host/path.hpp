// The path integrator, the reference integration of the BSDFs: aniso_bsdf_sample and
// aniso_bsdf_eval_pdf in SoA batches per bounce, the environment (studio or file) sampled
// directly and combined with BSDF sampling by MIS, a diffuse ground, Russian roulette, as
// `aniso render --integrator path` does (compared tile by tile, statistically: check.sh).
#pragma once

#include "api.hpp"
#include "embree.hpp"
#include "scene.hpp"

#include <string>

namespace cpp_host {

struct PathOptions {
    int spp = 64, max_depth = 5, roulette_depth = 3;
    float ground_albedo = 0.18f;
    unsigned ground_id = 0;  // the ground's geometry id
    std::string env = "studio";
    std::string tile_stats;  // a file for each tile's channel means and standard errors, or none
    AnisoBsdfFlags bsdf_flags = 0;  // --facet-sampling distribution, --energy-compensation
};

// Renders on `threads` threads, writes `out` (and the tile statistics) and prints the lines
// scripts parse.
void render_path(const Api &api, const SpecularModel &model, const Scene &scene, const Embree &embree,
                 const PathOptions &options, unsigned threads, const std::string &out);

}  // namespace cpp_host
