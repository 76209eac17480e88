// aniso.glsl: the local shading of aniso's models (the paper's eq. 9 and Ohira's eq. 5) and
// the colour equation (eq. 7), for real-time renderers.
//
// One source for GLSL ES 3.00 (WebGL2) and GLSL 4.50: include it after the `#version` line
// (and, in GLSL ES, `precision highp float; precision highp int;`). It declares no inputs,
// outputs or uniforms of its own.
//
// Models carry the C ABI's numbers (`ANISO_MODEL_*` of aniso.h) and take their parameters in
// the registry's order (`aniso_model_info`):
//   ANISO_MODEL_TAKAGI (microfacet), eq. 9:  params = (a, b, c)
//   ANISO_MODEL_OHIRA, eq. 5:                params = (p, q, r)
// A model without a local-shading form (ANISO_MODEL_GGX) gives 0.
//
// Vectors need not be unit length; each is first scaled by the exact power of two that brings
// its largest component into [1, 2), as the CPU kernels do, so any finite non-zero vector has a
// direction. Degenerate input gives 0, never NaN: a zero, NaN or infinite vector, a tangent
// parallel to the normal, opposite light and eye (eq. 14). Subnormal vectors give 0 where the
// GPU flushes them to zero. The thresholds are the library's (`aniso::limits`).

const float ANISO_PARALLEL_SINE_SQUARED = 1e-10;
const float ANISO_MIN_HALF_VECTOR_LENGTH_SQUARED = 1e-10;
const float ANISO_PARALLEL_MIRROR_SINE_SQUARED = 1e-10;

// The finiteness tests read the bits: a compiler may take every float to be finite and drop
// comparisons with FLT_MAX (compared so, SwiftShader took an infinite vector for a usable one).
const uint ANISO_EXPONENT_BITS = 0x7f800000u;

const int ANISO_MODEL_TAKAGI = 1;
const int ANISO_MODEL_OHIRA = 2;
const int ANISO_MODEL_GGX = 3;

// `v` scaled by 2^(127 - e), `e` the biased exponent of its largest component (capped at 253):
// that component lands in [1, 2). Exact, and a no-op on the direction.
vec3 aniso_prescaled(vec3 v) {
    vec3 a = abs(v);
    uint exponent = floatBitsToUint(max(max(a.x, a.y), a.z)) & ANISO_EXPONENT_BITS;
    return v * uintBitsToFloat((254u << 23) - min(exponent, 253u << 23));
}

// A squared length of a prescaled vector that has a direction: in [FLT_MIN, FLT_MAX], so not
// zero, subnormal, infinite or NaN.
bool aniso_usable(float length_squared) {
    uint bits = floatBitsToUint(length_squared);
    uint exponent = bits & ANISO_EXPONENT_BITS;
    return bits < 0x80000000u && exponent != 0u && exponent != ANISO_EXPONENT_BITS;
}

// `numerator / denominator` where `ok` and the quotient is finite and >= 0, else 0.
float aniso_guarded_quotient(bool ok, float numerator, float denominator) {
    float value = numerator / denominator;
    bool finite = (floatBitsToUint(value) & ANISO_EXPONENT_BITS) != ANISO_EXPONENT_BITS;
    return (ok && finite && value >= 0.0) ? value : 0.0;
}

// A shading point with its vectors prescaled and the surface frame (section 3) unnormalized:
// `across = T |N|^2 - N (T.N)` is the tangent's part across the normal, `|N|^2` times.
struct AnisoPoint {
    vec3 normal;
    vec3 light;
    vec3 view;
    float normal_squared;
    float light_squared;
    float view_squared;
    vec3 across;
    float across_squared;
    bool directions_ok; // normal, light and view have directions
    bool frame_ok;      // and the tangent is not parallel to the normal
};

AnisoPoint aniso_point(vec3 normal, vec3 tangent, vec3 light, vec3 view) {
    AnisoPoint p;
    p.normal = aniso_prescaled(normal);
    vec3 t = aniso_prescaled(tangent);
    p.light = aniso_prescaled(light);
    p.view = aniso_prescaled(view);
    p.normal_squared = dot(p.normal, p.normal);
    p.light_squared = dot(p.light, p.light);
    p.view_squared = dot(p.view, p.view);
    float tangent_squared = dot(t, t);
    p.across = t * p.normal_squared - p.normal * dot(t, p.normal);
    p.across_squared = dot(p.across, p.across);
    // |across|^2 = |T|^2 |N|^4 sin^2(T, N).
    bool not_parallel = p.across_squared >
        ANISO_PARALLEL_SINE_SQUARED * tangent_squared * (p.normal_squared * p.normal_squared);
    p.directions_ok = aniso_usable(p.normal_squared) && aniso_usable(p.light_squared) && aniso_usable(p.view_squared);
    p.frame_ok = aniso_usable(p.normal_squared) && aniso_usable(tangent_squared) && aniso_usable(p.across_squared)
        && not_parallel;
    return p;
}

