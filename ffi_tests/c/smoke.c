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

/* The lobes the tests evaluate: the microfacet model (1, 4, 40) and Ohira's (1, 4, 20). */
static const AnisoMicrofacetParams lobe_microfacet = {1.0f, 4.0f, 40.0f};
static const AnisoOhiraParams lobe_ohira = {1.0f, 4.0f, 20.0f};

/* The test points (make_points' columns), their batch, and output arrays of n floats. */
typedef struct {
    float *columns[COLUMNS];
    size_t n;
    AnisoShadingSoa in;
    float *out;
    float *rgb[3];
} Points;

/* One point's normal, tangent, light and view. */
typedef struct { AnisoVec3 n, t, l, v; } Point;

static Point point_at(const Points *p, size_t i) {
    Point q;
    q.n = vec3_at(p->columns, 0, i);
    q.t = vec3_at(p->columns, 3, i);
    q.l = vec3_at(p->columns, 6, i);
    q.v = vec3_at(p->columns, 9, i);
    return q;
}

/* Every value of `got` against the reference column `column` of a lobe with the given peak. */
static void check_column(const Points *p, const float *got, int column, float peak) {
    size_t i;
    for (i = 0; i < p->n; i++) CHECK(close_to(got[i], p->columns[column][i], peak));
}

/* The three channels of p->rgb against the reference columns first, first + 1, first + 2. */
static void check_rgb(const Points *p, int first) {
    int c;
    for (c = 0; c < 3; c++) check_column(p, p->rgb[c], first + c, 1.0f);
}

/* Run with ANISO_SIMD set to a level this CPU cannot run: every batch entry point that
 * dispatches says ANISO_STATUS_UNSUPPORTED and writes nothing. */
