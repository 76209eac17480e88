/* The C smoke test of libaniso: every entry point, every error path, and the results
 * checked against an independent reference: the paper's textbook formulas (eq. 5, 9, 7)
 * evaluated in double precision by this program.
 * Usage: smoke */
#include "aniso.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int passed = 0;
static int failed = 0;

#define CHECK(cond)                                                            \
    do {                                                                       \
        if (cond) {                                                            \
            passed++;                                                          \
        } else {                                                               \
            failed++;                                                          \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
        }                                                                      \
    } while (0)

#define COLUMNS 20 /* 12 inputs, phi, rho, plastic rgb, metal rgb */

/* ---- The independent reference: the paper's textbook formulas in double precision. ---- */

typedef struct { double x, y, z; } D3;

static D3 d3(double x, double y, double z) { D3 v; v.x = x; v.y = y; v.z = z; return v; }
static D3 add(D3 a, D3 b) { return d3(a.x + b.x, a.y + b.y, a.z + b.z); }
static D3 scale(D3 a, double s) { return d3(a.x * s, a.y * s, a.z * s); }
static double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static D3 cross(D3 a, D3 b) { return d3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x); }
/* Unit vector, or 0 for a zero or non-finite one. */
static int unit(D3 a, D3 *out) {
    double len = sqrt(dot(a, a));
    if (!isfinite(len) || len == 0.0) return 0;
    *out = scale(a, 1.0 / len);
    return 1;
}

/* Section 3's frame: w = N, u the tangent projected into the tangent plane, v = w x u. */
static int frame(D3 n, D3 t, D3 *u, D3 *v, D3 *w) {
    if (!unit(n, w) || !unit(t, u)) return 0;
    if (!unit(add(*u, scale(*w, -dot(*u, *w))), u) || fabs(dot(*u, *w)) > 1e-9) return 0;
    *v = cross(*w, *u);
    return 1;
}

/* Eq. 9 with the appendix's h_w <= 0 -> 0, for unit H = normalize(L/|L| + E/|E|). */
static double textbook_phi(double a, double b, double c, D3 n, D3 t, D3 l, D3 e) {
    D3 u, v, w, h;
    double hu, hv, hw;
    if (!frame(n, t, &u, &v, &w) || !unit(l, &l) || !unit(e, &e) || !unit(add(l, e), &h)) return 0.0;
    hu = dot(h, u); hv = dot(h, v); hw = dot(h, w);
    if (hw <= 0.0) return 0.0;
    return 2.0 * (hw / c) / ((hu / a) * (hu / a) + (hv / b) * (hv / b) + (hw / c) * (hw / c));
}

/* Eq. 1-5: R = 2(N.L)N - L, W = R, V = W x M, U = V x W; the chord along E (e_w > 0).
 * Where R is parallel to M, V = W x N (the library's documented fallback). */
static double textbook_rho(double p, double q, double r, D3 n, D3 t, D3 l, D3 e) {
    D3 u, v, w, big_u, big_v, big_w;
    double eu, ev, ew;
    if (!frame(n, t, &u, &v, &w) || !unit(l, &l) || !unit(e, &e)) return 0.0;
    big_w = add(scale(w, 2.0 * dot(w, l)), scale(l, -1.0));
    if (!unit(big_w, &big_w)) return 0.0;
    if (!unit(cross(big_w, u), &big_v) && !unit(cross(big_w, w), &big_v)) return 0.0;
    big_u = cross(big_v, big_w);
    eu = dot(e, big_u); ev = dot(e, big_v); ew = dot(e, big_w);
    if (ew <= 0.0) return 0.0;
    return 2.0 * (ew / r) / ((eu / p) * (eu / p) + (ev / q) * (ev / q) + (ew / r) * (ew / r));
}

/* Eq. 7 with the presets' constants (d = 0.05, k_d = 0.9, k = 0.9 / peak), cos(theta) clamped,
 * the specular term only where N.L > 0 and N.E > 0. */
static void textbook_shade(double factor, double peak, const double cd[3], const double cs[3], D3 n, D3 l, D3 e,
                           double rgb[3]) {
    D3 un, ul, ue;
    double cos_theta = 0.0, lit, k = 0.9 / peak;
    int c, ok = unit(n, &un) && unit(l, &ul) && unit(e, &ue);
    if (ok) cos_theta = dot(un, ul) > 0.0 ? dot(un, ul) : 0.0;
    lit = 0.05 + 0.9 * cos_theta;
    for (c = 0; c < 3; c++) {
        double specular = ok && dot(un, ul) > 0.0 && dot(un, ue) > 0.0 ? k * factor * cs[c] : 0.0;
        rgb[c] = lit * (cd[c] + specular);
    }
}

/* The test's points: the cylinder's top and side (section 4.2) under one distant light and eye,
 * with the spun field's tangent, then degenerate points (zero, NaN, infinite, parallel, below). */
