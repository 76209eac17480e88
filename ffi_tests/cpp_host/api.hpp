// libaniso's C ABI as the host reaches it: linked (cpp_host) or through the table of a
// dlopen()ed plugin (cpp_host_plugin), and the SoA columns its batches read and write.
#pragma once

#include "common.hpp"

#include <aniso.h>

#include <cstddef>
#include <string>
#include <vector>

namespace cpp_host {

// The entry points that depend on the specular model; only `SpecularModel` calls them.
struct ModelEntryPoints {
    AnisoStatus (*microfacet_eval)(const AnisoMicrofacetParams *, const AnisoShadingSoa *, size_t, float *);
    AnisoStatus (*ohira_eval)(const AnisoOhiraParams *, const AnisoShadingSoa *, size_t, float *);
    AnisoStatus (*material_new_metal)(const AnisoSpecular *, AnisoVec3, AnisoMaterial **);
    AnisoStatus (*bsdf_new_metal)(const AnisoSpecular *, AnisoMetal, AnisoBsdf **);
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

// The scene's specular model: every C ABI call that depends on which model it is (parameters,
// AnisoSpecular, the model's eval, creating materials and BSDFs) goes through here.
class SpecularModel {
  public:
    // `name` microfacet or ohira; the parameters three numbers each (a b c, p q r).
    SpecularModel(const Api &api, const std::string &name, const std::vector<float> &microfacet,
                  const std::vector<float> &ohira);
    const std::string &name() const { return name_; }
    // A metal material (the direct integrator's) of specular colour `f0`; free with material_free.
    AnisoMaterial *new_metal_material(V3 f0) const;
    // The path tracer's conductor, aluminium; free with bsdf_free.
    AnisoBsdf *new_aluminium_bsdf() const;
    // The specular factor alone of every point of `shading`.
    void eval(const AnisoShadingSoa &shading, size_t n, float *factor) const;

  private:
    const Api &api_;
    std::string name_;
    AnisoSpecular specular_{};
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
