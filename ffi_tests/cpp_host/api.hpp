// libaniso's C ABI as the host reaches it: linked (cpp_host) or through the table of a
// dlopen()ed plugin (cpp_host_plugin), and the SoA columns its batches read and write.
#pragma once

#include "common.hpp"

#include <aniso.h>

#include <cstddef>
#include <string>
#include <vector>

namespace cpp_host {

// The entry points that depend on the specular model; only `Models` and `SpecularModel`
// call them. Every model goes through the registry's generic calls (0.3); the material alone
// still takes the ABI 1 `AnisoSpecular` (it has no descriptor-based constructor yet).
struct ModelEntryPoints {
    uint32_t (*model_count)(void);
    AnisoStatus (*model_info)(uint32_t, AnisoModelInfo *);
    AnisoStatus (*model_find)(const char *, AnisoModel *);
    AnisoStatus (*model_default)(AnisoModel, AnisoModelDesc *);
    AnisoStatus (*model_eval)(const AnisoModelDesc *, const AnisoShadingSoa *, size_t, float *);
    AnisoStatus (*fresnel_metal)(AnisoMetal, AnisoFresnelDesc *);
    AnisoStatus (*bsdf_new)(const AnisoModelDesc *, const AnisoFresnelDesc *, AnisoBsdf **);
    AnisoStatus (*material_new_metal)(const AnisoSpecular *, AnisoVec3, AnisoMaterial **);
    // 0.4; NULL when a plugin's table is older (then only flags 0 can be asked for).
    AnisoStatus (*bsdf_new_with_flags)(const AnisoModelDesc *, const AnisoFresnelDesc *, AnisoBsdfFlags,
                                       AnisoBsdf **);
};

// The entry points the host uses: from the linked library or from the plugin table.
struct Api {
    ModelEntryPoints model;
    void (*material_free)(AnisoMaterial *);
    AnisoStatus (*material_shade)(const AnisoMaterial *, const AnisoShadingSoa *, size_t, const AnisoSoa3Mut *);
    AnisoStatus (*tangents_spun)(const AnisoSpunField *, const AnisoSoa3 *, const AnisoSoa3 *, size_t,
                                 const AnisoSoa3Mut *);
    const char *(*status_message)(AnisoStatus);
    void (*bsdf_free)(AnisoBsdf *);
    AnisoStatus (*bsdf_eval_pdf)(const AnisoBsdf *, const AnisoShadingSoa *, size_t, const AnisoSoa3Mut *, float *);
    AnisoStatus (*bsdf_sample)(const AnisoBsdf *, const AnisoSampleSoa *, size_t, const AnisoSampleOut *);
    const char *version;
    const char *binding;  // "linked" or "plugin", as the host prints it
};

// The linked library (cpp_host; `plugin` must be empty) or the plugin at `plugin`
// (cpp_host_plugin; required).
Api load_api(const std::string &plugin);

// Exits with the library's message unless `status` is ANISO_STATUS_OK.
void check(const Api &api, AnisoStatus status, const char *what);

// The library's models, from its registry (aniso_model_count / aniso_model_info): names,
// aliases, labels, parameters, defaults and forms.
class Models {
  public:
    explicit Models(const Api &api);
    const std::vector<AnisoModelInfo> &all() const { return infos_; }
    // The model `name` names (a name or an alias, through aniso_model_find); exits naming the
    // accepted names when none does.
    const AnisoModelInfo &find(const std::string &name) const;
    // `kind`'s descriptor with its default parameters (aniso_model_default).
    AnisoModelDesc default_desc(AnisoModel kind) const;
    // Every name `--model` and the scene file accept for the model: its name, then its aliases.
    static std::vector<std::string> names(const AnisoModelInfo &info);

  private:
    const Api &api_;
    std::vector<AnisoModelInfo> infos_;
};

// One model of the scene with its parameters: every C ABI call that depends on which model it
// is (its eval, creating materials and BSDFs) goes through here.
class SpecularModel {
  public:
    SpecularModel(const Api &api, const AnisoModelInfo &info, const AnisoModelDesc &desc);
    // The registry's label: the name in output file names and printed lines.
    const std::string &label() const { return label_; }
    const std::string &name() const { return name_; }
    bool has_form(AnisoForms form) const { return (info_.forms & form) != 0; }
    // A metal material (the direct integrator's) of specular colour `f0`; free with material_free.
    AnisoMaterial *new_metal_material(V3 f0) const;
    // The path tracer's conductor, aluminium, with the options `flags` (ANISO_BSDF_FLAG_*);
    // free with bsdf_free.
    AnisoBsdf *new_aluminium_bsdf(AnisoBsdfFlags flags) const;
    // The local-shading factor alone of every point of `shading` (aniso_model_eval).
    void eval(const AnisoShadingSoa &shading, size_t n, float *factor) const;

  private:
    const Api &api_;
    AnisoModelInfo info_;
    AnisoModelDesc desc_;
    std::string name_, label_;
};

// SoA columns of 3-vectors for the C ABI's batches.
struct Soa3 {
    std::vector<float> x, y, z;
    void push(V3 v) {
        x.push_back(v.x);
        y.push_back(v.y);
        z.push_back(v.z);
    }
    // `n` zero vectors, to be written by the library.
    void resize(size_t n) {
        x.assign(n, 0.0f);
        y.assign(n, 0.0f);
        z.assign(n, 0.0f);
    }
    V3 at(size_t i) const { return {x[i], y[i], z[i]}; }
    AnisoSoa3 in() const { return {x.data(), y.data(), z.data()}; }
    AnisoSoa3Mut out() { return {x.data(), y.data(), z.data()}; }
    size_t size() const { return x.size(); }
};

}  // namespace cpp_host
