// Compiled once per program: with ANISO_HOST_LINKED (cpp_host) the table holds the linked
// library's functions, without it (cpp_host_plugin) those of the dlopen()ed plugin.
#include "api.hpp"

#include <dlfcn.h>

namespace cpp_host {

namespace {

#ifdef ANISO_HOST_LINKED
Api linked_api() {
    Api api{};
    api.model = {aniso_microfacet_eval, aniso_ohira_eval, aniso_material_new_metal, aniso_bsdf_new_metal};
    api.material_free = aniso_material_free;
    api.material_shade = aniso_material_shade;
    api.tangents_spun = aniso_tangents_spun;
    api.status_message = aniso_status_message;
    api.bsdf_free = aniso_bsdf_free;
    api.bsdf_eval_pdf = aniso_bsdf_eval_pdf;
    api.bsdf_sample = aniso_bsdf_sample;
    api.version = aniso_version_string();
    api.binding = "linked";
    return api;
}
#else
Api plugin_api(const std::string &path) {
    void *library = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!library) fail(std::string("dlopen: ") + dlerror());
    using Entry = const AnisoPlugin *(*)();
    auto entry = reinterpret_cast<Entry>(dlsym(library, "aniso_plugin"));
    if (!entry) fail("the library has no aniso_plugin symbol");
    const AnisoPlugin *plugin = entry();
    if (!plugin || plugin->abi_version != ANISO_ABI_VERSION || plugin->struct_size < sizeof(AnisoPlugin))
        fail("the plugin's ABI version or table size does not match this host's header");
    Api api{};
    api.model = {plugin->microfacet_eval, plugin->ohira_eval, plugin->material_new_metal, plugin->bsdf_new_metal};
    api.material_free = plugin->material_free;
    api.material_shade = plugin->material_shade;
    api.tangents_spun = plugin->tangents_spun;
    api.status_message = plugin->status_message;
    api.bsdf_free = plugin->bsdf_free;
    api.bsdf_eval_pdf = plugin->bsdf_eval_pdf;
    api.bsdf_sample = plugin->bsdf_sample;
    api.version = plugin->version;
    api.binding = "plugin";
    return api;
}
#endif

}  // namespace

Api load_api(const std::string &plugin) {
#ifdef ANISO_HOST_LINKED
    if (!plugin.empty()) fail("this build links libaniso; use cpp_host_plugin for --plugin");
    return linked_api();
#else
    if (plugin.empty()) fail("--plugin path/to/libaniso.so is required");
    return plugin_api(plugin);
#endif
}

void check(const Api &api, AnisoStatus status, const char *what) {
    if (status != ANISO_STATUS_OK) fail(std::string(what) + ": " + api.status_message(status));
}

SpecularModel::SpecularModel(const Api &api, const std::string &name, const std::vector<float> &microfacet,
                             const std::vector<float> &ohira)
    : api_(api), name_(name) {
    specular_.model = name == "microfacet" ? ANISO_MODEL_MICROFACET : ANISO_MODEL_OHIRA;
    specular_.microfacet = {microfacet.at(0), microfacet.at(1), microfacet.at(2)};
    specular_.ohira = {ohira.at(0), ohira.at(1), ohira.at(2)};
}

AnisoMaterial *SpecularModel::new_metal_material(V3 f0) const {
    AnisoMaterial *material = nullptr;
    check(api_, api_.model.material_new_metal(&specular_, AnisoVec3{f0.x, f0.y, f0.z}, &material), "material");
    return material;
}

AnisoBsdf *SpecularModel::new_aluminium_bsdf() const {
    AnisoBsdf *bsdf = nullptr;
    check(api_, api_.model.bsdf_new_metal(&specular_, ANISO_METAL_ALUMINIUM, &bsdf), "bsdf");
    return bsdf;
}

void SpecularModel::eval(const AnisoShadingSoa &shading, size_t n, float *factor) const {
    if (specular_.model == ANISO_MODEL_MICROFACET)
        check(api_, api_.model.microfacet_eval(&specular_.microfacet, &shading, n, factor), "eval");
    else
        check(api_, api_.model.ohira_eval(&specular_.ohira, &shading, n, factor), "eval");
}

}  // namespace cpp_host
