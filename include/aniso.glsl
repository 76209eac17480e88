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
// The BSDF form (beyond the paper; docs/bsdf.md) follows eq. 7's local shading: each model's
// conductor with a Fresnel term (`aniso_bsdf_eval`, `aniso_bsdf_eval_smith_table`), in single
// scattering, as `aniso_bsdf_eval` of aniso.h with flags 0 evaluates it.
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

// ---------------------------------------------------------------------------------------------
// The BSDF form: f(L, E) = F(E.h) D(h) G2(L, E) / (4 (n.L) (n.E)), h = normalize(L + E), G2 =
// 1 / (1 + Lambda(L) + Lambda(E)) (Takagi's NDF D = phi / Z of eq. 9, and GGX); for Ohira's
// lobe f = F(E.h) psi(L) / Z_psi in the frame about the eye's mirror direction (eq. 5 with L and
// E exchanged). 0 unless the light and the eye are both above the surface.

// The Fresnel terms carry aniso.h's numbers (`ANISO_FRESNEL_*`).
const int ANISO_FRESNEL_SCHLICK = 1;
const int ANISO_FRESNEL_CONDUCTOR = 2;
const int ANISO_FRESNEL_F82_TINT = 3;

// Schlick: first = F0. Conductor: first = eta, second = k (the complex index eta + i k, per
// channel). F82-tint: first = F0, second = the tint at cos = 1/7.
struct AnisoFresnel {
    int kind;
    vec3 first;
    vec3 second;
};

vec3 aniso_schlick(vec3 f0, float cos_theta) {
    float m = 1.0 - cos_theta;
    float m2 = m * m;
    return f0 + (1.0 - f0) * (m2 * m2 * m);
}

// The unpolarized reflectance of a conductor, the mean of |r_s|^2 and |r_p|^2 in real
// arithmetic, from real = eta^2 - k^2 and cross = 4 eta^2 k^2.
float aniso_conductor_channel(float cos_theta, float real, float cross_term) {
    float cos2 = cos_theta * cos_theta;
    float sin2 = 1.0 - cos2;
    float t = real - sin2;
    float a2b2 = sqrt(t * t + cross_term);
    float a = sqrt(max(0.5 * (a2b2 + t), 0.0));
    float t1 = a2b2 + cos2;
    float t2 = 2.0 * cos_theta * a;
    if (!(t1 + t2 > 0.0)) return 1.0;
    float rs = (t1 - t2) / (t1 + t2);
    float t3 = a2b2 * cos2 + sin2 * sin2;
    float t4 = t2 * sin2;
    return clamp(0.5 * (rs + rs * (t3 - t4) / (t3 + t4)), 0.0, 1.0);
}

// F(cos), cos clamped to [0, 1].
vec3 aniso_fresnel(AnisoFresnel f, float cos_theta) {
    float c = clamp(cos_theta, 0.0, 1.0);
    if (f.kind == ANISO_FRESNEL_CONDUCTOR) {
        vec3 real = f.first * f.first - f.second * f.second;
        vec3 cross_term = 4.0 * f.first * f.first * f.second * f.second;
        return vec3(aniso_conductor_channel(c, real.x, cross_term.x), aniso_conductor_channel(c, real.y, cross_term.y),
            aniso_conductor_channel(c, real.z, cross_term.z));
    }
    if (f.kind == ANISO_FRESNEL_F82_TINT) {
        // Schlick less a cos (1 - cos)^6, a set so that F(1/7) = tint F_Schlick(1/7).
        const float cos82 = 1.0 / 7.0;
        vec3 a = aniso_schlick(f.first, cos82) * (1.0 - f.second) / (cos82 * pow(1.0 - cos82, 6.0));
        float m = 1.0 - c;
        float m3 = m * m * m;
        return clamp(aniso_schlick(f.first, c) - a * (c * m3 * m3), 0.0, 1.0);
    }
    return aniso_schlick(f.first, c);
}

// The BSDF's parameters beyond the model's (`aniso export` prints them for a Takagi or
// Ohira model; GGX needs none):
//   normalization: Takagi's Z (D = phi / Z) or Ohira's Z_psi;
//   lambda_alpha:  Takagi's grazing-matched GGX roughness, for aniso_bsdf_eval's Lambda;
//   smith_ratio, smith_swapped: the column layout of Takagi's Smith table (the texture of
//                  aniso_bsdf_eval_smith_table).
struct AnisoBsdf {
    int model;
    vec3 params;
    float normalization;
    vec2 lambda_alpha;
    float smith_ratio;
    bool smith_swapped;
    AnisoFresnel fresnel;
};