// Eq. 9, the chord phi(H) of the ellipsoid with semi-axes a (along the scratches), b (across)
// and c (along the normal), for H = L/|L| + E/|E| (eq. 14), multiplied through by squared
// lengths. With h = L|E| + E|L|:
// phi = 2c (h.N) |N| |h| |across|^2
//     / ((c/a)^2 (h.across)^2 |N|^2 + (c/b)^2 (h.(N x across))^2 + (h.N)^2 |across|^2).
float aniso_takagi_phi(vec3 abc, AnisoPoint p) {
    float along_squared = (abc.z / abc.x) * (abc.z / abc.x);
    float across_squared = (abc.z / abc.y) * (abc.z / abc.y);
    vec3 h = p.light * sqrt(p.view_squared) + p.view * sqrt(p.light_squared);
    float h_squared = dot(h, h);
    // |h|^2 = |L|^2 |E|^2 |H|^2: the light and the eye must not be opposite.
    bool half_ok = h_squared > ANISO_MIN_HALF_VECTOR_LENGTH_SQUARED * (p.light_squared * p.view_squared);
    float h_w = dot(h, p.normal);
    float h_u = dot(h, p.across);
    float h_v = dot(h, cross(p.normal, p.across));
    float denominator = along_squared * (h_u * h_u) * p.normal_squared + across_squared * (h_v * h_v)
        + (h_w * h_w) * p.across_squared;
    float numerator = 2.0 * abc.z * h_w * sqrt(p.normal_squared * h_squared) * p.across_squared;
    return aniso_guarded_quotient(p.directions_ok && p.frame_ok && half_ok && h_w > 0.0, numerator, denominator);
}

// Eq. 1-5, Ohira's chord of the ellipsoid with semi-axes p (along the scratches), q (across)
// and r (along the mirror direction R), multiplied through by squared lengths:
// R = 2(N.L)N - L|N|^2 (eq. 1), V = R x across (eq. 3; R x N where R is parallel to the
// scratches), U = V x R (eq. 4):
// rho = 2r (E.R) |E| |R| |V|^2 / ((r/p)^2 (E.U)^2 + (r/q)^2 (E.V)^2 |R|^2 + (E.R)^2 |V|^2).
float aniso_ohira_rho(vec3 pqr, AnisoPoint p) {
    float along_squared = (pqr.z / pqr.x) * (pqr.z / pqr.x);
    float across_squared = (pqr.z / pqr.y) * (pqr.z / pqr.y);
    vec3 mirror = p.normal * (2.0 * dot(p.normal, p.light)) - p.light * p.normal_squared;
    float mirror_squared = dot(mirror, mirror);
    vec3 across_scratches = cross(mirror, p.across);
    bool not_parallel = dot(across_scratches, across_scratches) >
        ANISO_PARALLEL_MIRROR_SINE_SQUARED * mirror_squared * p.across_squared;
    vec3 v = not_parallel ? across_scratches : cross(mirror, p.normal);
    float v_squared = dot(v, v);
    vec3 u = cross(v, mirror);
    float e_u = dot(p.view, u);
    float e_v = dot(p.view, v);
    float e_w = dot(p.view, mirror);
    float denominator = along_squared * (e_u * e_u) + across_squared * (e_v * e_v) * mirror_squared
        + (e_w * e_w) * v_squared;
    float numerator = 2.0 * pqr.z * e_w * sqrt(p.view_squared * mirror_squared) * v_squared;
    bool ok = p.directions_ok && p.frame_ok && aniso_usable(mirror_squared) && aniso_usable(v_squared) && e_w > 0.0;
    return aniso_guarded_quotient(ok, numerator, denominator);
}

// The specular factor of `model` at a shading point, without hemisphere masking (a light or eye
// below the surface still gives eq. 9 or eq. 5; see aniso_shade).
float aniso_specular(int model, vec3 params, AnisoPoint p) {
    if (model == ANISO_MODEL_TAKAGI) return aniso_takagi_phi(params, p);
    if (model == ANISO_MODEL_OHIRA) return aniso_ohira_rho(params, p);
    return 0.0;
}

float aniso_eval(int model, vec3 params, vec3 normal, vec3 tangent, vec3 light, vec3 view) {
    return aniso_specular(model, params, aniso_point(normal, tangent, light, view));
}

// Eq. 7's coefficients (aniso::Material): I = (d + k_d cos(theta)) (C_d + k S C_s), S the
// model's specular factor.
struct AnisoMaterial {
    int model;
    vec3 params;
    float ambient;        // d
    float diffuse;        // k_d
    float specular;       // k
    vec3 colour;          // C_d
    vec3 specular_colour; // C_s
};

// Eq. 7 in linear RGB. A light below the surface leaves the ambient term; an eye below it
// removes the specular term.
vec3 aniso_shade(AnisoMaterial m, vec3 normal, vec3 tangent, vec3 light, vec3 view) {
    AnisoPoint p = aniso_point(normal, tangent, light, view);
    float cos_light = dot(p.normal, p.light);
    bool lit_ok = p.directions_ok && cos_light > 0.0;
    bool above = lit_ok && dot(p.normal, p.view) > 0.0;
    float specular = above ? aniso_specular(m.model, m.params, p) : 0.0;
    // cos(theta) = N.L / (|N||L|), clamped at 0.
    cos_light = aniso_guarded_quotient(lit_ok, cos_light, sqrt(p.normal_squared * p.light_squared));
    float lit = m.ambient + m.diffuse * cos_light;
    return lit * (m.colour + (m.specular * specular) * m.specular_colour);
}
