/* The C smoke test of libaniso: every entry point, every error path, and the results
 * checked against reference values written by the Rust core (ffi_vectors example).
 * Usage: smoke VECTORS_FILE */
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

static float from_bits(unsigned long bits) {
    uint32_t b = (uint32_t)bits;
    float f;
    memcpy(&f, &b, sizeof f);
    return f;
}

/* The stated SIMD bound: 1e-5 relative, or 1e-5 of the lobe's peak near zero. */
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

int main(int argc, char **argv) {
    FILE *file;
    unsigned long count = 0;
    size_t n, i;
    int c;
    float *columns[COLUMNS];
    float *out, *rgb[3];
    AnisoShadingSoa in;
    AnisoMicrofacetParams mp = {1.0f, 4.0f, 40.0f};
    AnisoOhiraParams op = {1.0f, 4.0f, 20.0f};
    AnisoStatus status;

    if (argc != 2 || (file = fopen(argv[1], "r")) == NULL || fscanf(file, "%lu", &count) != 1) {
        fprintf(stderr, "usage: smoke VECTORS_FILE (written by the ffi_vectors example)\n");
        return 2;
    }
    n = (size_t)count;
    for (c = 0; c < COLUMNS; c++) columns[c] = malloc(n * sizeof(float));
    for (i = 0; i < n; i++) {
        for (c = 0; c < COLUMNS; c++) {
            unsigned long bits;
            if (fscanf(file, "%lx", &bits) != 1) {
                fprintf(stderr, "bad vectors file\n");
                return 2;
            }
            columns[c][i] = from_bits(bits);
        }
    }
    fclose(file);
    out = malloc(n * sizeof(float));
    for (c = 0; c < 3; c++) rgb[c] = malloc(n * sizeof(float));
    in.normal = soa(columns, 0);
    in.tangent = soa(columns, 3);
    in.light = soa(columns, 6);
    in.view = soa(columns, 9);

    /* Version and messages. */
    {
        char expected[32];
        sprintf(expected, "%d.%d.%d", ANISO_VERSION_MAJOR, ANISO_VERSION_MINOR, ANISO_VERSION_PATCH);
        CHECK(strcmp(aniso_version_string(), expected) == 0);
        CHECK(strcmp(aniso_status_message(ANISO_STATUS_OK), "ok") == 0);
        CHECK(aniso_status_message(ANISO_STATUS_NULL_POINTER) != NULL);
        CHECK(aniso_status_message(ANISO_STATUS_INVALID_PARAMETERS) != NULL);
        CHECK(aniso_status_message(ANISO_STATUS_INVALID_ARGUMENT) != NULL);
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
        CHECK(tx[2] == 1.0f && ty[2] == 0.0f && tz[2] == 0.0f);
        CHECK(aniso_tangents_linear(&linear, &positions, NULL, POINTS, &tangents) == ANISO_STATUS_NULL_POINTER);
        CHECK(aniso_tangents_linear(NULL, NULL, NULL, 0, NULL) == ANISO_STATUS_OK);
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
