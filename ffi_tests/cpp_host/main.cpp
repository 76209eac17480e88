// The C++ Embree host of aniso: builds the cylinder scene of scenes/default.scene in Embree 4,
// traces it, and shades every hit through libaniso's C ABI in SoA batches per tile, as a C++
// renderer would. The image must match `aniso render` (see ffi_tests/run.sh).
//
// With --integrator path it is the reference integration of the BSDFs in a path tracer:
// aniso_bsdf_sample / _eval / _pdf in SoA batches per bounce, the environment (studio or file) sampled
// directly and combined with BSDF sampling by MIS, a diffuse ground, Russian roulette, as
// `aniso render --integrator path` does (compared tile by tile, statistically: check.sh).
//
//   cpp_host        --scene FILE --model NAME|both|all --out FILE.png [--width W --height H] [--threads N]
//                   [--integrator direct|path] [--spp N] [--max-depth N] [--env studio|FILE.hdr|FILE.exr]
//                   [--tile-stats FILE] [--facet-sampling visible|distribution] [--energy-compensation]
//                   [--PARAMETER VALUE ...]
//   cpp_host_plugin --plugin libaniso.so ... (the same options): uses nothing but aniso_plugin()
//
// The models come from the library's registry (aniso_model_count / _info): --model takes a
// model's name or alias (takagi, microfacet, ohira, ggx, ...; default microfacet), `both` (the
// models with local shading, the paper's two) or `all` (every model the integrator can use:
// the direct integrator needs ANISO_FORM_LOCAL_SHADING, the path tracer ANISO_FORM_BSDF).
// With more than one model, each image (and --tile-stats file) is named FILE_<label>.png. The
// scene file names a model's parameters by its name or an alias (one key per model); each
// registry parameter also has an option, its name with - for _ (--a --b --c --p --q --r
// --alpha-u --alpha-v), which overrides the scene file's value. Unlike `aniso render`, Ohira's
// parameters do not follow Takagi's when only Takagi's are given. --facet-sampling and
// --energy-compensation are the path tracer's BSDF flags (aniso_bsdf_new_with_flags), as
// `aniso render` has them.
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
#include <cstdlib>
#include <sstream>
#include <string>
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

// The numbers of `text`, every word one; nothing when a word is not a number.
bool parse_numbers(const std::string &text, std::vector<float> &out) {
    std::istringstream in(text);
    std::string word;
    while (in >> word) {
        char *end = nullptr;
        const float v = std::strtof(word.c_str(), &end);
        if (end == word.c_str() || *end != '\0') return false;
        out.push_back(v);
    }
    return true;
}

// Every model's descriptor, in the registry's order: the scene file's key for it (its name or
// one alias; missing: the registry's defaults; two: an error, as `aniso render` reads the
// file), then the parameters given as options.
std::vector<AnisoModelDesc> model_descs(const Models &models, const Scene &scene, const Options &options) {
    std::vector<AnisoModelDesc> descs;
    for (const AnisoModelInfo &info : models.all()) {
        AnisoModelDesc desc = models.default_desc(info.kind);
        std::vector<std::string> keys;
        for (const std::string &name : Models::names(info))
            if (scene.entries.count(name)) keys.push_back(name);
        if (keys.size() > 1) fail("scene file: " + keys[0] + " and " + keys[1] + " name one model");
        if (keys.size() == 1) {
            std::vector<float> values;
            const bool numbers = parse_numbers(scene.entries.at(keys[0]), values);
            if (!numbers || values.size() != info.parameter_count)
                fail("scene file: " + keys[0] + " needs " + std::to_string(info.parameter_count) + " number(s)");
            desc.parameter_count = info.parameter_count;
            std::copy(values.begin(), values.end(), desc.parameters);
        }
        descs.push_back(desc);
    }
    for (const auto &[option, text] : options.parameters) {
        bool known = false;
        for (size_t m = 0; m < models.all().size(); m++) {
            const AnisoModelInfo &info = models.all()[m];
            for (uint32_t k = 0; k < info.parameter_count; k++) {
                std::string id = info.parameters[k].name;
                std::replace(id.begin(), id.end(), '_', '-');
                if (id != option) continue;
                std::vector<float> value;
                if (!parse_numbers(text, value) || value.size() != 1) fail("--" + option + " needs one number");
                descs[m].parameters[k] = value[0];
                known = true;
            }
        }
        if (!known) fail("unknown option --" + option);
    }
    return descs;
}

// The registry indices of the models --model chose, each with the form the integrator needs.
std::vector<size_t> chosen_models(const Models &models, const std::string &choice, bool path) {
    const AnisoForms needed = path ? ANISO_FORM_BSDF : ANISO_FORM_LOCAL_SHADING;
    std::vector<size_t> chosen;
    for (size_t m = 0; m < models.all().size(); m++) {
        const AnisoModelInfo &info = models.all()[m];
        const bool in_choice = choice == "all" || (choice == "both" && (info.forms & ANISO_FORM_LOCAL_SHADING));
        if (in_choice && (info.forms & needed)) chosen.push_back(m);
    }
    if (choice == "both" || choice == "all") return chosen;
    const AnisoModelInfo &info = models.find(choice);
    if (!(info.forms & needed))
        fail("--model " + choice + ": " + info.name + (path ? " has no BSDF (ANISO_FORM_BSDF)"
                                                          : " has no local shading (ANISO_FORM_LOCAL_SHADING), which "
                                                            "the direct integrator needs; use --integrator path"));
    for (size_t m = 0; m < models.all().size(); m++)
        if (models.all()[m].kind == info.kind) return {m};
    fail("--model " + choice + ": not in the registry");
}

// `path` with `_label` before its extension (one file per model when several are chosen).
std::string with_label(const std::string &path, const std::string &label) {
    if (path.empty()) return path;
    const size_t dot = path.rfind('.'), slash = path.rfind('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + "_" + label;
    return path.substr(0, dot) + "_" + label + path.substr(dot);
}

}  // namespace

int main(int argc, char **argv) {
    const Options options = parse_options(argc, argv);
    const Api api = load_api(options.plugin);
    const Scene scene = load_scene(options.scene, options.width, options.height);
    const Models models(api);
    const bool path = options.integrator == "path";
    const std::vector<AnisoModelDesc> descs = model_descs(models, scene, options);
    const std::vector<size_t> chosen = chosen_models(models, options.model, path);
    const Embree embree(scene_meshes(scene, path));
    for (const size_t m : chosen) {
        const SpecularModel model(api, models.all()[m], descs[m]);
        const bool several = chosen.size() > 1;
        const std::string out = several ? with_label(options.out, model.label()) : options.out;
        if (path) {
            PathOptions path_options = options.path;
            path_options.ground_id = static_cast<unsigned>(scene.segments.size());
            if (several) path_options.tile_stats = with_label(path_options.tile_stats, model.label());
            render_path(api, model, scene, embree, path_options, options.threads, out);
        } else {
            render_direct(api, model, scene, embree, options.threads, out);
        }
    }
    return 0;
}
