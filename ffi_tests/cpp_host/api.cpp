// Compiled once per program: with ANISO_HOST_LINKED (cpp_host) the table holds the linked
// library's functions, without it (cpp_host_plugin) those of the dlopen()ed plugin.
#include "api.hpp"

#include <dlfcn.h>

#include <cstddef>

namespace cpp_host {

namespace {

#ifdef ANISO_HOST_LINKED
Api linked_api() {
    Api api{};
    api.model = {aniso_model_count, aniso_model_info,  aniso_model_find,        aniso_model_default,
                 aniso_model_eval,  aniso_fresnel_metal, aniso_bsdf_new, aniso_material_new_metal,
                 aniso_bsdf_new_with_flags};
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
    if (!plugin || plugin->abi_version != ANISO_ABI_VERSION)
        fail("the plugin's ABI version does not match this host's header");
    // Later versions append fields: the host needs the table up to 0.3's, the model registry's
    // (model_count to bsdf_new, the last it uses).
    const size_t needed = offsetof(AnisoPlugin, bsdf_new) + sizeof(plugin->bsdf_new);
    if (plugin->struct_size < needed)
        fail("the plugin's table (" + std::to_string(plugin->struct_size) + " bytes, aniso " +
             std::string(plugin->version ? plugin->version : "?") + ") lacks the model registry's entries " +
             "model_count..bsdf_new, which this host needs (" + std::to_string(needed) + " bytes, aniso 0.3 on)");
    Api api{};
    api.model = {plugin->model_count, plugin->model_info, plugin->model_find,  plugin->model_default,
                 plugin->model_eval,  plugin->fresnel_metal, plugin->bsdf_new, plugin->material_new_metal,
                 nullptr};
    // Entries past `needed` are read only where the table holds them.
    if (plugin->struct_size >= offsetof(AnisoPlugin, bsdf_new_with_flags) + sizeof(plugin->bsdf_new_with_flags))
        api.model.bsdf_new_with_flags = plugin->bsdf_new_with_flags;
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

Models::Models(const Api &api) : api_(api) {
    const uint32_t count = api.model.model_count();
    for (uint32_t i = 0; i < count; i++) {
        AnisoModelInfo info{};
        check(api, api.model.model_info(i, &info), "model info");
        infos_.push_back(info);
    }
}

std::vector<std::string> Models::names(const AnisoModelInfo &info) {
    std::vector<std::string> names{info.name};
    for (uint32_t i = 0; i < info.alias_count; i++) names.emplace_back(info.aliases[i]);
    return names;
}

const AnisoModelInfo &Models::find(const std::string &name) const {
    AnisoModel kind = 0;
    if (api_.model.model_find(name.c_str(), &kind) == ANISO_STATUS_OK) {
        for (const AnisoModelInfo &info : infos_)
            if (info.kind == kind) return info;
    }
    std::string accepted;
    for (const AnisoModelInfo &info : infos_)
        for (const std::string &each : names(info)) accepted += each + ", ";
    fail("unknown model " + name + " (the library's: " + accepted + "or both, all)");
}

AnisoModelDesc Models::default_desc(AnisoModel kind) const {
    AnisoModelDesc desc{};
    check(api_, api_.model.model_default(kind, &desc), "model default");
    return desc;
}

SpecularModel::SpecularModel(const Api &api, const AnisoModelInfo &info, const AnisoModelDesc &desc)
    : api_(api), info_(info), desc_(desc), name_(info.name), label_(info.label) {}

AnisoMaterial *SpecularModel::new_metal_material(V3 f0) const {
    // The material has no descriptor-based constructor yet: aniso_material_new_metal takes the
    // ABI 1 AnisoSpecular, which holds the paper's two models only. This is the one place that
    // names models; it goes when the material gains a constructor from an AnisoModelDesc.
    AnisoSpecular specular{};
    specular.model = desc_.kind;
    const float *p = desc_.parameters;
    if (desc_.kind == ANISO_MODEL_TAKAGI) specular.microfacet = {p[0], p[1], p[2]};
    else if (desc_.kind == ANISO_MODEL_OHIRA) specular.ohira = {p[0], p[1], p[2]};
    else fail("model " + name_ + ": the C ABI's material takes the paper's two models only");
    AnisoMaterial *material = nullptr;
    check(api_, api_.model.material_new_metal(&specular, AnisoVec3{f0.x, f0.y, f0.z}, &material), "material");
    return material;
}

AnisoBsdf *SpecularModel::new_aluminium_bsdf(AnisoBsdfFlags flags) const {
    AnisoFresnelDesc fresnel{};
    check(api_, api_.model.fresnel_metal(ANISO_METAL_ALUMINIUM, &fresnel), "fresnel");
    AnisoBsdf *bsdf = nullptr;
    if (flags == 0) check(api_, api_.model.bsdf_new(&desc_, &fresnel, &bsdf), "bsdf");
    else if (!api_.model.bsdf_new_with_flags) fail("--facet-sampling and --energy-compensation need aniso 0.4 on");
    else check(api_, api_.model.bsdf_new_with_flags(&desc_, &fresnel, flags, &bsdf), "bsdf");
    return bsdf;
}

void SpecularModel::eval(const AnisoShadingSoa &shading, size_t n, float *factor) const {
    check(api_, api_.model.model_eval(&desc_, &shading, n, factor), "eval");
}

}  // namespace cpp_host
