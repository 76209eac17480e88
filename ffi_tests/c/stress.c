/* Concurrency stress test of libaniso: many threads call every evaluation entry point at once
 * (the ABI 1 calls, the registry's aniso_model_eval and a BSDF of aniso_bsdf_new), on shared
 * and on distinct inputs, for a bounded time, and compare every result bit for bit with a
 * single-threaded run; other threads create and free materials and BSDFs of every registered
 * model meanwhile.
 * Usage: stress [THREADS] [MILLISECONDS] [MIN_ROUNDS]: each evaluating thread runs until the
 * time is up and it has done at least MIN_ROUNDS rounds (default 1). */
#define _POSIX_C_SOURCE 200809L
#include "aniso.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define N 1000
#define MAX_THREADS 64

typedef struct {
    float columns[12][N];
    float positions[3][N];
} Inputs;

typedef struct {
    float microfacet[N], ohira[N], rgb[3][N], tangent[3][N];
    float model_takagi[N], model_ohira[N], bsdf_f[3][N], bsdf_pdf[N];
} Results;

static Inputs shared;
static Results reference;
static AnisoMaterial *shared_material;
static AnisoBsdf *shared_bsdf;
static double deadline;
static int failures;
static long rounds;
static long min_rounds = 1;
static pthread_mutex_t failures_lock = PTHREAD_MUTEX_INITIALIZER;

