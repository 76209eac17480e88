/* The README's C quick start: eq. 9 over a batch, then a BSDF's samples. */
#include <aniso.h>
#include <stdio.h>

int main(void) {
    /* Structure of arrays: one float array per component, any length; no unit length needed. */
    float zero[2] = {0, 0}, one[2] = {1, 1}, lx[2] = {1, -1}, ly[2] = {1.2f, 1.2f}, lz[2] = {0.4f, 0.4f};
    float ex[2] = {0.2f, 0.2f}, ey[2] = {0.9f, 0.9f};
    AnisoShadingSoa in = {{zero, one, zero}, {one, zero, zero}, {lx, ly, lz}, {ex, ey, one}}; /* N, T, L, E */

    AnisoMicrofacetParams params = {1.0f, 4.0f, 40.0f}; /* a, b, c of eq. 6 */
    float phi[2];
    AnisoStatus s = aniso_microfacet_eval(&params, &in, 2, phi); /* phi[i] = phi(H), eq. 9 */
    if (s != ANISO_STATUS_OK) {
        fprintf(stderr, "aniso: %s\n", aniso_status_message(s));
        return 1;
    }

    /* A steel BSDF: draw light directions from the eye's with two uniform numbers each. */
    AnisoSpecular model = {.model = ANISO_MODEL_MICROFACET, .microfacet = params};
    AnisoBsdf *steel = NULL;
    if (aniso_bsdf_new_metal(&model, ANISO_METAL_STEEL, &steel) != ANISO_STATUS_OK) return 1;
    float u1[2] = {0.1f, 0.6f}, u2[2] = {0.3f, 0.7f}, ox[2], oy[2], oz[2], pdf[2], wr[2], wg[2], wb[2];
    AnisoSampleSoa draw = {{zero, one, zero}, {one, zero, zero}, {ex, ey, one}, u1, u2};
    AnisoSampleOut out = {{ox, oy, oz}, pdf, {wr, wg, wb}}; /* weight = f |n.L| / pdf */
    s = aniso_bsdf_sample(steel, &draw, 2, &out);
    aniso_bsdf_free(steel);
    for (int i = 0; i < 2; i++) printf("phi %g, sample pdf %g, weight %g\n", phi[i], pdf[i], wr[i]);
    return s == ANISO_STATUS_OK ? 0 : 1;
}