// The layout of Takagi's Smith table (aniso::smith::SmithTexture): ROWS rows in the float bits
// of mu = cot(theta_w), from FIRST_OCTAVE, OCTAVE_STEPS to an octave; COLUMNS + 1 columns over a
// quadrant of azimuth. Texel (column, row) holds T = mu Lambda; one float channel (R32F).
const int ANISO_SMITH_ROWS = 112;
const int ANISO_SMITH_COLUMNS = 64;
const int ANISO_SMITH_FIRST_OCTAVE = -9;
const int ANISO_SMITH_OCTAVE_STEPS = 8;

// The light, eye and half vector in the frame of section 3 (u along the scratches, w the
// normal), unit length; `ok` when both are above the surface and the half vector exists.
struct AnisoLocal {
    vec3 light;
    vec3 view;
    vec3 half_vector;
    bool ok;
};

AnisoLocal aniso_local(vec3 normal, vec3 tangent, vec3 light, vec3 view) {
    AnisoPoint p = aniso_point(normal, tangent, light, view);
    AnisoLocal local;
    vec3 w = p.normal * inversesqrt(p.normal_squared);
    vec3 u = p.across * inversesqrt(p.across_squared);
    u = normalize(u - w * dot(u, w));
    vec3 v = cross(w, u);
    vec3 l = p.light * inversesqrt(p.light_squared);
    vec3 e = p.view * inversesqrt(p.view_squared);
    local.light = vec3(dot(l, u), dot(l, v), dot(l, w));
    local.view = vec3(dot(e, u), dot(e, v), dot(e, w));
    vec3 h = local.light + local.view;
    float h_squared = dot(h, h);
    local.half_vector = h * inversesqrt(h_squared);
    local.ok = p.directions_ok && p.frame_ok && local.light.z > 0.0 && local.view.z > 0.0
        && h_squared > ANISO_MIN_HALF_VECTOR_LENGTH_SQUARED;
    return local;
}

// Takagi's NDF, D = phi(h) / Z (eq. 9 normalized): 2c h_z / (h_z^2 + (c/a)^2 h_x^2 +
// (c/b)^2 h_y^2) / Z, 0 where h_z <= 0.
float aniso_takagi_d(vec3 abc, float normalization, vec3 h) {
    float along = abc.z / abc.x * h.x;
    float across = abc.z / abc.y * h.y;
    float phi = 2.0 * abc.z * h.z / (h.z * h.z + along * along + across * across);
    return h.z > 0.0 ? phi / normalization : 0.0;
}

// w.z Lambda(w) from Takagi's Smith table, bilinear in (row, column) as the library
// interpolates it (texelFetch: exact weights, no filtering hardware), for a unit local w with
// w.z > 0. Finite up to the horizon.
float aniso_takagi_cos_lambda_table(sampler2D smith, float ratio, bool swapped, vec3 w) {
    float tangent2 = w.x * w.x + w.y * w.y;
    if (!(tangent2 > 0.0)) return 0.0;
    float inverse_sin = inversesqrt(tangent2);
    float mu = w.z * inverse_sin;
    uint bits = floatBitsToUint(mu);
    float log2_mu = float(int(bits >> 23) - 127) + float(bits & 0x7fffffu) * (1.0 / 8388608.0);
    float row = clamp((log2_mu - float(ANISO_SMITH_FIRST_OCTAVE)) * float(ANISO_SMITH_OCTAVE_STEPS), 0.0,
        float(ANISO_SMITH_ROWS - 1));
    float across = swapped ? w.x : w.y;
    float s2 = across * across / tangent2;
    float v = (ratio + 1.0) * s2 / (sqrt(1.0 + (ratio * ratio - 1.0) * s2) + 1.0);
    float column = clamp(sqrt(v) * float(ANISO_SMITH_COLUMNS), 0.0, float(ANISO_SMITH_COLUMNS));
    int i = min(int(row), ANISO_SMITH_ROWS - 2);
    int j = min(int(column), ANISO_SMITH_COLUMNS - 1);
    float fx = row - float(i);
    float fy = column - float(j);
    float t00 = texelFetch(smith, ivec2(j, i), 0).r;
    float t01 = texelFetch(smith, ivec2(j + 1, i), 0).r;
    float t10 = texelFetch(smith, ivec2(j, i + 1), 0).r;
    float t11 = texelFetch(smith, ivec2(j + 1, i + 1), 0).r;
    float t = mix(mix(t00, t01, fy), mix(t10, t11, fy), fx);
    // w.z Lambda = w.z T / mu = T sin(theta_w).
    return t * tangent2 * inverse_sin;
}

// GGX's w.z Lambda(w) = (sqrt(w.z^2 + alpha_x^2 w.x^2 + alpha_y^2 w.y^2) - w.z) / 2, for a unit
// local w with w.z > 0.
float aniso_ggx_cos_lambda(vec2 alpha, vec3 w) {
    vec2 stretched = alpha * w.xy;
    return 0.5 * (sqrt(w.z * w.z + dot(stretched, stretched)) - w.z);
}