static size_t make_points(float *columns[COLUMNS], size_t capacity) {
    const float light[3] = {1.0f, 1.2f, 0.4f}, eye[3] = {0.6f, 2.7f, 3.0f};
    float rows[160][12];
    size_t count = 0, i;
    int k, c;
    for (k = 0; k < 61; k++) {
        float theta = (float)k * 0.1031f, s = sinf(theta), co = cosf(theta);
        float top[12] = {0, 1, 0, -s, 0, co, 0, 0, 0, 0, 0, 0};
        float side[12] = {co, 0, s, -s, 0, co, 0, 0, 0, 0, 0, 0};
        memcpy(rows[count++], top, sizeof top);
        memcpy(rows[count++], side, sizeof side);
    }
    for (i = 0; i < count; i++)
        for (c = 0; c < 3; c++) { rows[i][6 + c] = light[c]; rows[i][9 + c] = eye[c]; }
    {
        float degenerate[6][12] = {
            {0, 0, 0, 1, 0, 0, 1.0f, 1.2f, 0.4f, 0.2f, 0.9f, 1.0f},
            {0, 1, 0, NAN, 0, 1, 1.0f, 1.2f, 0.4f, 0.2f, 0.9f, 1.0f},
            {0, 1, 0, 1, 0, 0, INFINITY, 1, 0, 0.2f, 0.9f, 1.0f},
            {0, 1, 0, 0, 2, 0, 1.0f, 1.2f, 0.4f, 0.2f, 0.9f, 1.0f},
            {0, 1, 0, 1, 0, 0, 0, -1, 0.3f, 0.2f, 0.9f, 1.0f},
            {0, 1, 0, 1, 0, 0, 0.3f, 0.8f, 0.1f, -0.3f, -0.8f, -0.1f}, /* light opposite the eye */
        };
        for (k = 0; k < 6; k++) memcpy(rows[count++], degenerate[k], sizeof degenerate[k]);
    }
    if (count > capacity) return 0;
    for (i = 0; i < count; i++)
        for (c = 0; c < 12; c++) columns[c][i] = rows[i][c];
    for (i = 0; i < count; i++) {
        D3 n = d3(columns[0][i], columns[1][i], columns[2][i]), t = d3(columns[3][i], columns[4][i], columns[5][i]);
        D3 l = d3(columns[6][i], columns[7][i], columns[8][i]), e = d3(columns[9][i], columns[10][i], columns[11][i]);
        const double plastic[3] = {0.8, 0.3, 0.1}, white[3] = {1, 1, 1}, black[3] = {0, 0, 0}, metal[3] = {0.9, 0.8, 0.6};
        double phi = textbook_phi(1.0, 4.0, 40.0, n, t, l, e), rho = textbook_rho(1.0, 4.0, 20.0, n, t, l, e), rgb[3];
        columns[12][i] = (float)phi;
        columns[13][i] = (float)rho;
        textbook_shade(phi, 80.0, plastic, white, n, l, e, rgb);
        for (c = 0; c < 3; c++) columns[14 + c][i] = (float)rgb[c];
        textbook_shade(rho, 40.0, black, metal, n, l, e, rgb);
        for (c = 0; c < 3; c++) columns[17 + c][i] = (float)rgb[c];
    }
    return count;
}

/* The stated bound against the f64 textbook: 1e-5 relative, or 1e-5 of the lobe's peak near zero. */
static int close_to(float got, float want, float peak) {
    float bound = 1e-5f * (fabsf(want) > peak ? fabsf(want) : peak);
    return isfinite(got) && got >= 0.0f && fabsf(got - want) <= bound;
}

static AnisoSoa3 soa(float *const columns[COLUMNS], int first) {
    AnisoSoa3 s;
    s.x = columns[first];
    s.y = columns[first + 1];
    s.z = columns[first + 2];
    return s;
}

static AnisoVec3 vec3_at(float *const columns[COLUMNS], int first, size_t i) {
    AnisoVec3 v;
    v.x = columns[first][i];
    v.y = columns[first + 1][i];
    v.z = columns[first + 2][i];
    return v;
}

/* Run with ANISO_SIMD set to a level this CPU cannot run: every batch entry point that
 * dispatches says ANISO_STATUS_UNSUPPORTED and writes nothing. */
