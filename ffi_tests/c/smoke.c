/* The C smoke test of libaniso: every entry point, every error path, and the results
 * checked against an independent reference: the paper's textbook formulas (eq. 5, 9, 7)
 * evaluated in double precision by this program.
 * Usage: smoke */
#include "aniso.h"

#include <math.h>
#include <stddef.h>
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

/* ---- The model registry (0.3): the listing, descriptors, evaluation of any model. ---- */

/* A descriptor of `count` parameters; the entries past them NaN (ignored by the library). */
static AnisoModelDesc model_desc(AnisoModel kind, uint32_t count, float p0, float p1, float p2) {
    AnisoModelDesc d;
    int k;
    d.kind = kind;
    d.parameter_count = count;
    for (k = 0; k < ANISO_MAX_PARAMETERS; k++) d.parameters[k] = NAN;
    d.parameters[0] = p0;
    d.parameters[1] = p1;
    d.parameters[2] = p2;
    return d;
}

static int is_string(const char *s, const char *want) { return s != NULL && strcmp(s, want) == 0; }

/* One listed parameter: strings set, its domain ordered around the typical range and the
 * default, and the default the value of aniso_model_default's descriptor. */
static void check_parameter_info(const AnisoParameterInfo *info, float default_value) {
    CHECK(info->name != NULL && info->name[0] != '\0' && info->meaning != NULL && info->meaning[0] != '\0');
    CHECK(info->min <= info->typical_min && info->typical_min <= info->typical_max && info->typical_max <= info->max);
    CHECK(info->min <= info->default_value && info->default_value <= info->max);
    CHECK(info->default_value == default_value);
}

/* aniso_model_count, aniso_model_info, aniso_model_find and aniso_model_default: every listed
 * model consistent with itself, the three models as documented, and the errors (nothing
 * written; NULL before an unknown name, index or kind). */