static const AnisoMicrofacetParams micro = {1.0f, 4.0f, 40.0f};
static const AnisoOhiraParams ohira = {1.0f, 4.0f, 20.0f};
static const AnisoSpunField spun = {{0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};

/* A registry descriptor of up to three parameters. */
static AnisoModelDesc model_desc(AnisoModel kind, uint32_t count, float p0, float p1, float p2) {
    AnisoModelDesc d;
    memset(&d, 0, sizeof d);
    d.kind = kind;
    d.parameter_count = count;
    d.parameters[0] = p0;
    d.parameters[1] = p1;
    d.parameters[2] = p2;
    return d;
}

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void fill(Inputs *in, unsigned seed) {
    int i, c;
    for (i = 0; i < N; i++) {
        for (c = 0; c < 12; c++) {
            seed = seed * 1664525u + 1013904223u;
            in->columns[c][i] = (float)(seed >> 8) / 16777216.0f * 2.0f - 1.0f;
        }
        for (c = 0; c < 3; c++) in->positions[c][i] = in->columns[3 + c][i];
    }
}

static AnisoShadingSoa batch(const Inputs *in, const float *tangent[3]) {
    AnisoShadingSoa s;
    s.normal.x = in->columns[0]; s.normal.y = in->columns[1]; s.normal.z = in->columns[2];
    s.tangent.x = tangent[0]; s.tangent.y = tangent[1]; s.tangent.z = tangent[2];
    s.light.x = in->columns[6]; s.light.y = in->columns[7]; s.light.z = in->columns[8];
    s.view.x = in->columns[9]; s.view.y = in->columns[10]; s.view.z = in->columns[11];
    return s;
}

/* Every entry point once over `in`, into `out`, with `material`. Returns 0 on success. */
static int evaluate(const Inputs *in, const AnisoMaterial *material, Results *out) {
    const AnisoModelDesc takagi = model_desc(ANISO_MODEL_TAKAGI, 3, micro.a, micro.b, micro.c);
    const AnisoModelDesc lobe = model_desc(ANISO_MODEL_OHIRA, 3, ohira.p, ohira.q, ohira.r);
    AnisoSoa3 positions, normals;
    AnisoSoa3Mut tangents, rgb, f;
    const float *tangent[3];
    AnisoShadingSoa s;
    positions.x = in->positions[0]; positions.y = in->positions[1]; positions.z = in->positions[2];
    normals.x = in->columns[0]; normals.y = in->columns[1]; normals.z = in->columns[2];
    tangents.x = out->tangent[0]; tangents.y = out->tangent[1]; tangents.z = out->tangent[2];
    rgb.x = out->rgb[0]; rgb.y = out->rgb[1]; rgb.z = out->rgb[2];
    if (aniso_tangents_spun(&spun, &positions, &normals, N, &tangents) != ANISO_STATUS_OK) return 1;
    tangent[0] = out->tangent[0]; tangent[1] = out->tangent[1]; tangent[2] = out->tangent[2];
    s = batch(in, tangent);
    if (aniso_microfacet_eval(&micro, &s, N, out->microfacet) != ANISO_STATUS_OK) return 1;
    if (aniso_ohira_eval(&ohira, &s, N, out->ohira) != ANISO_STATUS_OK) return 1;
    if (aniso_material_shade(material, &s, N, &rgb) != ANISO_STATUS_OK) return 1;
    if (aniso_model_eval(&takagi, &s, N, out->model_takagi) != ANISO_STATUS_OK) return 1;
    if (aniso_model_eval(&lobe, &s, N, out->model_ohira) != ANISO_STATUS_OK) return 1;
    f.x = out->bsdf_f[0]; f.y = out->bsdf_f[1]; f.z = out->bsdf_f[2];
    if (aniso_bsdf_eval_pdf(shared_bsdf, &s, N, &f, out->bsdf_pdf) != ANISO_STATUS_OK) return 1;
    return 0;
}

static void fail(const char *what) {
    pthread_mutex_lock(&failures_lock);
    failures++;
    fprintf(stderr, "stress: %s\n", what);
    pthread_mutex_unlock(&failures_lock);
}

static void *evaluator(void *arg) {
    int distinct = (int)(size_t)arg % 2;
    Inputs *own = distinct ? malloc(sizeof *own) : NULL;
    Results *mine = malloc(sizeof *mine), *expected = distinct ? malloc(sizeof *expected) : &reference;
    if (distinct) {
        fill(own, 7u + (unsigned)(size_t)arg);
        if (evaluate(own, shared_material, expected)) fail("single-threaded run on distinct inputs failed");
    }
    long done = 0;
    while (now() < deadline || done < min_rounds) {
        if (evaluate(distinct ? own : &shared, shared_material, mine)) fail("an entry point failed");
        if (memcmp(mine, expected, sizeof *mine) != 0) fail("results differ from the single-threaded run");
        done++;
    }
    pthread_mutex_lock(&failures_lock);
    rounds += done;
    pthread_mutex_unlock(&failures_lock);
    free(mine);
    if (distinct) {
        free(own);
        free(expected);
    }
    return NULL;
}

static void *material_churn(void *arg) {
    AnisoSpecular specular;
    AnisoVec3 colour = {0.8f, 0.3f, 0.1f};
    Results *mine = malloc(sizeof *mine);
    unsigned count = 0;
    (void)arg;
    memset(&specular, 0, sizeof specular);
    specular.model = ANISO_MODEL_MICROFACET;
    specular.microfacet = micro;
    while (now() < deadline) {
        AnisoMaterial *m = NULL;
        AnisoBsdf *b = NULL;
        AnisoModelInfo info;
        AnisoModelDesc desc;
        AnisoFresnelDesc fresnel;
        /* A BSDF of each registered model in turn, with a measured conductor. */
        if (aniso_model_info(count % aniso_model_count(), &info) != ANISO_STATUS_OK ||
            aniso_model_default(info.kind, &desc) != ANISO_STATUS_OK ||
            aniso_fresnel_metal_conductor(ANISO_METAL_ALUMINIUM + count % ANISO_METAL_BRASS, &fresnel) != ANISO_STATUS_OK ||
            aniso_bsdf_new(&desc, &fresnel, &b) != ANISO_STATUS_OK || !b)
            fail("bsdf_new failed");
        aniso_bsdf_free(b);
        if (aniso_material_new_metal(&specular, colour, &m) != ANISO_STATUS_OK || !m) fail("material_new failed");
        if ((count++ & 15u) == 0 && evaluate(&shared, m, mine)) fail("evaluation with a fresh material failed");
        aniso_material_free(m);
    }
    free(mine);
    return NULL;
}

int main(int argc, char **argv) {
    int threads = argc > 1 ? atoi(argv[1]) : 8, i;
    double milliseconds = argc > 2 ? atof(argv[2]) : 1000.0;
    pthread_t pool[MAX_THREADS];
    AnisoSpecular specular;
    AnisoVec3 colour = {0.9f, 0.8f, 0.6f};
    if (argc > 3) min_rounds = atol(argv[3]);
    if (threads < 3 || threads > MAX_THREADS) threads = 8;
    memset(&specular, 0, sizeof specular);
    specular.model = ANISO_MODEL_MICROFACET;
    specular.microfacet = micro;
    if (aniso_material_new_metal(&specular, colour, &shared_material) != ANISO_STATUS_OK) return 2;
    {
        const AnisoModelDesc ggx = model_desc(ANISO_MODEL_GGX, 2, 0.05f, 0.3f, 0.0f);
        AnisoFresnelDesc gold;
        if (aniso_fresnel_metal_conductor(ANISO_METAL_GOLD, &gold) != ANISO_STATUS_OK) return 2;
        if (aniso_bsdf_new(&ggx, &gold, &shared_bsdf) != ANISO_STATUS_OK) return 2;
    }
    fill(&shared, 1u);
    if (evaluate(&shared, shared_material, &reference)) return 2;
    deadline = now() + milliseconds / 1000.0;
    for (i = 0; i < threads; i++)
        pthread_create(&pool[i], NULL, i < threads - 2 ? evaluator : material_churn, (void *)(size_t)i);
    for (i = 0; i < threads; i++) pthread_join(pool[i], NULL);
    aniso_material_free(shared_material);
    aniso_bsdf_free(shared_bsdf);
    printf("stress: %d threads for %.0f ms, %ld rounds compared: %ld passed, %d failed\n", threads, milliseconds, rounds,
           rounds - failures, failures);
    if (rounds == 0) {
        fprintf(stderr, "stress: no round finished in %.0f ms; give it more time\n", milliseconds);
        return 1;
    }
    return failures == 0 ? 0 : 1;
}