static int unsupported_level(void) {
    float one[1] = {1.0f}, zero[1] = {0.0f}, out[1] = {7.0f}, g[1] = {7.0f}, b[1] = {7.0f};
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
    CHECK(aniso_microfacet_eval(&lobe_microfacet, &in, 1, out) == ANISO_STATUS_UNSUPPORTED);
    CHECK(aniso_ohira_eval(&lobe_ohira, &in, 1, out) == ANISO_STATUS_UNSUPPORTED);
    /* Parameters are checked before the level. */
    CHECK(aniso_microfacet_eval(&bad, &in, 1, out) == ANISO_STATUS_INVALID_PARAMETERS);
    CHECK(aniso_material_new_metal(&micro, grey, &material) == ANISO_STATUS_OK);
    CHECK(aniso_material_shade(material, &in, 1, &rgb) == ANISO_STATUS_UNSUPPORTED);
    CHECK(out[0] == 7.0f && g[0] == 7.0f && b[0] == 7.0f);
    CHECK(strstr(aniso_status_message(ANISO_STATUS_UNSUPPORTED), "ANISO_SIMD") != NULL);
    /* The single-point functions run the scalar reference and need no level. */
    CHECK(aniso_microfacet_eval_one(&lobe_microfacet, grey, grey, grey, grey, out) == ANISO_STATUS_OK);
    aniso_material_free(material);
    printf("unsupported level: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}

/* The reference itself: light opposite the eye gives 0; the points cover real highlights. */
static void check_reference(const Points *p) {
    const float *phi = p->columns[12];
    float brightest = 0.0f;
    size_t lit = 0, i;
    CHECK(p->columns[12][p->n - 1] == 0.0f && p->columns[13][p->n - 1] == 0.0f);
    for (i = 0; i < p->n; i++) {
        brightest = phi[i] > brightest ? phi[i] : brightest;
        lit += phi[i] > 0.0f;
    }
    CHECK(brightest > 0.01f * 80.0f && lit > p->n / 2);
}

/* The version string and every status message. */
static void check_version_and_messages(void) {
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

/* aniso_microfacet_eval (a batch) and aniso_microfacet_eval_one (each point) against eq. 9. */
static void check_microfacet(const Points *p) {
    size_t i;
    CHECK(aniso_microfacet_eval(&lobe_microfacet, &p->in, p->n, p->out) == ANISO_STATUS_OK);
    check_column(p, p->out, 12, 80.0f);
    for (i = 0; i < p->n; i++) {
        Point q = point_at(p, i);
        float one = -1.0f;
        CHECK(aniso_microfacet_eval_one(&lobe_microfacet, q.n, q.t, q.l, q.v, &one) == ANISO_STATUS_OK);
        CHECK(close_to(one, p->columns[12][i], 80.0f));
    }
}

/* aniso_ohira_eval (a batch) and aniso_ohira_eval_one (each point) against eq. 1-5. */
static void check_ohira(const Points *p) {
    size_t i;
    CHECK(aniso_ohira_eval(&lobe_ohira, &p->in, p->n, p->out) == ANISO_STATUS_OK);
    check_column(p, p->out, 13, 40.0f);
    for (i = 0; i < p->n; i++) {
        Point q = point_at(p, i);
        float one = -1.0f;
        CHECK(aniso_ohira_eval_one(&lobe_ohira, q.n, q.t, q.l, q.v, &one) == ANISO_STATUS_OK);
        CHECK(close_to(one, p->columns[13][i], 40.0f));
    }
}

/* The models' error paths: bad parameters, NULL pointers, short, misaligned and overlapping
 * buffers, NaN and infinite parameters; nothing is written. */
static void check_model_errors(const Points *p) {
    const AnisoMicrofacetParams *mp = &lobe_microfacet;
    const AnisoOhiraParams *op = &lobe_ohira;
    const AnisoShadingSoa *in = &p->in;
    AnisoMicrofacetParams bad[] = {
        {0.0f, 4.0f, 40.0f}, {1.0f, -4.0f, 40.0f}, {1.0f, 4.0f, NAN}, {INFINITY, 4.0f, 40.0f}};
    AnisoOhiraParams bad_ohira = {1.0f, 4.0f, 0.0f};
    AnisoShadingSoa holed = p->in;
    Point q = point_at(p, 0);
    float sentinel[8];
    float *misaligned = (float *)((char *)sentinel + 1);
    size_t k;
    for (k = 0; k < 8; k++) sentinel[k] = 7.0f;
    for (k = 0; k < sizeof bad / sizeof bad[0]; k++)
        CHECK(aniso_microfacet_eval(&bad[k], in, 8, sentinel) == ANISO_STATUS_INVALID_PARAMETERS);
    CHECK(aniso_ohira_eval(&bad_ohira, in, 8, sentinel) == ANISO_STATUS_INVALID_PARAMETERS);
    CHECK(aniso_microfacet_eval(NULL, in, 8, sentinel) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_microfacet_eval(mp, NULL, 8, sentinel) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_microfacet_eval(mp, in, 8, NULL) == ANISO_STATUS_NULL_POINTER);
    holed.light.y = NULL;
    CHECK(aniso_ohira_eval(op, &holed, 8, sentinel) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_microfacet_eval(NULL, NULL, 0, NULL) == ANISO_STATUS_OK);
    CHECK(aniso_ohira_eval(NULL, NULL, 0, NULL) == ANISO_STATUS_OK);
    /* Misaligned output, output overlapping an input, a length whose bytes overflow. */
    CHECK(aniso_microfacet_eval(mp, in, 4, misaligned) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_microfacet_eval(mp, in, 8, p->columns[7]) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_microfacet_eval(mp, in, SIZE_MAX / 2, sentinel) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_microfacet_eval_one(&bad[0], q.n, q.t, q.l, q.v, sentinel) == ANISO_STATUS_INVALID_PARAMETERS);
    CHECK(aniso_microfacet_eval_one(mp, q.n, q.t, q.l, q.v, NULL) == ANISO_STATUS_NULL_POINTER);
    /* Several errors at once: the first in the documented order (NULL pointers, then
     * layout and overlap, then parameters) is reported. */
    CHECK(aniso_microfacet_eval_one(&bad[0], q.n, q.t, q.l, q.v, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_ohira_eval_one(&bad_ohira, q.n, q.t, q.l, q.v, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_microfacet_eval(&bad[0], in, 8, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_microfacet_eval(&bad[0], &holed, 8, sentinel) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_ohira_eval(op, &holed, 4, misaligned) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_microfacet_eval(&bad[0], in, 4, misaligned) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_microfacet_eval(&bad[1], in, 8, p->columns[7]) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_ohira_eval(&bad_ohira, in, SIZE_MAX / 2, sentinel) == ANISO_STATUS_INVALID_ARGUMENT);
    for (k = 0; k < 8; k++) CHECK(sentinel[k] == 7.0f);
}

/* The materials' models and colours: eq. 7's plastic and metal presets. */
static const AnisoSpecular material_microfacet = {ANISO_MODEL_MICROFACET, {1.0f, 4.0f, 40.0f}, {1.0f, 1.0f, 1.0f}};
static const AnisoSpecular material_ohira = {ANISO_MODEL_OHIRA, {1.0f, 1.0f, 1.0f}, {1.0f, 4.0f, 20.0f}};
static const AnisoVec3 plastic_colour = {0.8f, 0.3f, 0.1f}, metal_colour = {0.9f, 0.8f, 0.6f};

/* Making materials: the out-parameter is written only on success; of several errors, NULL
 * first, then the model kind, then the parameters. */
static void check_material_new(void) {
    AnisoSpecular unknown = {7u, {1.0f, 4.0f, 40.0f}, {1.0f, 4.0f, 20.0f}};
    AnisoSpecular bad_kind_and_params = {9u, {0.0f, 4.0f, 40.0f}, {1.0f, 4.0f, 20.0f}};
    AnisoSpecular bad_params = {ANISO_MODEL_OHIRA, {1.0f, 4.0f, 40.0f}, {1.0f, NAN, 20.0f}};
    AnisoMaterial *custom = NULL, *untouched = (AnisoMaterial *)&passed;
    AnisoMaterialDesc desc;
    CHECK(aniso_material_new_plastic(&unknown, plastic_colour, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_material_new_metal(NULL, metal_colour, &untouched) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_material_new_plastic(&material_microfacet, plastic_colour, NULL) == ANISO_STATUS_NULL_POINTER);
    desc.ambient = 0.05f;
    desc.diffuse = 0.9f;
    desc.specular = 0.01f;
    desc.colour = plastic_colour;
    desc.specular_colour = metal_colour;
    desc.model = material_microfacet;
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
    CHECK(aniso_material_new_metal(&bad_kind_and_params, metal_colour, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_material_new_metal(&bad_kind_and_params, metal_colour, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_material_new_plastic(&bad_params, plastic_colour, &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
    CHECK(untouched == (AnisoMaterial *)&passed);
    aniso_material_free(custom);
    aniso_material_free(NULL);
}

/* Shading: eq. 7 against the reference for a batch and single points; the batch's errors. */
static void check_material_shade(const Points *p) {
    AnisoMaterial *plastic = NULL, *metal = NULL;
    AnisoSoa3Mut rgb_out;
    AnisoVec3 one;
    Point q;
    size_t i;
    rgb_out.x = p->rgb[0];
    rgb_out.y = p->rgb[1];
    rgb_out.z = p->rgb[2];
    CHECK(aniso_material_new_plastic(&material_microfacet, plastic_colour, &plastic) == ANISO_STATUS_OK &&
          plastic != NULL);
    CHECK(aniso_material_new_metal(&material_ohira, metal_colour, &metal) == ANISO_STATUS_OK && metal != NULL);
    CHECK(aniso_material_shade(plastic, &p->in, p->n, &rgb_out) == ANISO_STATUS_OK);
    check_rgb(p, 14);
    CHECK(aniso_material_shade(metal, &p->in, p->n, &rgb_out) == ANISO_STATUS_OK);
    check_rgb(p, 17);
    for (i = 0; i < p->n; i += 7) {
        q = point_at(p, i);
        CHECK(aniso_material_shade_one(plastic, q.n, q.t, q.l, q.v, &one) == ANISO_STATUS_OK);
        CHECK(close_to(one.x, p->columns[14][i], 1.0f) && close_to(one.y, p->columns[15][i], 1.0f) &&
              close_to(one.z, p->columns[16][i], 1.0f));
    }
    CHECK(aniso_material_shade(NULL, &p->in, p->n, &rgb_out) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_material_shade(plastic, &p->in, p->n, NULL) == ANISO_STATUS_NULL_POINTER);
    rgb_out.y = p->rgb[0];
    CHECK(aniso_material_shade(plastic, &p->in, p->n, &rgb_out) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_material_shade(plastic, NULL, p->n, &rgb_out) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_material_shade(NULL, &p->in, p->n, &rgb_out) == ANISO_STATUS_NULL_POINTER);
    q = point_at(p, 0);
    CHECK(aniso_material_shade_one(NULL, q.n, q.t, q.l, q.v, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_material_shade(plastic, NULL, 0, NULL) == ANISO_STATUS_OK);
    aniso_material_free(plastic);
    aniso_material_free(metal);
}

/* ---- Tangent fields: the cylinder's spun field gives the paper's u = (-sin t, 0, cos t). ---- */

enum { TANGENT_POINTS = 5 };

/* Points around the cylinder's axis on its top (the last on the axis), up normals, and
 * tangent outputs preset to 9. */
typedef struct {
    float px[TANGENT_POINTS], py[TANGENT_POINTS], pz[TANGENT_POINTS];
    float nx[TANGENT_POINTS], ny[TANGENT_POINTS], nz[TANGENT_POINTS];
    float tx[TANGENT_POINTS], ty[TANGENT_POINTS], tz[TANGENT_POINTS];
    AnisoSoa3 positions, normals;
    AnisoSoa3Mut tangents;
} TangentPoints;

static const AnisoSpunField spun_field = {{0.0f, 0.0f, 0.0f}, {0.0f, 2.0f, 0.0f}};
static const AnisoSpunField no_axis_field = {{0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f}};
static const AnisoSpiralField spiral_field = {{0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, 0.01f};
static const AnisoLinearField linear_field = {{3.0f, 0.0f, 0.0f}};

static void init_tangent_points(TangentPoints *f) {
    int k;
    for (k = 0; k < TANGENT_POINTS; k++) {
        float t = 0.7f * (float)k;
        f->px[k] = 0.5f * cosf(t);
        f->py[k] = 0.0f;
        f->pz[k] = 0.5f * sinf(t);
        f->nx[k] = 0.0f;
        f->ny[k] = 1.0f;
        f->nz[k] = 0.0f;
        f->tx[k] = f->ty[k] = f->tz[k] = 9.0f;
    }
    f->px[4] = f->pz[4] = 0.0f; /* on the axis: no direction */
    f->positions.x = f->px; f->positions.y = f->py; f->positions.z = f->pz;
    f->normals.x = f->nx; f->normals.y = f->ny; f->normals.z = f->nz;
    f->tangents.x = f->tx; f->tangents.y = f->ty; f->tangents.z = f->tz;
}

/* The spun, spiral and linear fields' values (an axis-less spun field writes nothing). */
static void check_tangent_fields(TangentPoints *f) {
    int k;
    CHECK(aniso_tangents_spun(&no_axis_field, &f->positions, &f->normals, TANGENT_POINTS, &f->tangents) ==
          ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(f->tx[0] == 9.0f);
    CHECK(aniso_tangents_spun(&spun_field, &f->positions, &f->normals, TANGENT_POINTS, &f->tangents) ==
          ANISO_STATUS_OK);
    for (k = 0; k < 4; k++) {
        float t = 0.7f * (float)k;
        CHECK(fabsf(f->tx[k] + sinf(t)) < 1e-5f && fabsf(f->ty[k]) < 1e-6f && fabsf(f->tz[k] - cosf(t)) < 1e-5f);
    }
    CHECK(f->tx[4] == 0.0f && f->ty[4] == 0.0f && f->tz[4] == 0.0f);
    CHECK(aniso_tangents_spiral(&spiral_field, &f->positions, &f->normals, TANGENT_POINTS, &f->tangents) ==
          ANISO_STATUS_OK);
    CHECK(fabsf(f->tx[1] * f->tx[1] + f->tz[1] * f->tz[1] - 1.0f) < 1e-5f && fabsf(f->tx[1] + sinf(0.7f)) < 0.01f);
    CHECK(aniso_tangents_linear(&linear_field, &f->positions, &f->normals, TANGENT_POINTS, &f->tangents) ==
          ANISO_STATUS_OK);
    /* Unit within the SIMD levels' 1/sqrt estimate (1e-6). */
    CHECK(fabsf(f->tx[2] - 1.0f) <= 1e-6f && f->ty[2] == 0.0f && f->tz[2] == 0.0f);
}

/* The fields' errors, after check_tangent_fields: NULL before layout before parameters;
 * nothing is written. */
static void check_tangent_errors(TangentPoints *f) {
    const AnisoSoa3 *pos = &f->positions, *nor = &f->normals;
    const AnisoSoa3Mut *out = &f->tangents;
    AnisoSoa3 holed_normals = f->normals;
    AnisoSoa3Mut misaligned = f->tangents, overlapping = f->tangents;
    AnisoSpiralField bad_pitch = {{0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, NAN};
    enum { N = TANGENT_POINTS };
    holed_normals.z = NULL;
    misaligned.y = (float *)((char *)f->ty + 1);
    overlapping.z = f->nz;
    CHECK(aniso_tangents_linear(&linear_field, pos, NULL, N, out) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_tangents_spun(NULL, pos, nor, N, out) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_tangents_spiral(&spiral_field, NULL, nor, N, out) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_tangents_spiral(&spiral_field, pos, nor, N, NULL) == ANISO_STATUS_NULL_POINTER);
    /* Several errors at once: NULL before layout before parameters. */
    CHECK(aniso_tangents_spun(&no_axis_field, pos, NULL, N, out) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_tangents_spun(&no_axis_field, pos, &holed_normals, N, &misaligned) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_tangents_spiral(&bad_pitch, pos, nor, N, &misaligned) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_tangents_spiral(&bad_pitch, pos, nor, N, out) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_tangents_linear(&linear_field, pos, nor, N, &overlapping) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_tangents_linear(&linear_field, pos, nor, SIZE_MAX / 2, out) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(fabsf(f->tx[2] - 1.0f) <= 1e-6f && f->ty[2] == 0.0f && f->tz[2] == 0.0f && f->nz[0] == 0.0f);
    CHECK(aniso_tangents_linear(NULL, NULL, NULL, 0, NULL) == ANISO_STATUS_OK);
}

static void check_tangents(void) {
    TangentPoints f;
    init_tangent_points(&f);
    check_tangent_fields(&f);
    check_tangent_errors(&f);
}

/* ---- BSDFs: values against closed forms, consistency of sample with eval and pdf, errors. ---- */

enum { M = 4096 };
static const double pi = 3.14159265358979323846;

/* M points with the normal (0, 0, 2) (not unit on purpose), one tangent, the view 40 degrees
 * from the normal and lights anywhere on the sphere; uniform numbers for sampling; outputs
 * (f, pdf, and the sample's light, pdf and weight); the three BSDFs under test. */
typedef struct {
    float nx[M], ny[M], nz[M], tx[M], ty[M], tz[M], lx[M], ly[M], lz[M], vx[M], vy[M], vz[M], u1[M], u2[M];
    float fr[M], fg[M], fb[M], pdf[M], spdf[M], sx[M], sy[M], sz[M], wr[M], wg[M], wb[M];
    AnisoShadingSoa in;
    AnisoSampleSoa sample_in;
    AnisoSampleOut sample_out;
    AnisoSoa3Mut value;
    AnisoBsdf *takagi, *ohira, *gold;
} BsdfPoints;

/* The next number of a 64-bit LCG, in [0, 1) with 24 bits. */
static double next_uniform(unsigned long *state) {
    *state = *state * 6364136223846793005ul + 1442695040888963407ul;
    return (double)((*state >> 11) & 0xffffff) / 16777216.0;
}

static void init_bsdf_points(BsdfPoints *b) {
    unsigned long state = 12345u;
    size_t k;
    for (k = 0; k < M; k++) {
        double u = next_uniform(&state), v = next_uniform(&state), z = 2.0 * u - 1.0, s = sqrt(1.0 - z * z);
        b->nx[k] = 0.0f; b->ny[k] = 0.0f; b->nz[k] = 2.0f;
        b->tx[k] = 1.0f; b->ty[k] = 0.3f; b->tz[k] = 0.5f;
        b->vx[k] = (float)sin(0.7); b->vy[k] = 0.0f; b->vz[k] = (float)cos(0.7);
        b->lx[k] = (float)(s * cos(2.0 * pi * v));
        b->ly[k] = (float)(s * sin(2.0 * pi * v));
        b->lz[k] = (float)z;
        b->u1[k] = (float)u;
        b->u2[k] = (float)v;
    }
    b->in.normal.x = b->nx; b->in.normal.y = b->ny; b->in.normal.z = b->nz;
    b->in.tangent.x = b->tx; b->in.tangent.y = b->ty; b->in.tangent.z = b->tz;
    b->in.light.x = b->lx; b->in.light.y = b->ly; b->in.light.z = b->lz;
    b->in.view.x = b->vx; b->in.view.y = b->vy; b->in.view.z = b->vz;
    b->value.x = b->fr; b->value.y = b->fg; b->value.z = b->fb;
    b->sample_in.normal = b->in.normal; b->sample_in.tangent = b->in.tangent; b->sample_in.view = b->in.view;
    b->sample_in.u1 = b->u1; b->sample_in.u2 = b->u2;
    b->sample_out.light.x = b->sx; b->sample_out.light.y = b->sy; b->sample_out.light.z = b->sz;
    b->sample_out.pdf = b->spdf;
    b->sample_out.weight.x = b->wr; b->sample_out.weight.y = b->wg; b->sample_out.weight.z = b->wb;
}

/* Makes b's BSDFs; the errors: NULL first, then the model kind, then parameters (f0 too);
 * *out untouched. */
static void check_bsdf_new(BsdfPoints *b) {
    AnisoSpecular takagi = {ANISO_MODEL_MICROFACET, {1.0f, 4.0f, 40.0f}, {0.0f, 0.0f, 0.0f}};
    AnisoSpecular ohira_iso = {ANISO_MODEL_OHIRA, {0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 20.0f}};
    AnisoSpecular unknown_kind = {5u, {1.0f, 4.0f, 40.0f}, {1.0f, 4.0f, 20.0f}};
    AnisoSpecular bad_params = {ANISO_MODEL_MICROFACET, {1.0f, -4.0f, 40.0f}, {1.0f, 4.0f, 20.0f}};
    AnisoVec3 white = {1.0f, 1.0f, 1.0f}, too_bright = {1.5f, 0.5f, 0.5f};
    AnisoBsdf *untouched = (AnisoBsdf *)&passed;
    b->takagi = b->ohira = b->gold = NULL;
    CHECK(aniso_bsdf_new_conductor(&takagi, white, &b->takagi) == ANISO_STATUS_OK && b->takagi != NULL);
    CHECK(aniso_bsdf_new_conductor(&ohira_iso, white, &b->ohira) == ANISO_STATUS_OK && b->ohira != NULL);
    CHECK(aniso_bsdf_new_metal(&takagi, ANISO_METAL_GOLD, &b->gold) == ANISO_STATUS_OK && b->gold != NULL);
    CHECK(aniso_bsdf_new_conductor(NULL, white, &untouched) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_bsdf_new_conductor(&unknown_kind, too_bright, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_bsdf_new_conductor(&unknown_kind, too_bright, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_bsdf_new_conductor(&bad_params, white, &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
    CHECK(aniso_bsdf_new_conductor(&takagi, too_bright, &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
    CHECK(aniso_bsdf_new_metal(&takagi, 99u, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(untouched == (AnisoBsdf *)&passed);
    aniso_bsdf_free(NULL);
}

/* Ohira with p = q: f = psi / Z_psi with Z_psi = 4 pi r ln(k) / (k^2 - 1), k = r/p, F = 1;
 * its sampling is exact, so pdf = psi / Z_psi too. psi about R = 2(n.E)n - E. */
static void check_bsdf_ohira_closed_form(BsdfPoints *b) {
    const double r = 20.0, kk = 20.0, z = 4.0 * pi * r * log(kk) / (kk * kk - 1.0);
    const double ex = sin(0.7), ez = cos(0.7);
    size_t k;
    CHECK(aniso_bsdf_eval(b->ohira, &b->in, M, &b->value) == ANISO_STATUS_OK);
    CHECK(aniso_bsdf_pdf(b->ohira, &b->in, M, b->pdf) == ANISO_STATUS_OK);
    for (k = 0; k < M; k++) {
        double rx = -ex, rz = ez, x = b->lx[k] * rx + b->lz[k] * rz, s2 = 1.0 - x * x;
        double psi = (b->lz[k] > 0.0f && x > 0.0) ? 2.0 * r * x / (x * x + kk * kk * s2) : 0.0;
        CHECK(fabs(b->fr[k] - psi / z) <= 2e-5 * (psi / z) + 1e-7 && b->fr[k] == b->fg[k] && b->fr[k] == b->fb[k]);
        CHECK(fabs(b->pdf[k] - psi / z) <= 2e-5 * (psi / z) + 1e-7);
    }
}

/* Takagi at L = E = N: f = D(N) / 4 = 2c / (4 Z), Lambda(N) = 0; Z = 3.1225 for (1, 4, 40)
 * (PAPER.md, worked out there by its own quadrature). */
static void check_bsdf_takagi_at_normal(BsdfPoints *b) {
    AnisoVec3 up = {0.0f, 0.0f, 1.0f};
    float fn_x, fn_y, fn_z;
    AnisoSoa3 one;
    AnisoSoa3Mut one_out;
    AnisoShadingSoa at_normal;
    one.x = &up.x; one.y = &up.y; one.z = &up.z;
    at_normal.normal = one; at_normal.light = one; at_normal.view = one;
    at_normal.tangent = b->in.tangent;
    one_out.x = &fn_x; one_out.y = &fn_y; one_out.z = &fn_z;
    CHECK(aniso_bsdf_eval(b->takagi, &at_normal, 1, &one_out) == ANISO_STATUS_OK);
    CHECK(fabs(80.0 / (4.0 * fn_x) - 3.1225) <= 2e-4 * 3.1225);
}

/* Takagi is reciprocal: f(L, E) = f(E, L). */
static void check_bsdf_reciprocity(BsdfPoints *b) {
    static float gr[M], gg[M], gb[M];
    AnisoShadingSoa swapped = b->in;
    AnisoSoa3Mut back;
    size_t k;
    back.x = gr; back.y = gg; back.z = gb;
    swapped.light = b->in.view;
    swapped.view = b->in.light;
    CHECK(aniso_bsdf_eval(b->gold, &b->in, M, &b->value) == ANISO_STATUS_OK);
    CHECK(aniso_bsdf_eval(b->gold, &swapped, M, &back) == ANISO_STATUS_OK);
    for (k = 0; k < M; k++)
        CHECK(fabsf(b->fr[k] - gr[k]) <= 1e-5f * b->fr[k] + 1e-12f &&
              fabsf(b->fb[k] - gb[k]) <= 1e-5f * b->fb[k] + 1e-12f);
}

/* Sampling: weight = f |n.L| / pdf, pdf = aniso_bsdf_pdf, a failed sample writes zeros;
 * with F0 = 1 the mean weight (the albedo) stays <= 1. */
static void check_bsdf_sampling(BsdfPoints *b) {
    double sum = 0.0, sum2 = 0.0, mean, error;
    size_t k;
    CHECK(aniso_bsdf_sample(b->takagi, &b->sample_in, M, &b->sample_out) == ANISO_STATUS_OK);
    b->in.light.x = b->sx; b->in.light.y = b->sy; b->in.light.z = b->sz;
    CHECK(aniso_bsdf_eval(b->takagi, &b->in, M, &b->value) == ANISO_STATUS_OK);
    CHECK(aniso_bsdf_pdf(b->takagi, &b->in, M, b->pdf) == ANISO_STATUS_OK);
    for (k = 0; k < M; k++) {
        float sx = b->sx[k], sy = b->sy[k], sz = b->sz[k], spdf = b->spdf[k], wr = b->wr[k];
        if (spdf == 0.0f) {
            CHECK(sx == 0.0f && sy == 0.0f && sz == 0.0f && wr == 0.0f);
            continue;
        }
        CHECK(fabsf(sx * sx + sy * sy + sz * sz - 1.0f) < 1e-5f && sz > 0.0f);
        CHECK(fabsf(b->pdf[k] - spdf) <= 1e-5f * spdf);
        CHECK(fabsf(wr - b->fr[k] * sz / spdf) <= 1e-5f * wr + 1e-12f);
        sum += wr;
        sum2 += (double)wr * wr;
    }
    mean = sum / M;
    error = sqrt((sum2 / M - mean * mean) / M);
    CHECK(mean > 0.5 && mean <= 1.0 + 3.0 * error);
    b->in.light.x = b->lx; b->in.light.y = b->ly; b->in.light.z = b->lz;
}

/* The fused call: bit for bit aniso_bsdf_eval's and aniso_bsdf_pdf's values; its outputs may
 * not overlap each other or an input, and an error writes nothing. */
static void check_bsdf_eval_pdf(BsdfPoints *b) {
    static float er[M], eg[M], eb[M], epdf[M];
    AnisoSoa3Mut fused;
    size_t k;
    fused.x = er; fused.y = eg; fused.z = eb;
    CHECK(aniso_bsdf_eval(b->takagi, &b->in, M, &b->value) == ANISO_STATUS_OK);
    CHECK(aniso_bsdf_pdf(b->takagi, &b->in, M, b->pdf) == ANISO_STATUS_OK);
    CHECK(aniso_bsdf_eval_pdf(b->takagi, &b->in, M, &fused, epdf) == ANISO_STATUS_OK);
    for (k = 0; k < M; k++)
        CHECK(memcmp(&er[k], &b->fr[k], 4) == 0 && memcmp(&eg[k], &b->fg[k], 4) == 0 &&
              memcmp(&eb[k], &b->fb[k], 4) == 0 && memcmp(&epdf[k], &b->pdf[k], 4) == 0);
    epdf[0] = 7.0f;
    CHECK(aniso_bsdf_eval_pdf(b->takagi, &b->in, M, &fused, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_bsdf_eval_pdf(b->takagi, &b->in, M, NULL, epdf) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_bsdf_eval_pdf(b->takagi, &b->in, M, &fused, er) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_bsdf_eval_pdf(b->takagi, &b->in, M, &fused, b->lx) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(epdf[0] == 7.0f);
    CHECK(aniso_plugin()->bsdf_eval_pdf == aniso_bsdf_eval_pdf);
}

/* Batch errors: NULL before layout; misaligned, overlapping, overflowing; nothing written. */
static void check_bsdf_errors(BsdfPoints *b) {
    const AnisoBsdf *tk = b->takagi;
    AnisoSampleSoa *sin_ = &b->sample_in;
    AnisoSampleOut *sout = &b->sample_out;
    const AnisoPlugin *plugin = aniso_plugin();
    b->spdf[0] = 7.0f;
    CHECK(aniso_bsdf_eval(NULL, &b->in, M, &b->value) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_bsdf_pdf(tk, &b->in, M, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_bsdf_sample(tk, NULL, M, sout) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_bsdf_sample(tk, sin_, M, NULL) == ANISO_STATUS_NULL_POINTER);
    sin_->u2 = NULL;
    CHECK(aniso_bsdf_sample(tk, sin_, M, sout) == ANISO_STATUS_NULL_POINTER);
    sin_->u2 = b->u2;
    sout->weight.y = b->wr; /* overlaps weight.x */
    CHECK(aniso_bsdf_sample(tk, sin_, M, sout) == ANISO_STATUS_INVALID_ARGUMENT);
    sout->weight.y = b->wg;
    sout->pdf = b->u1; /* overlaps an input */
    CHECK(aniso_bsdf_sample(tk, sin_, M, sout) == ANISO_STATUS_INVALID_ARGUMENT);
    sout->pdf = b->spdf;
    CHECK(aniso_bsdf_pdf(tk, &b->in, M, (float *)((char *)b->spdf + 1)) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_bsdf_pdf(tk, &b->in, SIZE_MAX / 2, b->spdf) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(b->spdf[0] == 7.0f);
    CHECK(aniso_bsdf_sample(NULL, NULL, 0, NULL) == ANISO_STATUS_OK);
    CHECK(plugin->bsdf_pdf(b->ohira, &b->in, M, b->pdf) == ANISO_STATUS_OK && plugin->bsdf_free == aniso_bsdf_free);
}

static void check_bsdfs(void) {
    static BsdfPoints b;
    init_bsdf_points(&b);
    check_bsdf_new(&b);
    check_bsdf_ohira_closed_form(&b);
    check_bsdf_takagi_at_normal(&b);
    check_bsdf_reciprocity(&b);
    check_bsdf_sampling(&b);
    check_bsdf_eval_pdf(&b);
    check_bsdf_errors(&b);
    aniso_bsdf_free(b.takagi);
    aniso_bsdf_free(b.ohira);
    aniso_bsdf_free(b.gold);
}

/* The plugin table reaches the same functions. */
static void check_plugin(const Points *p) {
    const AnisoPlugin *plugin = aniso_plugin();
    CHECK(plugin != NULL && plugin->abi_version == ANISO_ABI_VERSION);
    CHECK(plugin->struct_size == sizeof(AnisoPlugin));
    CHECK(strcmp(plugin->name, "aniso") == 0 && strcmp(plugin->version, aniso_version_string()) == 0);
    CHECK(plugin->microfacet_eval(&lobe_microfacet, &p->in, p->n, p->out) == ANISO_STATUS_OK);
    check_column(p, p->out, 12, 80.0f);
    CHECK(strcmp(plugin->status_message(ANISO_STATUS_OK), "ok") == 0);
}

int main(int argc, char **argv) {
    enum { CAPACITY = 160 };
    Points p;
    int c;

    if (argc == 2 && strcmp(argv[1], "unsupported") == 0) return unsupported_level();
    if (argc != 1) {
        fprintf(stderr, "usage: smoke [unsupported]\n");
        return 2;
    }
    for (c = 0; c < COLUMNS; c++) p.columns[c] = malloc(CAPACITY * sizeof(float));
    p.n = make_points(p.columns, CAPACITY);
    if (p.n == 0) {
        fprintf(stderr, "too many test points\n");
        return 2;
    }
    p.out = malloc(p.n * sizeof(float));
    for (c = 0; c < 3; c++) p.rgb[c] = malloc(p.n * sizeof(float));
    p.in.normal = soa(p.columns, 0);
    p.in.tangent = soa(p.columns, 3);
    p.in.light = soa(p.columns, 6);
    p.in.view = soa(p.columns, 9);

    check_reference(&p);
    check_version_and_messages();
    check_microfacet(&p);
    check_ohira(&p);
    check_model_errors(&p);
    check_material_new();
    check_material_shade(&p);
    check_tangents();
    check_bsdfs();
    check_plugin(&p);

    for (c = 0; c < COLUMNS; c++) free(p.columns[c]);
    for (c = 0; c < 3; c++) free(p.rgb[c]);
    free(p.out);
    printf("%d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