static int unsupported_level(void) {
    float one[1] = {1.0f}, zero[1] = {0.0f}, out[1] = {7.0f}, g[1] = {7.0f}, b[1] = {7.0f};
    AnisoMicrofacetParams mp = {1.0f, 4.0f, 40.0f};
    AnisoOhiraParams op = {1.0f, 4.0f, 20.0f};
    AnisoSpecular micro = {ANISO_MODEL_MICROFACET, {1.0f, 4.0f, 40.0f}, {1.0f, 4.0f, 20.0f}};
    AnisoVec3 grey = {0.5f, 0.5f, 0.5f};
    AnisoMaterial *material = NULL;
    AnisoShadingSoa in;
    AnisoSoa3Mut rgb;
    AnisoMicrofacetParams bad = {0.0f, 4.0f, 40.0f};
    in.normal.x = zero; in.normal.y = one; in.normal.z = zero;
    in.tangent.x = one; in.tangent.y = zero; in.tangent.z = zero;
    in.light = in.normal;
    in.view = in.normal;
    rgb.x = out; rgb.y = g; rgb.z = b;
    CHECK(aniso_microfacet_eval(&mp, &in, 1, out) == ANISO_STATUS_UNSUPPORTED);
    CHECK(aniso_ohira_eval(&op, &in, 1, out) == ANISO_STATUS_UNSUPPORTED);
    /* Parameters are checked before the level. */
    CHECK(aniso_microfacet_eval(&bad, &in, 1, out) == ANISO_STATUS_INVALID_PARAMETERS);
    CHECK(aniso_material_new_metal(&micro, grey, &material) == ANISO_STATUS_OK);
    CHECK(aniso_material_shade(material, &in, 1, &rgb) == ANISO_STATUS_UNSUPPORTED);
    CHECK(out[0] == 7.0f && g[0] == 7.0f && b[0] == 7.0f);
    CHECK(strstr(aniso_status_message(ANISO_STATUS_UNSUPPORTED), "ANISO_SIMD") != NULL);
    /* The single-point functions run the scalar reference and need no level. */
    CHECK(aniso_microfacet_eval_one(&mp, grey, grey, grey, grey, out) == ANISO_STATUS_OK);
    aniso_material_free(material);
    printf("unsupported level: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}

int main(int argc, char **argv) {
    enum { CAPACITY = 160 };
    size_t n, i;
    int c;
    float *columns[COLUMNS];
    float *out, *rgb[3];
    AnisoShadingSoa in;
    AnisoMicrofacetParams mp = {1.0f, 4.0f, 40.0f};
    AnisoOhiraParams op = {1.0f, 4.0f, 20.0f};
    AnisoStatus status;

    if (argc == 2 && strcmp(argv[1], "unsupported") == 0) return unsupported_level();
    if (argc != 1) {
        fprintf(stderr, "usage: smoke [unsupported]\n");
        return 2;
    }
    for (c = 0; c < COLUMNS; c++) columns[c] = malloc(CAPACITY * sizeof(float));
    n = make_points(columns, CAPACITY);
    if (n == 0) {
        fprintf(stderr, "too many test points\n");
        return 2;
    }
    out = malloc(n * sizeof(float));
    for (c = 0; c < 3; c++) rgb[c] = malloc(n * sizeof(float));
    in.normal = soa(columns, 0);
    in.tangent = soa(columns, 3);
    in.light = soa(columns, 6);
    in.view = soa(columns, 9);

    /* The reference itself: light opposite the eye gives 0; the points cover real highlights. */
    CHECK(columns[12][n - 1] == 0.0f && columns[13][n - 1] == 0.0f);
    {
        float brightest = 0.0f;
        size_t lit = 0;
        for (i = 0; i < n; i++) {
            brightest = columns[12][i] > brightest ? columns[12][i] : brightest;
            lit += columns[12][i] > 0.0f;
        }
        CHECK(brightest > 0.01f * 80.0f && lit > n / 2);
    }

    /* Version and messages. */
    {
        char expected[32];
        sprintf(expected, "%d.%d.%d", ANISO_VERSION_MAJOR, ANISO_VERSION_MINOR, ANISO_VERSION_PATCH);
        CHECK(strcmp(aniso_version_string(), expected) == 0);
        CHECK(strcmp(aniso_status_message(ANISO_STATUS_OK), "ok") == 0);
        CHECK(aniso_status_message(ANISO_STATUS_NULL_POINTER) != NULL);
        CHECK(aniso_status_message(ANISO_STATUS_INVALID_PARAMETERS) != NULL);
        CHECK(aniso_status_message(ANISO_STATUS_INVALID_ARGUMENT) != NULL);
        CHECK(aniso_status_message(ANISO_STATUS_UNSUPPORTED) != NULL && ANISO_STATUS_UNSUPPORTED == 4);
        CHECK(aniso_status_message(ANISO_STATUS_PANIC) != NULL);
        CHECK(strcmp(aniso_status_message(12345), "unknown status code") == 0);
    }

    /* Batches against the Rust reference. */
    status = aniso_microfacet_eval(&mp, &in, n, out);
    CHECK(status == ANISO_STATUS_OK);
    for (i = 0; i < n; i++) CHECK(close_to(out[i], columns[12][i], 80.0f));
    status = aniso_ohira_eval(&op, &in, n, out);
    CHECK(status == ANISO_STATUS_OK);
    for (i = 0; i < n; i++) CHECK(close_to(out[i], columns[13][i], 40.0f));
    for (i = 0; i < n; i++) {
        float one = -1.0f;
        CHECK(aniso_microfacet_eval_one(&mp, vec3_at(columns, 0, i), vec3_at(columns, 3, i), vec3_at(columns, 6, i),
                                        vec3_at(columns, 9, i), &one) == ANISO_STATUS_OK);
        CHECK(close_to(one, columns[12][i], 80.0f));
        CHECK(aniso_ohira_eval_one(&op, vec3_at(columns, 0, i), vec3_at(columns, 3, i), vec3_at(columns, 6, i),
                                   vec3_at(columns, 9, i), &one) == ANISO_STATUS_OK);
        CHECK(close_to(one, columns[13][i], 40.0f));
    }

    /* Error paths: nothing is written. */
    {
        AnisoMicrofacetParams bad[] = {{0.0f, 4.0f, 40.0f}, {1.0f, -4.0f, 40.0f}, {1.0f, 4.0f, NAN}, {INFINITY, 4.0f, 40.0f}};
        AnisoOhiraParams bad_ohira = {1.0f, 4.0f, 0.0f};
        AnisoShadingSoa holed = in;
        float sentinel[8];
        size_t k;
        for (k = 0; k < 8; k++) sentinel[k] = 7.0f;
        for (k = 0; k < sizeof bad / sizeof bad[0]; k++)
            CHECK(aniso_microfacet_eval(&bad[k], &in, 8, sentinel) == ANISO_STATUS_INVALID_PARAMETERS);
        CHECK(aniso_ohira_eval(&bad_ohira, &in, 8, sentinel) == ANISO_STATUS_INVALID_PARAMETERS);
        CHECK(aniso_microfacet_eval(NULL, &in, 8, sentinel) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_microfacet_eval(&mp, NULL, 8, sentinel) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_microfacet_eval(&mp, &in, 8, NULL) == ANISO_STATUS_NULL_POINTER);
        holed.light.y = NULL;
        CHECK(aniso_ohira_eval(&op, &holed, 8, sentinel) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_microfacet_eval(NULL, NULL, 0, NULL) == ANISO_STATUS_OK);
        CHECK(aniso_ohira_eval(NULL, NULL, 0, NULL) == ANISO_STATUS_OK);
        /* Misaligned output, output overlapping an input, a length whose bytes overflow. */
        CHECK(aniso_microfacet_eval(&mp, &in, 4, (float *)((char *)sentinel + 1)) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(aniso_microfacet_eval(&mp, &in, 8, columns[7]) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(aniso_microfacet_eval(&mp, &in, SIZE_MAX / 2, sentinel) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(aniso_microfacet_eval_one(&bad[0], vec3_at(columns, 0, 0), vec3_at(columns, 3, 0), vec3_at(columns, 6, 0),
                                        vec3_at(columns, 9, 0), sentinel) == ANISO_STATUS_INVALID_PARAMETERS);
        CHECK(aniso_microfacet_eval_one(&mp, vec3_at(columns, 0, 0), vec3_at(columns, 3, 0), vec3_at(columns, 6, 0),
                                        vec3_at(columns, 9, 0), NULL) == ANISO_STATUS_NULL_POINTER);
        /* Several errors at once: the first in the documented order (NULL pointers, then
         * layout and overlap, then parameters) is reported. */
        CHECK(aniso_microfacet_eval_one(&bad[0], vec3_at(columns, 0, 0), vec3_at(columns, 3, 0), vec3_at(columns, 6, 0),
                                        vec3_at(columns, 9, 0), NULL) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_ohira_eval_one(&bad_ohira, vec3_at(columns, 0, 0), vec3_at(columns, 3, 0), vec3_at(columns, 6, 0),
                                   vec3_at(columns, 9, 0), NULL) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_microfacet_eval(&bad[0], &in, 8, NULL) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_microfacet_eval(&bad[0], &holed, 8, sentinel) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_ohira_eval(&op, &holed, 4, (float *)((char *)sentinel + 1)) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_microfacet_eval(&bad[0], &in, 4, (float *)((char *)sentinel + 1)) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(aniso_microfacet_eval(&bad[1], &in, 8, columns[7]) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(aniso_ohira_eval(&bad_ohira, &in, SIZE_MAX / 2, sentinel) == ANISO_STATUS_INVALID_ARGUMENT);
        for (k = 0; k < 8; k++) CHECK(sentinel[k] == 7.0f);
    }

    /* Materials: eq. 7 against the reference; out-parameters written only on success. */
    {
        AnisoSpecular micro = {ANISO_MODEL_MICROFACET, {1.0f, 4.0f, 40.0f}, {1.0f, 1.0f, 1.0f}};
        AnisoSpecular ohira = {ANISO_MODEL_OHIRA, {1.0f, 1.0f, 1.0f}, {1.0f, 4.0f, 20.0f}};
        AnisoSpecular unknown = {7u, {1.0f, 4.0f, 40.0f}, {1.0f, 4.0f, 20.0f}};
        AnisoVec3 plastic_colour = {0.8f, 0.3f, 0.1f}, metal_colour = {0.9f, 0.8f, 0.6f};
        AnisoMaterial *plastic = NULL, *metal = NULL, *custom = NULL;
        AnisoMaterial *untouched = (AnisoMaterial *)&passed;
        AnisoMaterialDesc desc;
        AnisoSoa3Mut rgb_out;
        AnisoVec3 one;
        rgb_out.x = rgb[0];
        rgb_out.y = rgb[1];
        rgb_out.z = rgb[2];
        CHECK(aniso_material_new_plastic(&micro, plastic_colour, &plastic) == ANISO_STATUS_OK && plastic != NULL);
        CHECK(aniso_material_new_metal(&ohira, metal_colour, &metal) == ANISO_STATUS_OK && metal != NULL);
        CHECK(aniso_material_new_plastic(&unknown, plastic_colour, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(aniso_material_new_metal(NULL, metal_colour, &untouched) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_material_new_plastic(&micro, plastic_colour, NULL) == ANISO_STATUS_NULL_POINTER);
        desc.ambient = 0.05f;
        desc.diffuse = 0.9f;
        desc.specular = 0.01f;
        desc.colour = plastic_colour;
        desc.specular_colour = metal_colour;
        desc.model = micro;
        CHECK(aniso_material_new(&desc, &custom) == ANISO_STATUS_OK && custom != NULL);
        desc.diffuse = -1.0f;
        CHECK(aniso_material_new(&desc, &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
        desc.diffuse = 0.9f;
        desc.colour.y = NAN;
        CHECK(aniso_material_new(&desc, &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
        CHECK(aniso_material_new(NULL, &untouched) == ANISO_STATUS_NULL_POINTER);
        /* Several errors at once: NULL first, then the model kind, then the parameters. */
        desc.diffuse = -1.0f;
        CHECK(aniso_material_new(&desc, NULL) == ANISO_STATUS_NULL_POINTER);
        desc.model = unknown;
        CHECK(aniso_material_new(&desc, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
        desc.model = micro;
        desc.diffuse = 0.9f;
        {
            AnisoSpecular bad_kind_and_params = {9u, {0.0f, 4.0f, 40.0f}, {1.0f, 4.0f, 20.0f}};
            AnisoSpecular bad_params = {ANISO_MODEL_OHIRA, {1.0f, 4.0f, 40.0f}, {1.0f, NAN, 20.0f}};
            CHECK(aniso_material_new_metal(&bad_kind_and_params, metal_colour, NULL) == ANISO_STATUS_NULL_POINTER);
            CHECK(aniso_material_new_metal(&bad_kind_and_params, metal_colour, &untouched) ==
                  ANISO_STATUS_INVALID_ARGUMENT);
            CHECK(aniso_material_new_plastic(&bad_params, plastic_colour, &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
        }
        CHECK(untouched == (AnisoMaterial *)&passed);

        CHECK(aniso_material_shade(plastic, &in, n, &rgb_out) == ANISO_STATUS_OK);
        for (i = 0; i < n; i++)
            for (c = 0; c < 3; c++) CHECK(close_to(rgb[c][i], columns[14 + c][i], 1.0f));
        CHECK(aniso_material_shade(metal, &in, n, &rgb_out) == ANISO_STATUS_OK);
        for (i = 0; i < n; i++)
            for (c = 0; c < 3; c++) CHECK(close_to(rgb[c][i], columns[17 + c][i], 1.0f));
        for (i = 0; i < n; i += 7) {
            CHECK(aniso_material_shade_one(plastic, vec3_at(columns, 0, i), vec3_at(columns, 3, i), vec3_at(columns, 6, i),
                                           vec3_at(columns, 9, i), &one) == ANISO_STATUS_OK);
            CHECK(close_to(one.x, columns[14][i], 1.0f) && close_to(one.y, columns[15][i], 1.0f) &&
                  close_to(one.z, columns[16][i], 1.0f));
        }
        CHECK(aniso_material_shade(NULL, &in, n, &rgb_out) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_material_shade(plastic, &in, n, NULL) == ANISO_STATUS_NULL_POINTER);
        rgb_out.y = rgb[0];
        CHECK(aniso_material_shade(plastic, &in, n, &rgb_out) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(aniso_material_shade(plastic, NULL, n, &rgb_out) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_material_shade(NULL, &in, n, &rgb_out) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_material_shade_one(NULL, vec3_at(columns, 0, 0), vec3_at(columns, 3, 0), vec3_at(columns, 6, 0),
                                       vec3_at(columns, 9, 0), NULL) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_material_shade(plastic, NULL, 0, NULL) == ANISO_STATUS_OK);
        aniso_material_free(plastic);
        aniso_material_free(metal);
        aniso_material_free(custom);
        aniso_material_free(NULL);
    }

    /* Tangent fields: the cylinder's spun field gives the paper's u = (-sin t, 0, cos t). */
    {
        enum { POINTS = 5 };
        float px[POINTS], py[POINTS], pz[POINTS], nx[POINTS], ny[POINTS], nz[POINTS];
        float tx[POINTS], ty[POINTS], tz[POINTS];
        AnisoSoa3 positions, normals;
        AnisoSoa3Mut tangents;
        AnisoSpunField spun = {{0.0f, 0.0f, 0.0f}, {0.0f, 2.0f, 0.0f}};
        AnisoSpunField no_axis = {{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}};
        AnisoSpiralField spiral = {{0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, 0.01f};
        AnisoLinearField linear = {{3.0f, 0.0f, 0.0f}};
        int k;
        for (k = 0; k < POINTS; k++) {
            float t = 0.7f * (float)k;
            px[k] = 0.5f * cosf(t);
            py[k] = 0.0f;
            pz[k] = 0.5f * sinf(t);
            nx[k] = 0.0f;
            ny[k] = 1.0f;
            nz[k] = 0.0f;
            tx[k] = ty[k] = tz[k] = 9.0f;
        }
        px[4] = pz[4] = 0.0f; /* on the axis: no direction */
        positions.x = px; positions.y = py; positions.z = pz;
        normals.x = nx; normals.y = ny; normals.z = nz;
        tangents.x = tx; tangents.y = ty; tangents.z = tz;
        CHECK(aniso_tangents_spun(&no_axis, &positions, &normals, POINTS, &tangents) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(tx[0] == 9.0f);
        CHECK(aniso_tangents_spun(&spun, &positions, &normals, POINTS, &tangents) == ANISO_STATUS_OK);
        for (k = 0; k < 4; k++) {
            float t = 0.7f * (float)k;
            CHECK(fabsf(tx[k] + sinf(t)) < 1e-5f && fabsf(ty[k]) < 1e-6f && fabsf(tz[k] - cosf(t)) < 1e-5f);
        }
        CHECK(tx[4] == 0.0f && ty[4] == 0.0f && tz[4] == 0.0f);
        CHECK(aniso_tangents_spiral(&spiral, &positions, &normals, POINTS, &tangents) == ANISO_STATUS_OK);
        CHECK(fabsf(tx[1] * tx[1] + tz[1] * tz[1] - 1.0f) < 1e-5f && fabsf(tx[1] + sinf(0.7f)) < 0.01f);
        CHECK(aniso_tangents_linear(&linear, &positions, &normals, POINTS, &tangents) == ANISO_STATUS_OK);
        /* Unit within the SIMD levels' 1/sqrt estimate (1e-6). */
        CHECK(fabsf(tx[2] - 1.0f) <= 1e-6f && ty[2] == 0.0f && tz[2] == 0.0f);
        CHECK(aniso_tangents_linear(&linear, &positions, NULL, POINTS, &tangents) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_tangents_spun(NULL, &positions, &normals, POINTS, &tangents) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_tangents_spiral(&spiral, NULL, &normals, POINTS, &tangents) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_tangents_spiral(&spiral, &positions, &normals, POINTS, NULL) == ANISO_STATUS_NULL_POINTER);
        /* Several errors at once: NULL before layout before parameters. */
        CHECK(aniso_tangents_spun(&no_axis, &positions, NULL, POINTS, &tangents) == ANISO_STATUS_NULL_POINTER);
        {
            AnisoSoa3 holed_normals = normals;
            AnisoSoa3Mut misaligned = tangents;
            AnisoSoa3Mut overlapping = tangents;
            AnisoSpiralField bad_pitch = {{0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, NAN};
            holed_normals.z = NULL;
            misaligned.y = (float *)((char *)ty + 1);
            overlapping.z = nz;
            CHECK(aniso_tangents_spun(&no_axis, &positions, &holed_normals, POINTS, &misaligned) ==
                  ANISO_STATUS_NULL_POINTER);
            CHECK(aniso_tangents_spiral(&bad_pitch, &positions, &normals, POINTS, &misaligned) ==
                  ANISO_STATUS_INVALID_ARGUMENT);
            CHECK(aniso_tangents_spiral(&bad_pitch, &positions, &normals, POINTS, &tangents) ==
                  ANISO_STATUS_INVALID_ARGUMENT);
            CHECK(aniso_tangents_linear(&linear, &positions, &normals, POINTS, &overlapping) ==
                  ANISO_STATUS_INVALID_ARGUMENT);
            CHECK(aniso_tangents_linear(&linear, &positions, &normals, SIZE_MAX / 2, &tangents) ==
                  ANISO_STATUS_INVALID_ARGUMENT);
        }
        CHECK(fabsf(tx[2] - 1.0f) <= 1e-6f && ty[2] == 0.0f && tz[2] == 0.0f && nz[0] == 0.0f);
        CHECK(aniso_tangents_linear(NULL, NULL, NULL, 0, NULL) == ANISO_STATUS_OK);
    }

    /* BSDFs: values against closed forms, consistency of sample with eval and pdf, errors. */
    {
        enum { M = 4096 };
        const double pi = 3.14159265358979323846;
        AnisoSpecular takagi = {ANISO_MODEL_MICROFACET, {1.0f, 4.0f, 40.0f}, {0.0f, 0.0f, 0.0f}};
        AnisoSpecular ohira_iso = {ANISO_MODEL_OHIRA, {0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 20.0f}};
        AnisoSpecular unknown_kind = {5u, {1.0f, 4.0f, 40.0f}, {1.0f, 4.0f, 20.0f}};
        AnisoSpecular bad_params = {ANISO_MODEL_MICROFACET, {1.0f, -4.0f, 40.0f}, {1.0f, 4.0f, 20.0f}};
        AnisoVec3 white = {1.0f, 1.0f, 1.0f}, too_bright = {1.5f, 0.5f, 0.5f};
        AnisoBsdf *tk = NULL, *oh = NULL, *gold = NULL, *untouched_bsdf = (AnisoBsdf *)&passed;
        static float nx_[M], ny_[M], nz_[M], tx_[M], ty_[M], tz_[M], lx_[M], ly_[M], lz_[M], vx_[M], vy_[M], vz_[M];
        static float u1_[M], u2_[M], fr[M], fg[M], fb[M], pdf_[M], spdf[M], sx[M], sy[M], sz[M], wr[M], wg[M], wb[M];
        AnisoShadingSoa bin;
        AnisoSampleSoa sin_;
        AnisoSampleOut sout;
        AnisoSoa3Mut value;
        size_t k;
        double sum = 0.0, sum2 = 0.0, mean, error;
        unsigned long state = 12345u;

        CHECK(aniso_bsdf_new_conductor(&takagi, white, &tk) == ANISO_STATUS_OK && tk != NULL);
        CHECK(aniso_bsdf_new_conductor(&ohira_iso, white, &oh) == ANISO_STATUS_OK && oh != NULL);
        CHECK(aniso_bsdf_new_metal(&takagi, ANISO_METAL_GOLD, &gold) == ANISO_STATUS_OK && gold != NULL);
        /* Errors: NULL first, then the model kind, then parameters (f0 too); *out untouched. */
        CHECK(aniso_bsdf_new_conductor(NULL, white, &untouched_bsdf) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_bsdf_new_conductor(&unknown_kind, too_bright, NULL) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_bsdf_new_conductor(&unknown_kind, too_bright, &untouched_bsdf) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(aniso_bsdf_new_conductor(&bad_params, white, &untouched_bsdf) == ANISO_STATUS_INVALID_PARAMETERS);
        CHECK(aniso_bsdf_new_conductor(&takagi, too_bright, &untouched_bsdf) == ANISO_STATUS_INVALID_PARAMETERS);
        CHECK(aniso_bsdf_new_metal(&takagi, 99u, &untouched_bsdf) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(untouched_bsdf == (AnisoBsdf *)&passed);
        aniso_bsdf_free(NULL);

        for (k = 0; k < M; k++) {
            double a, b;
            state = state * 6364136223846793005ul + 1442695040888963407ul;
            a = (double)((state >> 11) & 0xffffff) / 16777216.0;
            state = state * 6364136223846793005ul + 1442695040888963407ul;
            b = (double)((state >> 11) & 0xffffff) / 16777216.0;
            nx_[k] = 0.0f; ny_[k] = 0.0f; nz_[k] = 2.0f; /* not unit on purpose */
            tx_[k] = 1.0f; ty_[k] = 0.3f; tz_[k] = 0.5f;
            /* The view: 40 degrees from the normal; the light: anywhere on the sphere. */
            vx_[k] = (float)sin(0.7); vy_[k] = 0.0f; vz_[k] = (float)cos(0.7);
            lx_[k] = (float)(sqrt(1.0 - (2.0 * a - 1.0) * (2.0 * a - 1.0)) * cos(2.0 * pi * b));
            ly_[k] = (float)(sqrt(1.0 - (2.0 * a - 1.0) * (2.0 * a - 1.0)) * sin(2.0 * pi * b));
            lz_[k] = (float)(2.0 * a - 1.0);
            u1_[k] = (float)a;
            u2_[k] = (float)b;
        }
        bin.normal.x = nx_; bin.normal.y = ny_; bin.normal.z = nz_;
        bin.tangent.x = tx_; bin.tangent.y = ty_; bin.tangent.z = tz_;
        bin.light.x = lx_; bin.light.y = ly_; bin.light.z = lz_;
        bin.view.x = vx_; bin.view.y = vy_; bin.view.z = vz_;
        value.x = fr; value.y = fg; value.z = fb;

        /* Ohira with p = q: f = psi / Z_psi with Z_psi = 4 pi r ln(k) / (k^2 - 1), k = r/p, F = 1;
         * its sampling is exact, so pdf = psi / Z_psi too. psi about R = 2(n.E)n - E. */
        CHECK(aniso_bsdf_eval(oh, &bin, M, &value) == ANISO_STATUS_OK);
        CHECK(aniso_bsdf_pdf(oh, &bin, M, pdf_) == ANISO_STATUS_OK);
        {
            const double r = 20.0, kk = 20.0, z = 4.0 * pi * r * log(kk) / (kk * kk - 1.0);
            const double ex = sin(0.7), ez = cos(0.7);
            for (k = 0; k < M; k++) {
                double rx = -ex, rz = ez, x = lx_[k] * rx + lz_[k] * rz, s2 = 1.0 - x * x;
                double psi = (lz_[k] > 0.0f && x > 0.0) ? 2.0 * r * x / (x * x + kk * kk * s2) : 0.0;
                CHECK(fabs(fr[k] - psi / z) <= 2e-5 * (psi / z) + 1e-7 && fr[k] == fg[k] && fr[k] == fb[k]);
                CHECK(fabs(pdf_[k] - psi / z) <= 2e-5 * (psi / z) + 1e-7);
            }
        }
        /* Takagi at L = E = N: f = D(N) / 4 = 2c / (4 Z), Lambda(N) = 0; Z = 3.1225 for (1, 4, 40)
         * (PAPER.md, worked out there by its own quadrature). */
        {
            AnisoVec3 up = {0.0f, 0.0f, 1.0f};
            float fn_x, fn_y, fn_z;
            AnisoSoa3 one;
            AnisoSoa3Mut one_out;
            AnisoShadingSoa at_normal;
            one.x = &up.x; one.y = &up.y; one.z = &up.z;
            at_normal.normal = one; at_normal.light = one; at_normal.view = one;
            at_normal.tangent.x = tx_; at_normal.tangent.y = ty_; at_normal.tangent.z = tz_;
            one_out.x = &fn_x; one_out.y = &fn_y; one_out.z = &fn_z;
            CHECK(aniso_bsdf_eval(tk, &at_normal, 1, &one_out) == ANISO_STATUS_OK);
            CHECK(fabs(80.0 / (4.0 * fn_x) - 3.1225) <= 2e-4 * 3.1225);
        }
        /* Takagi is reciprocal: f(L, E) = f(E, L). */
        CHECK(aniso_bsdf_eval(gold, &bin, M, &value) == ANISO_STATUS_OK);
        {
            AnisoShadingSoa swapped = bin;
            static float gr[M], gg[M], gb[M];
            AnisoSoa3Mut back;
            back.x = gr; back.y = gg; back.z = gb;
            swapped.light = bin.view;
            swapped.view = bin.light;
            CHECK(aniso_bsdf_eval(gold, &swapped, M, &back) == ANISO_STATUS_OK);
            for (k = 0; k < M; k++)
                CHECK(fabsf(fr[k] - gr[k]) <= 1e-5f * fr[k] + 1e-12f && fabsf(fb[k] - gb[k]) <= 1e-5f * fb[k] + 1e-12f);
        }

        /* Sampling: weight = f |n.L| / pdf, pdf = aniso_bsdf_pdf, a failed sample writes zeros;
         * with F0 = 1 the mean weight (the albedo) stays <= 1. */
        sin_.normal = bin.normal; sin_.tangent = bin.tangent; sin_.view = bin.view;
        sin_.u1 = u1_; sin_.u2 = u2_;
        sout.light.x = sx; sout.light.y = sy; sout.light.z = sz;
        sout.pdf = spdf;
        sout.weight.x = wr; sout.weight.y = wg; sout.weight.z = wb;
        CHECK(aniso_bsdf_sample(tk, &sin_, M, &sout) == ANISO_STATUS_OK);
        bin.light.x = sx; bin.light.y = sy; bin.light.z = sz;
        CHECK(aniso_bsdf_eval(tk, &bin, M, &value) == ANISO_STATUS_OK);
        CHECK(aniso_bsdf_pdf(tk, &bin, M, pdf_) == ANISO_STATUS_OK);
        for (k = 0; k < M; k++) {
            if (spdf[k] == 0.0f) {
                CHECK(sx[k] == 0.0f && sy[k] == 0.0f && sz[k] == 0.0f && wr[k] == 0.0f);
                continue;
            }
            CHECK(fabsf(sx[k] * sx[k] + sy[k] * sy[k] + sz[k] * sz[k] - 1.0f) < 1e-5f && sz[k] > 0.0f);
            CHECK(fabsf(pdf_[k] - spdf[k]) <= 1e-5f * spdf[k]);
            CHECK(fabsf(wr[k] - fr[k] * sz[k] / spdf[k]) <= 1e-5f * wr[k] + 1e-12f);
            sum += wr[k];
            sum2 += (double)wr[k] * wr[k];
        }
        mean = sum / M;
        error = sqrt((sum2 / M - mean * mean) / M);
        CHECK(mean > 0.5 && mean <= 1.0 + 3.0 * error);
        bin.light.x = lx_; bin.light.y = ly_; bin.light.z = lz_;

        /* The fused call: bit for bit aniso_bsdf_eval's and aniso_bsdf_pdf's values; its
         * outputs may not overlap each other or an input, and an error writes nothing. */
        {
            static float er[M], eg[M], eb[M], epdf[M];
            AnisoSoa3Mut fused;
            fused.x = er; fused.y = eg; fused.z = eb;
            CHECK(aniso_bsdf_eval(tk, &bin, M, &value) == ANISO_STATUS_OK);
            CHECK(aniso_bsdf_pdf(tk, &bin, M, pdf_) == ANISO_STATUS_OK);
            CHECK(aniso_bsdf_eval_pdf(tk, &bin, M, &fused, epdf) == ANISO_STATUS_OK);
            for (k = 0; k < M; k++)
                CHECK(memcmp(&er[k], &fr[k], 4) == 0 && memcmp(&eg[k], &fg[k], 4) == 0 &&
                      memcmp(&eb[k], &fb[k], 4) == 0 && memcmp(&epdf[k], &pdf_[k], 4) == 0);
            epdf[0] = 7.0f;
            CHECK(aniso_bsdf_eval_pdf(tk, &bin, M, &fused, NULL) == ANISO_STATUS_NULL_POINTER);
            CHECK(aniso_bsdf_eval_pdf(tk, &bin, M, NULL, epdf) == ANISO_STATUS_NULL_POINTER);
            CHECK(aniso_bsdf_eval_pdf(tk, &bin, M, &fused, er) == ANISO_STATUS_INVALID_ARGUMENT);
            CHECK(aniso_bsdf_eval_pdf(tk, &bin, M, &fused, lx_) == ANISO_STATUS_INVALID_ARGUMENT);
            CHECK(epdf[0] == 7.0f);
            CHECK(aniso_plugin()->bsdf_eval_pdf == aniso_bsdf_eval_pdf);
        }

        /* Batch errors: NULL before layout; misaligned, overlapping, overflowing; nothing written. */
        spdf[0] = 7.0f;
        CHECK(aniso_bsdf_eval(NULL, &bin, M, &value) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_bsdf_pdf(tk, &bin, M, NULL) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_bsdf_sample(tk, NULL, M, &sout) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_bsdf_sample(tk, &sin_, M, NULL) == ANISO_STATUS_NULL_POINTER);
        sin_.u2 = NULL;
        CHECK(aniso_bsdf_sample(tk, &sin_, M, &sout) == ANISO_STATUS_NULL_POINTER);
        sin_.u2 = u2_;
        sout.weight.y = wr; /* overlaps weight.x */
        CHECK(aniso_bsdf_sample(tk, &sin_, M, &sout) == ANISO_STATUS_INVALID_ARGUMENT);
        sout.weight.y = wg;
        sout.pdf = u1_; /* overlaps an input */
        CHECK(aniso_bsdf_sample(tk, &sin_, M, &sout) == ANISO_STATUS_INVALID_ARGUMENT);
        sout.pdf = spdf;
        CHECK(aniso_bsdf_pdf(tk, &bin, M, (float *)((char *)spdf + 1)) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(aniso_bsdf_pdf(tk, &bin, SIZE_MAX / 2, spdf) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(spdf[0] == 7.0f);
        CHECK(aniso_bsdf_sample(NULL, NULL, 0, NULL) == ANISO_STATUS_OK);
        {
            const AnisoPlugin *plugin = aniso_plugin();
            CHECK(plugin->bsdf_pdf(oh, &bin, M, pdf_) == ANISO_STATUS_OK && plugin->bsdf_free == aniso_bsdf_free);
        }
        aniso_bsdf_free(tk);
        aniso_bsdf_free(oh);
        aniso_bsdf_free(gold);
    }

    /* The plugin table reaches the same functions. */
    {
        const AnisoPlugin *plugin = aniso_plugin();
        CHECK(plugin != NULL && plugin->abi_version == ANISO_ABI_VERSION);
        CHECK(plugin->struct_size == sizeof(AnisoPlugin));
        CHECK(strcmp(plugin->name, "aniso") == 0 && strcmp(plugin->version, aniso_version_string()) == 0);
        CHECK(plugin->microfacet_eval(&mp, &in, n, out) == ANISO_STATUS_OK);
        for (i = 0; i < n; i++) CHECK(close_to(out[i], columns[12][i], 80.0f));
        CHECK(strcmp(plugin->status_message(ANISO_STATUS_OK), "ok") == 0);
    }

    for (c = 0; c < COLUMNS; c++) free(columns[c]);
    for (c = 0; c < 3; c++) free(rgb[c]);
    free(out);
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