static void check_registry_listing(void) {
    static const char *const expected_names[4] = {NULL, "takagi", "ohira", "ggx"};
    static const float expected_defaults[4][3] = {{0, 0, 0}, {1.0f, 4.0f, 40.0f}, {1.0f, 4.0f, 20.0f}, {0.05f, 0.3f, 0}};
    AnisoModelInfo info, infos[4], sentinel_info;
    AnisoModelDesc desc, sentinel_desc;
    AnisoModel found;
    uint32_t count = aniso_model_count(), i, k;
    int seen[4] = {0, 0, 0, 0};
    char misaligned_storage[2 * sizeof(AnisoModel)];
    AnisoModel *misaligned = (AnisoModel *)(misaligned_storage + 1);
    CHECK(count == 3 && ANISO_MAX_PARAMETERS == 8);
    CHECK(ANISO_MODEL_TAKAGI == 1 && ANISO_MODEL_MICROFACET == ANISO_MODEL_TAKAGI && ANISO_MODEL_OHIRA == 2 &&
          ANISO_MODEL_GGX == 3);
    memset(infos, 0, sizeof infos);
    for (i = 0; i < count; i++) {
        memset(&info, 0, sizeof info);
        CHECK(aniso_model_info(i, &info) == ANISO_STATUS_OK);
        if (info.kind < 1 || info.kind > 3 || seen[info.kind]) {
            CHECK(!"each index lists a distinct known kind");
            continue;
        }
        seen[info.kind] = 1;
        infos[info.kind] = info;
        CHECK(info.name != NULL && info.label != NULL && info.title != NULL && info.equation != NULL);
        CHECK(is_string(info.name, expected_names[info.kind]));
        CHECK(info.parameters != NULL && info.parameter_count >= 1 && info.parameter_count <= ANISO_MAX_PARAMETERS);
        CHECK(info.alias_count == 0 || info.aliases != NULL);
        CHECK((info.forms & ANISO_FORM_BSDF) != 0 && (info.forms & ~(uint32_t)(ANISO_FORM_LOCAL_SHADING | ANISO_FORM_BSDF)) == 0);
        /* The name and every alias find this model. */
        found = 0;
        CHECK(aniso_model_find(info.name, &found) == ANISO_STATUS_OK && found == info.kind);
        for (k = 0; k < info.alias_count; k++) {
            found = 0;
            CHECK(info.aliases[k] != NULL && aniso_model_find(info.aliases[k], &found) == ANISO_STATUS_OK &&
                  found == info.kind);
        }
        /* The default descriptor: the listed count and defaults. */
        memset(&desc, 0, sizeof desc);
        CHECK(aniso_model_default(info.kind, &desc) == ANISO_STATUS_OK);
        CHECK(desc.kind == info.kind && desc.parameter_count == info.parameter_count);
        for (k = 0; k < info.parameter_count && k < ANISO_MAX_PARAMETERS; k++) {
            check_parameter_info(&info.parameters[k], desc.parameters[k]);
            CHECK(k >= 3 || desc.parameters[k] == expected_defaults[info.kind][k]);
        }
    }
    CHECK(seen[1] && seen[2] && seen[3]);
    /* The three models as documented. */
    CHECK(is_string(infos[1].label, "microfacet") && infos[1].parameter_count == 3 && infos[1].alias_count == 1 &&
          is_string(infos[1].aliases[0], "microfacet") && infos[1].forms == (ANISO_FORM_LOCAL_SHADING | ANISO_FORM_BSDF));
    CHECK(is_string(infos[1].parameters[0].name, "a") && is_string(infos[1].parameters[1].name, "b") &&
          is_string(infos[1].parameters[2].name, "c"));
    CHECK(is_string(infos[2].label, "ohira") && infos[2].parameter_count == 3 &&
          infos[2].forms == (ANISO_FORM_LOCAL_SHADING | ANISO_FORM_BSDF));
    CHECK(is_string(infos[2].parameters[0].name, "p") && is_string(infos[2].parameters[2].name, "r"));
    CHECK(is_string(infos[3].label, "ggx") && infos[3].parameter_count == 2 && infos[3].alias_count == 1 &&
          is_string(infos[3].aliases[0], "trowbridge-reitz") && infos[3].forms == ANISO_FORM_BSDF);
    CHECK(is_string(infos[3].parameters[0].name, "alpha_u") && is_string(infos[3].parameters[1].name, "alpha_v"));
    CHECK(infos[3].parameters[0].min == 1e-3f && infos[3].parameters[0].max == 2.0f);
    CHECK(infos[1].parameters[0].min > 0.0f && infos[1].parameters[0].min < 1e-30f);
    /* Names and aliases. */
    found = 0;
    CHECK(aniso_model_find("microfacet", &found) == ANISO_STATUS_OK && found == ANISO_MODEL_TAKAGI);
    found = 0;
    CHECK(aniso_model_find("trowbridge-reitz", &found) == ANISO_STATUS_OK && found == ANISO_MODEL_GGX);
    found = 0;
    CHECK(aniso_model_find("ohira", &found) == ANISO_STATUS_OK && found == ANISO_MODEL_OHIRA);
    /* Errors: nothing written. */
    found = 77u;
    CHECK(aniso_model_find("phong", &found) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_find("", &found) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_find("takagi ", &found) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_find("Takagi", &found) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_find("\xff\xfe", &found) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_find(NULL, &found) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_find("ggx", NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_find("ggx", misaligned) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(found == 77u);
    memset(&sentinel_info, 0x5a, sizeof sentinel_info);
    info = sentinel_info;
    CHECK(aniso_model_info(count, &info) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_info(UINT32_MAX, &info) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_info(0, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(memcmp(&info, &sentinel_info, sizeof info) == 0);
    memset(&sentinel_desc, 0x5a, sizeof sentinel_desc);
    desc = sentinel_desc;
    CHECK(aniso_model_default(0u, &desc) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_default(4u, &desc) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_default(UINT32_MAX, &desc) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_default(ANISO_MODEL_GGX, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(memcmp(&desc, &sentinel_desc, sizeof desc) == 0);
    /* Several errors at once: the NULL pointer first. */
    CHECK(aniso_model_find(NULL, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_find("phong", NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_info(count, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_default(99u, NULL) == ANISO_STATUS_NULL_POINTER);
}

/* aniso_model_eval and aniso_model_eval_one against eq. 9 and eq. 5, and bit for bit the ABI 1
 * calls' values (aniso_microfacet_eval, aniso_ohira_eval and their _one). */
static void check_registry_eval(const Points *p) {
    const AnisoModelDesc takagi = model_desc(ANISO_MODEL_TAKAGI, 3, 1.0f, 4.0f, 40.0f);
    const AnisoModelDesc ohira = model_desc(ANISO_MODEL_OHIRA, 3, 1.0f, 4.0f, 20.0f);
    AnisoModelDesc defaults;
    float *abi1 = p->rgb[0];
    size_t i;
    CHECK(aniso_model_eval(&takagi, &p->in, p->n, p->out) == ANISO_STATUS_OK);
    check_column(p, p->out, 12, 80.0f);
    CHECK(aniso_microfacet_eval(&lobe_microfacet, &p->in, p->n, abi1) == ANISO_STATUS_OK);
    CHECK(memcmp(p->out, abi1, p->n * sizeof(float)) == 0);
    /* The default descriptor is the same lobe. */
    CHECK(aniso_model_default(ANISO_MODEL_MICROFACET, &defaults) == ANISO_STATUS_OK);
    CHECK(aniso_model_eval(&defaults, &p->in, p->n, p->out) == ANISO_STATUS_OK);
    CHECK(memcmp(p->out, abi1, p->n * sizeof(float)) == 0);
    CHECK(aniso_model_eval(&ohira, &p->in, p->n, p->out) == ANISO_STATUS_OK);
    check_column(p, p->out, 13, 40.0f);
    CHECK(aniso_ohira_eval(&lobe_ohira, &p->in, p->n, abi1) == ANISO_STATUS_OK);
    CHECK(memcmp(p->out, abi1, p->n * sizeof(float)) == 0);
    for (i = 0; i < p->n; i++) {
        Point q = point_at(p, i);
        float one = -1.0f, old = -2.0f;
        CHECK(aniso_model_eval_one(&takagi, q.n, q.t, q.l, q.v, &one) == ANISO_STATUS_OK);
        CHECK(aniso_microfacet_eval_one(&lobe_microfacet, q.n, q.t, q.l, q.v, &old) == ANISO_STATUS_OK);
        CHECK(close_to(one, p->columns[12][i], 80.0f) && memcmp(&one, &old, sizeof one) == 0);
        CHECK(aniso_model_eval_one(&ohira, q.n, q.t, q.l, q.v, &one) == ANISO_STATUS_OK);
        CHECK(aniso_ohira_eval_one(&lobe_ohira, q.n, q.t, q.l, q.v, &old) == ANISO_STATUS_OK);
        CHECK(close_to(one, p->columns[13][i], 40.0f) && memcmp(&one, &old, sizeof one) == 0);
    }
}

/* The evaluations' errors: NULL, then layout, then kind and count, then parameters, then the
 * form; nothing is written. */
static void check_registry_eval_errors(const Points *p) {
    const AnisoModelDesc takagi = model_desc(ANISO_MODEL_TAKAGI, 3, 1.0f, 4.0f, 40.0f);
    const AnisoModelDesc ggx = model_desc(ANISO_MODEL_GGX, 2, 0.05f, 0.3f, 0.0f);
    const AnisoModelDesc wrong_counts[] = {
        model_desc(ANISO_MODEL_TAKAGI, 2, 1.0f, 4.0f, 40.0f), model_desc(ANISO_MODEL_TAKAGI, 4, 1.0f, 4.0f, 40.0f),
        model_desc(ANISO_MODEL_OHIRA, 0, 1.0f, 4.0f, 20.0f),  model_desc(ANISO_MODEL_OHIRA, 9, 1.0f, 4.0f, 20.0f),
        model_desc(ANISO_MODEL_GGX, 3, 0.05f, 0.3f, 0.1f),    model_desc(ANISO_MODEL_GGX, UINT32_MAX, 0.05f, 0.3f, 0.1f)};
    const AnisoModelDesc unknown_kinds[] = {model_desc(0u, 3, 1.0f, 4.0f, 40.0f), model_desc(4u, 3, 1.0f, 4.0f, 40.0f),
                                            model_desc(UINT32_MAX, 2, 0.05f, 0.3f, 0.0f)};
    const AnisoModelDesc bad_parameters[] = {
        model_desc(ANISO_MODEL_TAKAGI, 3, 0.0f, 4.0f, 40.0f),  model_desc(ANISO_MODEL_TAKAGI, 3, 1.0f, NAN, 40.0f),
        model_desc(ANISO_MODEL_TAKAGI, 3, 1.0f, 4.0f, INFINITY), model_desc(ANISO_MODEL_OHIRA, 3, 1.0f, 4.0f, -20.0f),
        model_desc(ANISO_MODEL_GGX, 2, 5e-4f, 0.3f, 0.0f),      model_desc(ANISO_MODEL_GGX, 2, 0.05f, 2.5f, 0.0f),
        model_desc(ANISO_MODEL_GGX, 2, NAN, 0.3f, 0.0f)};
    const AnisoModelDesc wrong_count_and_bad = model_desc(ANISO_MODEL_TAKAGI, 2, 0.0f, -4.0f, 40.0f);
    const AnisoModelDesc unknown_and_bad = model_desc(7u, 3, NAN, NAN, NAN);
    const AnisoShadingSoa *in = &p->in;
    AnisoShadingSoa holed = p->in;
    union {
        AnisoModelDesc desc;
        char bytes[sizeof(AnisoModelDesc) + sizeof(float)];
    } storage;
    const AnisoModelDesc *misaligned_desc = (const AnisoModelDesc *)(storage.bytes + 1);
    Point q = point_at(p, 0);
    float sentinel[8], one = 7.0f;
    float *misaligned = (float *)((char *)sentinel + 1);
    size_t k;
    memcpy(storage.bytes + 1, &takagi, sizeof takagi);
    holed.view.z = NULL;
    for (k = 0; k < 8; k++) sentinel[k] = 7.0f;
    /* GGX has no local-shading form. */
    CHECK(aniso_model_eval(&ggx, in, 8, sentinel) == ANISO_STATUS_NO_SUCH_FORM);
    CHECK(aniso_model_eval_one(&ggx, q.n, q.t, q.l, q.v, &one) == ANISO_STATUS_NO_SUCH_FORM);
    CHECK(ANISO_STATUS_NO_SUCH_FORM == 5 && strstr(aniso_status_message(ANISO_STATUS_NO_SUCH_FORM), "form") != NULL);
    for (k = 0; k < sizeof wrong_counts / sizeof wrong_counts[0]; k++) {
        CHECK(aniso_model_eval(&wrong_counts[k], in, 8, sentinel) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(aniso_model_eval_one(&wrong_counts[k], q.n, q.t, q.l, q.v, &one) == ANISO_STATUS_INVALID_ARGUMENT);
    }
    for (k = 0; k < sizeof unknown_kinds / sizeof unknown_kinds[0]; k++) {
        CHECK(aniso_model_eval(&unknown_kinds[k], in, 8, sentinel) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(aniso_model_eval_one(&unknown_kinds[k], q.n, q.t, q.l, q.v, &one) == ANISO_STATUS_INVALID_ARGUMENT);
    }
    for (k = 0; k < sizeof bad_parameters / sizeof bad_parameters[0]; k++) {
        CHECK(aniso_model_eval(&bad_parameters[k], in, 8, sentinel) == ANISO_STATUS_INVALID_PARAMETERS);
        CHECK(aniso_model_eval_one(&bad_parameters[k], q.n, q.t, q.l, q.v, &one) == ANISO_STATUS_INVALID_PARAMETERS);
    }
    CHECK(aniso_model_eval(NULL, in, 8, sentinel) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_eval(&takagi, NULL, 8, sentinel) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_eval(&takagi, in, 8, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_eval(&takagi, &holed, 8, sentinel) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_eval_one(NULL, q.n, q.t, q.l, q.v, &one) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_eval_one(&takagi, q.n, q.t, q.l, q.v, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_eval(NULL, NULL, 0, NULL) == ANISO_STATUS_OK);
    CHECK(aniso_model_eval(&ggx, in, 0, sentinel) == ANISO_STATUS_OK);
    CHECK(aniso_model_eval(&takagi, in, 4, misaligned) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_eval(&takagi, in, 8, p->columns[4]) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_eval(&takagi, in, SIZE_MAX / 2, sentinel) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_eval(misaligned_desc, in, 8, sentinel) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_eval_one(misaligned_desc, q.n, q.t, q.l, q.v, &one) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_eval_one(&takagi, q.n, q.t, q.l, q.v, (float *)((char *)&sentinel[2] + 2)) ==
          ANISO_STATUS_INVALID_ARGUMENT);
    /* Several errors at once: the first in the documented order. */
    CHECK(aniso_model_eval(&unknown_and_bad, in, 8, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_eval(&ggx, &holed, 8, misaligned) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_eval_one(&ggx, q.n, q.t, q.l, q.v, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_eval_one(&wrong_count_and_bad, q.n, q.t, q.l, q.v, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_model_eval(&unknown_and_bad, in, 4, misaligned) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_eval(&bad_parameters[4], in, 8, p->columns[9]) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_eval(&ggx, in, SIZE_MAX / 2, sentinel) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_eval(&wrong_count_and_bad, in, 8, sentinel) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_eval_one(&wrong_count_and_bad, q.n, q.t, q.l, q.v, &one) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_model_eval(&bad_parameters[5], in, 8, sentinel) == ANISO_STATUS_INVALID_PARAMETERS);
    CHECK(aniso_model_eval_one(&bad_parameters[6], q.n, q.t, q.l, q.v, &one) == ANISO_STATUS_INVALID_PARAMETERS);
    for (k = 0; k < 8; k++) CHECK(sentinel[k] == 7.0f);
    CHECK(one == 7.0f);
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

/* ---- BSDFs of any registered model: aniso_bsdf_new and the Fresnel descriptors. ---- */

static AnisoFresnelDesc schlick_desc(float r, float g, float bl) {
    AnisoFresnelDesc d;
    int k;
    d.kind = ANISO_FRESNEL_SCHLICK;
    d.parameter_count = 3;
    for (k = 0; k < ANISO_MAX_FRESNEL_PARAMETERS; k++) d.parameters[k] = NAN;
    d.parameters[0] = r;
    d.parameters[1] = g;
    d.parameters[2] = bl;
    return d;
}

/* Smith's Lambda of GGX for a unit local direction. */
static double ggx_lambda(double au, double av, D3 w) {
    return (sqrt(1.0 + (au * au * w.x * w.x + av * av * w.y * w.y) / (w.z * w.z)) - 1.0) / 2.0;
}

/* A Fresnel descriptor of 6 parameters. */
static AnisoFresnelDesc fresnel_desc6(AnisoFresnel kind, const float first[3], const float second[3]) {
    AnisoFresnelDesc d = schlick_desc(first[0], first[1], first[2]);
    d.kind = kind;
    d.parameter_count = 6;
    d.parameters[3] = second[0];
    d.parameters[4] = second[1];
    d.parameters[5] = second[2];
    return d;
}

/* The unpolarized reflectance onto eta + i k at cos_i, from the complex Fresnel amplitudes:
 * sin_t = sin_i / n, r_s = (cos_i - n cos_t) / (cos_i + n cos_t),
 * r_p = (n cos_i - cos_t) / (n cos_i + cos_t), R = (|r_s|^2 + |r_p|^2) / 2. */
static double textbook_conductor(double cos_i, double eta, double k) {
    /* n^2 = (eta^2 - k^2) + i 2 eta k; cos_t^2 = 1 - sin_i^2 / n^2. */
    const double n2r = eta * eta - k * k, n2i = 2.0 * eta * k, n2m = n2r * n2r + n2i * n2i;
    const double s2 = 1.0 - cos_i * cos_i;
    const double c2r = 1.0 - s2 * n2r / n2m, c2i = s2 * n2i / n2m;
    const double modulus = sqrt(sqrt(c2r * c2r + c2i * c2i));
    const double half_angle = atan2(c2i, c2r) / 2.0;
    const double ctr = modulus * cos(half_angle), cti = modulus * sin(half_angle);
    /* n cos_t and n cos_i. */
    const double nctr = eta * ctr - k * cti, ncti = eta * cti + k * ctr;
    const double ncir = eta * cos_i, ncii = k * cos_i;
    const double rs = ((cos_i - nctr) * (cos_i - nctr) + ncti * ncti) / ((cos_i + nctr) * (cos_i + nctr) + ncti * ncti);
    const double rp = ((ncir - ctr) * (ncir - ctr) + (ncii - cti) * (ncii - cti)) /
                      ((ncir + ctr) * (ncir + ctr) + (ncii + cti) * (ncii + cti));
    return (rs + rp) / 2.0;
}

/* F of channel c of a Fresnel descriptor at cos = E.h, from the formulas of each kind. */
static double textbook_fresnel(const AnisoFresnelDesc *d, int c, double cos_eh) {
    const double m = 1.0 - cos_eh, p = d->parameters[c], q = d->parameters[c + 3];
    const double bar = 1.0 / 7.0, schlick_bar = p + (1.0 - p) * pow(1.0 - bar, 5.0);
    double value;
    switch (d->kind) {
    case ANISO_FRESNEL_CONDUCTOR:
        return textbook_conductor(cos_eh, p, q);
    case ANISO_FRESNEL_F82_TINT:
        value = p + (1.0 - p) * pow(m, 5.0) - cos_eh * pow(m, 6.0) * schlick_bar * (1.0 - q) / (bar * pow(1.0 - bar, 6.0));
        return value < 0.0 ? 0.0 : value > 1.0 ? 1.0 : value;
    default:
        return p + (1.0 - p) * pow(m, 5.0);
    }
}

/* The GGX conductor in double precision: f (RGB, the Fresnel term at E.H) and pdf in the local
 * frame (u the tangent projected into the tangent plane, w the normal); 0 below the surface. */
static void textbook_ggx(double au, double av, const AnisoFresnelDesc *fresnel, D3 n, D3 t, D3 l, D3 e,
                         double f[3], double *pdf) {
    D3 u, v, w, ll, le, h;
    double d, hx, hy, hz, q, lambda_l, lambda_e, cos_eh;
    int c;
    f[0] = f[1] = f[2] = 0.0;
    *pdf = 0.0;
    if (!frame(n, t, &u, &v, &w) || !unit(l, &l) || !unit(e, &e)) return;
    ll = d3(dot(l, u), dot(l, v), dot(l, w));
    le = d3(dot(e, u), dot(e, v), dot(e, w));
    if (ll.z <= 0.0 || le.z <= 0.0 || !unit(add(ll, le), &h)) return;
    hx = h.x / au; hy = h.y / av; hz = h.z;
    q = hx * hx + hy * hy + hz * hz;
    d = 1.0 / (pi * au * av * q * q);
    lambda_l = ggx_lambda(au, av, ll);
    lambda_e = ggx_lambda(au, av, le);
    cos_eh = dot(le, h);
    for (c = 0; c < 3; c++)
        f[c] = textbook_fresnel(fresnel, c, cos_eh) * d / ((1.0 + lambda_l + lambda_e) * 4.0 * ll.z * le.z);
    *pdf = d / ((1.0 + lambda_e) * 4.0 * le.z);
}

/* The GGX BSDF of (au, av) and a Fresnel term against textbook_ggx at b's points, 1e-4
 * relative. */
static void check_bsdf_ggx_values(BsdfPoints *b, float au, float av, AnisoFresnelDesc fresnel) {
    const AnisoModelDesc ggx = model_desc(ANISO_MODEL_GGX, 2, au, av, 0.0f);
    AnisoBsdf *bsdf = NULL;
    size_t k, lit = 0;
    CHECK(aniso_bsdf_new(&ggx, &fresnel, &bsdf) == ANISO_STATUS_OK && bsdf != NULL);
    if (bsdf == NULL) return;
    CHECK(aniso_bsdf_eval(bsdf, &b->in, M, &b->value) == ANISO_STATUS_OK);
    CHECK(aniso_bsdf_pdf(bsdf, &b->in, M, b->pdf) == ANISO_STATUS_OK);
    for (k = 0; k < M; k++) {
        D3 n = d3(b->nx[k], b->ny[k], b->nz[k]), t = d3(b->tx[k], b->ty[k], b->tz[k]);
        D3 l = d3(b->lx[k], b->ly[k], b->lz[k]), e = d3(b->vx[k], b->vy[k], b->vz[k]);
        double f[3], pdf;
        textbook_ggx(au, av, &fresnel, n, t, l, e, f, &pdf);
        lit += pdf > 0.0;
        CHECK(fabs(b->fr[k] - f[0]) <= 1e-4 * f[0] && fabs(b->fg[k] - f[1]) <= 1e-4 * f[1] &&
              fabs(b->fb[k] - f[2]) <= 1e-4 * f[2]);
        CHECK(fabs(b->pdf[k] - pdf) <= 1e-4 * pdf);
    }
    CHECK(lit > M / 3);
    aniso_bsdf_free(bsdf);
}

/* aniso_fresnel_metal, and aniso_bsdf_new for every listed model: Takagi and Ohira bit for
 * bit the ABI 1 constructors' BSDFs, GGX against textbook_ggx; the errors (NULL, then layout,
 * then kinds and counts, then parameters; *out untouched). */
static void check_bsdf_registry(BsdfPoints *b) {
    static float gr[M], gg[M], gb[M];
    const AnisoModelDesc takagi = model_desc(ANISO_MODEL_TAKAGI, 3, 1.0f, 4.0f, 40.0f);
    const AnisoModelDesc ohira_iso = model_desc(ANISO_MODEL_OHIRA, 3, 1.0f, 1.0f, 20.0f);
    const AnisoModelDesc bad_model = model_desc(ANISO_MODEL_GGX, 2, 0.05f, 0.0f, 0.0f);
    const AnisoModelDesc unknown_model = model_desc(9u, 2, 0.05f, 0.3f, 0.0f);
    const AnisoModelDesc wrong_count = model_desc(ANISO_MODEL_GGX, 3, 0.05f, 0.3f, 0.3f);
    const AnisoFresnelDesc white = schlick_desc(1.0f, 1.0f, 1.0f), too_bright = schlick_desc(1.5f, 0.5f, 0.5f);
    const AnisoFresnelDesc negative = schlick_desc(0.5f, -0.1f, 0.5f), not_finite = schlick_desc(0.5f, 0.5f, NAN);
    const float copper_like[3] = {0.95f, 0.64f, 0.54f}, grey[3] = {0.04f, 0.04f, 0.04f};
    AnisoFresnelDesc gold, fresnel, unknown_fresnel = white, short_fresnel = white, long_fresnel = white;
    AnisoFresnelDesc sentinel_fresnel;
    AnisoSoa3Mut back;
    AnisoBsdf *made = NULL, *untouched = (AnisoBsdf *)&passed;
    union {
        AnisoModelDesc desc;
        char bytes[sizeof(AnisoModelDesc) + sizeof(float)];
    } storage;
    const AnisoModelDesc *misaligned = (const AnisoModelDesc *)(storage.bytes + 1);
    uint32_t i, metal;
    size_t k;
    memcpy(storage.bytes + 1, &takagi, sizeof takagi);
    unknown_fresnel.kind = 0u;
    short_fresnel.parameter_count = 2;
    long_fresnel.parameter_count = 4;
    back.x = gr; back.y = gg; back.z = gb;
    /* Fresnel descriptors of the measured metals: Schlick with F0 in [0, 1], and the conductor
     * of eta > 0, k >= 0 whose normal-incidence reflectance is that F0. */
    for (metal = ANISO_METAL_ALUMINIUM; metal <= ANISO_METAL_BRASS; metal++) {
        AnisoFresnelDesc conductor;
        memset(&fresnel, 0, sizeof fresnel);
        CHECK(aniso_fresnel_metal(metal, &fresnel) == ANISO_STATUS_OK);
        CHECK(fresnel.kind == ANISO_FRESNEL_SCHLICK && fresnel.parameter_count == 3);
        for (k = 0; k < 3; k++) CHECK(fresnel.parameters[k] >= 0.0f && fresnel.parameters[k] <= 1.0f);
        CHECK(aniso_fresnel_metal_conductor(metal, &conductor) == ANISO_STATUS_OK);
        CHECK(conductor.kind == ANISO_FRESNEL_CONDUCTOR && conductor.parameter_count == 6);
        for (k = 0; k < 3; k++) {
            CHECK(conductor.parameters[k] > 0.0f && conductor.parameters[k + 3] >= 0.0f);
            CHECK(fabs(textbook_conductor(1.0, conductor.parameters[k], conductor.parameters[k + 3]) -
                       fresnel.parameters[k]) <= 1e-6);
        }
    }
    memset(&sentinel_fresnel, 0x5a, sizeof sentinel_fresnel);
    fresnel = sentinel_fresnel;
    CHECK(aniso_fresnel_metal(0u, &fresnel) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_fresnel_metal(ANISO_METAL_BRASS + 1, &fresnel) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_fresnel_metal(ANISO_METAL_GOLD, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_fresnel_metal(99u, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_fresnel_metal_conductor(0u, &fresnel) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_fresnel_metal_conductor(ANISO_METAL_BRASS + 1, &fresnel) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_fresnel_metal_conductor(99u, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(memcmp(&fresnel, &sentinel_fresnel, sizeof fresnel) == 0);
    /* Every listed model's default descriptor makes a BSDF. */
    for (i = 0; i < aniso_model_count(); i++) {
        AnisoModelInfo info;
        AnisoModelDesc desc;
        made = NULL;
        CHECK(aniso_model_info(i, &info) == ANISO_STATUS_OK && aniso_model_default(info.kind, &desc) == ANISO_STATUS_OK);
        CHECK(aniso_bsdf_new(&desc, &white, &made) == ANISO_STATUS_OK && made != NULL);
        CHECK(made == NULL || aniso_bsdf_pdf(made, &b->in, M, b->pdf) == ANISO_STATUS_OK);
        aniso_bsdf_free(made);
    }
    /* Takagi with gold, and Ohira with p = q: the ABI 1 constructors' BSDFs, bit for bit. */
    CHECK(aniso_fresnel_metal(ANISO_METAL_GOLD, &gold) == ANISO_STATUS_OK);
    made = NULL;
    CHECK(aniso_bsdf_new(&takagi, &gold, &made) == ANISO_STATUS_OK && made != NULL);
    CHECK(aniso_bsdf_eval(b->gold, &b->in, M, &b->value) == ANISO_STATUS_OK);
    CHECK(aniso_bsdf_eval(made, &b->in, M, &back) == ANISO_STATUS_OK);
    CHECK(memcmp(gr, b->fr, sizeof gr) == 0 && memcmp(gg, b->fg, sizeof gg) == 0 && memcmp(gb, b->fb, sizeof gb) == 0);
    aniso_bsdf_free(made);
    made = NULL;
    CHECK(aniso_bsdf_new(&ohira_iso, &white, &made) == ANISO_STATUS_OK && made != NULL);
    CHECK(aniso_bsdf_pdf(b->ohira, &b->in, M, gr) == ANISO_STATUS_OK);
    CHECK(aniso_bsdf_pdf(made, &b->in, M, gg) == ANISO_STATUS_OK);
    CHECK(memcmp(gr, gg, sizeof gr) == 0);
    aniso_bsdf_free(made);
    /* GGX against its formulas: the default lobe with white F0, others with coloured F0s, a
     * measured conductor and F82-tint. */
    {
        const float tint[3] = {0.8f, 0.9f, 0.6f};
        AnisoFresnelDesc conductor;
        CHECK(aniso_fresnel_metal_conductor(ANISO_METAL_COPPER, &conductor) == ANISO_STATUS_OK);
        check_bsdf_ggx_values(b, 0.05f, 0.3f, white);
        check_bsdf_ggx_values(b, 0.4f, 0.15f, schlick_desc(copper_like[0], copper_like[1], copper_like[2]));
        check_bsdf_ggx_values(b, 0.25f, 0.25f, schlick_desc(grey[0], grey[1], grey[2]));
        check_bsdf_ggx_values(b, 0.3f, 0.1f, conductor);
        check_bsdf_ggx_values(b, 0.1f, 0.3f, fresnel_desc6(ANISO_FRESNEL_F82_TINT, copper_like, tint));
    }
    /* Errors: *out untouched. */
    CHECK(aniso_bsdf_new(NULL, &white, &untouched) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_bsdf_new(&takagi, NULL, &untouched) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_bsdf_new(&takagi, &white, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_bsdf_new(misaligned, &white, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_bsdf_new(&unknown_model, &white, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_bsdf_new(&wrong_count, &white, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_bsdf_new(&takagi, &unknown_fresnel, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_bsdf_new(&takagi, &short_fresnel, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_bsdf_new(&takagi, &long_fresnel, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_bsdf_new(&bad_model, &white, &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
    CHECK(aniso_bsdf_new(&takagi, &too_bright, &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
    CHECK(aniso_bsdf_new(&takagi, &negative, &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
    CHECK(aniso_bsdf_new(&takagi, &not_finite, &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
    {
        const float eta[3] = {1.5f, 1.0f, 0.5f}, k3[3] = {3.0f, 2.0f, 1.0f}, zero_eta[3] = {1.5f, 0.0f, 0.5f};
        const float negative_k[3] = {3.0f, -0.5f, 1.0f}, infinite_k[3] = {3.0f, 2.0f, INFINITY};
        const float bright_tint[3] = {1.0f, 1.5f, 1.0f};
        AnisoFresnelDesc conductor_as_schlick = fresnel_desc6(ANISO_FRESNEL_CONDUCTOR, eta, k3);
        conductor_as_schlick.parameter_count = 3;
        CHECK(aniso_bsdf_new(&takagi, &conductor_as_schlick, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(aniso_bsdf_new(&takagi, &(AnisoFresnelDesc){0}, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(aniso_bsdf_new(&takagi, (const AnisoFresnelDesc[]){fresnel_desc6(ANISO_FRESNEL_CONDUCTOR, zero_eta, k3)},
                             &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
        CHECK(aniso_bsdf_new(&takagi, (const AnisoFresnelDesc[]){fresnel_desc6(ANISO_FRESNEL_CONDUCTOR, eta, negative_k)},
                             &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
        CHECK(aniso_bsdf_new(&takagi, (const AnisoFresnelDesc[]){fresnel_desc6(ANISO_FRESNEL_CONDUCTOR, eta, infinite_k)},
                             &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
        CHECK(aniso_bsdf_new(&takagi, (const AnisoFresnelDesc[]){fresnel_desc6(ANISO_FRESNEL_F82_TINT, copper_like, bright_tint)},
                             &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
    }
    /* Several errors at once: NULL, then layout, then kinds and counts, then parameters. */
    CHECK(aniso_bsdf_new(&unknown_model, &unknown_fresnel, NULL) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_bsdf_new(&bad_model, NULL, &untouched) == ANISO_STATUS_NULL_POINTER);
    CHECK(aniso_bsdf_new(&unknown_model, &too_bright, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_bsdf_new(&bad_model, &unknown_fresnel, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_bsdf_new(&bad_model, &short_fresnel, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
    CHECK(aniso_bsdf_new(&bad_model, &too_bright, &untouched) == ANISO_STATUS_INVALID_PARAMETERS);
    /* Flags: 0 is aniso_bsdf_new bit for bit; the D cos sampler draws other directions with the
     * same f; an unknown flag is refused after the NULL pointers. */
    {
        AnisoBsdf *visible = NULL, *paper = NULL;
        CHECK(aniso_bsdf_new_with_flags(&takagi, &white, 0u, &visible) == ANISO_STATUS_OK && visible != NULL);
        CHECK(aniso_bsdf_new_with_flags(&takagi, &white, ANISO_BSDF_FLAG_SAMPLE_DISTRIBUTION, &paper) == ANISO_STATUS_OK
              && paper != NULL);
        CHECK(aniso_bsdf_eval(visible, &b->in, M, &b->value) == ANISO_STATUS_OK);
        CHECK(aniso_bsdf_eval(paper, &b->in, M, &back) == ANISO_STATUS_OK);
        CHECK(memcmp(gr, b->fr, sizeof gr) == 0 && memcmp(gg, b->fg, sizeof gg) == 0 && memcmp(gb, b->fb, sizeof gb) == 0);
        CHECK(aniso_bsdf_pdf(visible, &b->in, M, gr) == ANISO_STATUS_OK);
        CHECK(aniso_bsdf_pdf(paper, &b->in, M, gg) == ANISO_STATUS_OK);
        CHECK(memcmp(gr, gg, sizeof gr) != 0);
        aniso_bsdf_free(visible);
        aniso_bsdf_free(paper);
        CHECK(aniso_bsdf_new_with_flags(&takagi, &white, 1u << 31, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
        CHECK(aniso_bsdf_new_with_flags(&takagi, &white, 1u << 31, NULL) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_bsdf_new_with_flags(&bad_model, &white, 1u << 30, &untouched) == ANISO_STATUS_INVALID_ARGUMENT);
    }
    CHECK(untouched == (AnisoBsdf *)&passed);
}

/* The mean weight of M samples at b's view (the directional albedo) and its standard error. */
static double sampled_albedo(const AnisoBsdf *bsdf, BsdfPoints *b, double *error) {
    double sum = 0.0, sum2 = 0.0, mean;
    size_t k;
    CHECK(aniso_bsdf_sample(bsdf, &b->sample_in, M, &b->sample_out) == ANISO_STATUS_OK);
    for (k = 0; k < M; k++) {
        sum += b->wr[k];
        sum2 += (double)b->wr[k] * b->wr[k];
    }
    mean = sum / M;
    *error = sqrt((sum2 / M - mean * mean) / M);
    return mean;
}

/* ANISO_BSDF_FLAG_ENERGY_COMPENSATION: with F0 = 1 a white furnace, the albedo 1 that single
 * scattering misses (Takagi, GGX), the f of single scattering plus a lobe that is >= 0;
 * Ohira's lobe bit for bit without the flag. */
static void check_bsdf_energy_compensation(BsdfPoints *b) {
    static float gr[M], gg[M], gb[M];
    const AnisoModelDesc models[3] = {model_desc(ANISO_MODEL_TAKAGI, 3, 1.0f, 4.0f, 40.0f),
                                      model_desc(ANISO_MODEL_GGX, 2, 1.0f, 0.6f, 0.0f),
                                      model_desc(ANISO_MODEL_OHIRA, 3, 1.0f, 4.0f, 20.0f)};
    const AnisoFresnelDesc white = schlick_desc(1.0f, 1.0f, 1.0f);
    AnisoSoa3Mut back;
    size_t m, k;
    back.x = gr; back.y = gg; back.z = gb;
    for (m = 0; m < 3; m++) {
        AnisoBsdf *single = NULL, *compensated = NULL;
        double single_error, compensated_error, single_albedo, compensated_albedo;
        int facets = models[m].kind != ANISO_MODEL_OHIRA, larger = 0;
        CHECK(aniso_bsdf_new_with_flags(&models[m], &white, 0u, &single) == ANISO_STATUS_OK);
        CHECK(aniso_bsdf_new_with_flags(&models[m], &white, ANISO_BSDF_FLAG_ENERGY_COMPENSATION, &compensated)
              == ANISO_STATUS_OK);
        CHECK(aniso_bsdf_eval(single, &b->in, M, &b->value) == ANISO_STATUS_OK);
        CHECK(aniso_bsdf_eval(compensated, &b->in, M, &back) == ANISO_STATUS_OK);
        for (k = 0; k < M; k++) {
            CHECK(facets ? gr[k] >= b->fr[k] * (1.0f - 1e-6f) && gb[k] >= b->fb[k] * (1.0f - 1e-6f)
                         : gr[k] == b->fr[k] && gg[k] == b->fg[k] && gb[k] == b->fb[k]);
            larger += gr[k] > b->fr[k] * 1.01f;
        }
        CHECK(facets ? larger > M / 4 : larger == 0);
        single_albedo = sampled_albedo(single, b, &single_error);
        compensated_albedo = sampled_albedo(compensated, b, &compensated_error);
        if (facets) {
            CHECK(single_albedo < 0.97 - 3.0 * single_error);
            CHECK(fabs(compensated_albedo - 1.0) <= 3e-3 + 4.0 * compensated_error);
        } else {
            CHECK(compensated_albedo == single_albedo);
        }
        aniso_bsdf_free(single);
        aniso_bsdf_free(compensated);
    }
}

static void check_bsdfs(void) {
    static BsdfPoints b;
    init_bsdf_points(&b);
    check_bsdf_new(&b);
    check_bsdf_registry(&b);
    check_bsdf_energy_compensation(&b);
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
    /* 0.3's fields: covered by struct_size, the linked functions. */
    CHECK(plugin->struct_size >= offsetof(AnisoPlugin, bsdf_new) + sizeof plugin->bsdf_new);
    CHECK(offsetof(AnisoPlugin, model_count) > offsetof(AnisoPlugin, bsdf_eval_pdf));
    CHECK(plugin->model_count == aniso_model_count && plugin->model_info == aniso_model_info);
    CHECK(plugin->model_find == aniso_model_find && plugin->model_default == aniso_model_default);
    CHECK(plugin->model_eval == aniso_model_eval && plugin->model_eval_one == aniso_model_eval_one);
    CHECK(plugin->fresnel_metal == aniso_fresnel_metal && plugin->bsdf_new == aniso_bsdf_new);
    /* 0.4's fields. */
    CHECK(plugin->struct_size >= offsetof(AnisoPlugin, bsdf_new_with_flags) + sizeof plugin->bsdf_new_with_flags);
    CHECK(plugin->fresnel_metal_conductor == aniso_fresnel_metal_conductor);
    CHECK(plugin->bsdf_new_with_flags == aniso_bsdf_new_with_flags);
    CHECK(plugin->model_count() == aniso_model_count());
    {
        const AnisoModelDesc takagi = model_desc(ANISO_MODEL_TAKAGI, 3, 1.0f, 4.0f, 40.0f);
        CHECK(plugin->model_eval(&takagi, &p->in, p->n, p->out) == ANISO_STATUS_OK);
        check_column(p, p->out, 12, 80.0f);
    }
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
    check_registry_listing();
    check_registry_eval(&p);
    check_registry_eval_errors(&p);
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
