// The README's C++ quick start: a BSDF through aniso's CMake package, owned by a unique_ptr.
#include <aniso.h>

#include <cstdio>
#include <memory>
#include <vector>

int main() {
    AnisoSpecular model{};
    model.model = ANISO_MODEL_MICROFACET;
    model.microfacet = {1.0f, 4.0f, 40.0f};  // a, b, c of eq. 6
    AnisoBsdf *raw = nullptr;
    if (aniso_bsdf_new_metal(&model, ANISO_METAL_ALUMINIUM, &raw) != ANISO_STATUS_OK) return 1;
    std::unique_ptr<AnisoBsdf, decltype(&aniso_bsdf_free)> bsdf(raw, aniso_bsdf_free);

    // f and pdf of three light directions at once (structure of arrays; normal y, tangent x).
    std::vector<float> zero(3, 0.0f), one(3, 1.0f), lx{-0.2f, 0.0f, 0.2f}, lz(3, -0.5f), ez(3, 0.5f);
    AnisoShadingSoa in{{zero.data(), one.data(), zero.data()}, {one.data(), zero.data(), zero.data()},
                       {lx.data(), one.data(), lz.data()}, {zero.data(), one.data(), ez.data()}};
    std::vector<float> r(3), g(3), b(3), pdf(3);
    AnisoSoa3Mut f{r.data(), g.data(), b.data()};
    AnisoStatus s = aniso_bsdf_eval_pdf(bsdf.get(), &in, 3, &f, pdf.data());
    std::printf("%s: f = (%g, %g, %g), pdf = %g at the mirror direction\n", aniso_status_message(s), r[1], g[1],
                b[1], pdf[1]);
    return s == ANISO_STATUS_OK && r[1] > 0.0f && pdf[1] > 0.0f ? 0 : 1;
}
