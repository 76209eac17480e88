// The C++ Embree host of aniso: builds the cylinder scene of scenes/default.scene in Embree 4,
// traces it, and shades every hit through libaniso's C ABI in SoA batches per tile, as a C++
// renderer would. The image must match `aniso render` (see ffi_tests/run.sh).
//
// With --integrator path it is the reference integration of the BSDFs in a path tracer:
// aniso_bsdf_sample / _eval / _pdf in SoA batches per bounce, the environment (studio or file) sampled
// directly and combined with BSDF sampling by MIS, a diffuse ground, Russian roulette, as
// `aniso render --integrator path` does (compared tile by tile, statistically: check.sh).
//
//   cpp_host        --scene FILE --model microfacet|ohira --out FILE.png [--width W --height H] [--threads N]
//                   [--integrator direct|path] [--spp N] [--max-depth N] [--env studio|FILE.hdr|FILE.exr]
//                   [--tile-stats FILE]
//   cpp_host_plugin --plugin libaniso.so ... (the same options): uses nothing but aniso_plugin()
//
// The files: api (the C ABI, linked or plugin, and the one place of model-specific calls),
// options (this command line), scene (the scene file and camera), tessellation, embree,
// direct and path (the integrators), sampling and environment (the path tracer's), png_output,
// tiles (the thread pool over 16x16 tiles).
#include "api.hpp"
#include "direct.hpp"
#include "embree.hpp"
#include "options.hpp"
#include "path.hpp"
#include "scene.hpp"
#include "tessellation.hpp"

#include <algorithm>
#include <vector>

using namespace cpp_host;

namespace {

// The object's meshes, and for the path tracer a ground just below the lowest point of the
// profile (geometry id: the segment count).
std::vector<Mesh> scene_meshes(const Scene &scene, bool with_ground) {
    std::vector<Mesh> meshes = tessellate_profile(scene.segments, scene.segments_around, scene.rings_per_unit);
    float lowest = INFINITY;
    for (const Segment &segment : scene.segments) lowest = std::min(lowest, std::min(segment.y0, segment.y1));
    const float ground_half = with_ground ? 50.0f * scene.radius : 0.0f;
    if (ground_half > 0.0f) meshes.push_back(ground_square(lowest - 1e-3f * scene.radius, ground_half, scene.centre));
    return meshes;
}

}  // namespace

int main(int argc, char **argv) {
    const Options options = parse_options(argc, argv);
    const Api api = load_api(options.plugin);
    const Scene scene = load_scene(options.scene, options.width, options.height);
    const SpecularModel model(api, options.model, scene.microfacet, scene.ohira);
    const bool path = options.integrator == "path";
    const Embree embree(scene_meshes(scene, path));
    if (path) {
        PathOptions path_options = options.path;
        path_options.ground_id = static_cast<unsigned>(scene.segments.size());
        render_path(api, model, scene, embree, path_options, options.threads, options.out);
    } else {
        render_direct(api, model, scene, embree, options.threads, options.out);
    }
    return 0;
}