// GGX's NDF, 1 / (pi alpha_u alpha_v (h_x^2 / alpha_u^2 + h_y^2 / alpha_v^2 + h_z^2)^2).
float aniso_ggx_d(vec2 alpha, vec3 h) {
    vec2 stretched = h.xy / alpha;
    float t = dot(stretched, stretched) + h.z * h.z;
    return 1.0 / (3.14159265358979 * alpha.x * alpha.y * t * t);
}

// Ohira's lobe normalized, psi(L) / Z_psi of eq. 5 in the frame about the eye's mirror
// direction W = (-e.x, -e.y, e.z): V = normalize(W x u) (W x w where W is along the scratches),
// U = V x W.
float aniso_ohira_lobe(vec3 pqr, float normalization, vec3 light, vec3 view) {
    vec3 w = vec3(-view.x, -view.y, view.z);
    vec3 across = vec3(0.0, w.z, -w.y);
    vec3 v = dot(across, across) > 1e-20 ? normalize(across) : normalize(vec3(w.y, -w.x, 0.0));
    vec3 u = cross(v, w);
    vec3 d = vec3(dot(light, u), dot(light, v), dot(light, w));
    float along = pqr.z / pqr.x * d.x;
    float across_scratches = pqr.z / pqr.y * d.y;
    float psi = 2.0 * pqr.z * d.z / (d.z * d.z + along * along + across_scratches * across_scratches);
    return d.z > 0.0 ? psi / normalization : 0.0;
}

// A microfacet conductor from D and w.z Lambda of the light and the eye: D F / (4 (L.z E.z +
// E.z L.z Lambda(L) + L.z E.z Lambda(E))).
vec3 aniso_microfacet_conductor(float d, float cos_lambda_light, float cos_lambda_view, AnisoLocal local,
    AnisoFresnel fresnel) {
    float l = local.light.z;
    float e = local.view.z;
    float masking = 4.0 * (l * e + e * cos_lambda_light + l * cos_lambda_view);
    vec3 f = aniso_fresnel(fresnel, dot(local.view, local.half_vector));
    float value = aniso_guarded_quotient(local.ok, d, masking);
    return f * value;
}

// f / F of Ohira's lobe, or the BSDF of a microfacet model given its w.z Lambda at the light
// and the eye.
vec3 aniso_bsdf_with_masking(AnisoBsdf b, AnisoLocal local, float cos_lambda_light, float cos_lambda_view) {
    if (!local.ok) return vec3(0.0);
    if (b.model == ANISO_MODEL_OHIRA) {
        float lobe = aniso_ohira_lobe(b.params, b.normalization, local.light, local.view);
        vec3 f = aniso_fresnel(b.fresnel, dot(local.view, local.half_vector));
        return f * aniso_guarded_quotient(true, lobe, 1.0);
    }
    float d = 0.0;
    if (b.model == ANISO_MODEL_TAKAGI) d = aniso_takagi_d(b.params, b.normalization, local.half_vector);
    if (b.model == ANISO_MODEL_GGX) d = aniso_ggx_d(b.params.xy, local.half_vector);
    return aniso_microfacet_conductor(d, cos_lambda_light, cos_lambda_view, local, b.fresnel);
}

// The BSDF f(L, E), RGB, per steradian, without the cosine. Takagi's Lambda is approximated
// by GGX's with the roughness whose Lambda has the same grazing limit along each axis
// (AnisoBsdf.lambda_alpha): the error is stated in docs/realtime.md.
vec3 aniso_bsdf_eval(AnisoBsdf b, vec3 normal, vec3 tangent, vec3 light, vec3 view) {
    AnisoLocal local = aniso_local(normal, tangent, light, view);
    vec2 alpha = b.model == ANISO_MODEL_GGX ? b.params.xy : b.lambda_alpha;
    return aniso_bsdf_with_masking(b, local, aniso_ggx_cos_lambda(alpha, local.light),
        aniso_ggx_cos_lambda(alpha, local.view));
}

// aniso_bsdf_eval with Takagi's Lambda from its Smith table `smith` (as the library evaluates
// it); GGX and Ohira do not read `smith`.
vec3 aniso_bsdf_eval_smith_table(AnisoBsdf b, sampler2D smith, vec3 normal, vec3 tangent, vec3 light, vec3 view) {
    AnisoLocal local = aniso_local(normal, tangent, light, view);
    if (b.model != ANISO_MODEL_TAKAGI) return aniso_bsdf_eval(b, normal, tangent, light, view);
    return aniso_bsdf_with_masking(b, local,
        aniso_takagi_cos_lambda_table(smith, b.smith_ratio, b.smith_swapped, local.light),
        aniso_takagi_cos_lambda_table(smith, b.smith_ratio, b.smith_swapped, local.view));
}
