#version 450
#extension GL_GOOGLE_include_directive : require
// aniso.glsl in desktop GLSL 4.50 (OpenGL or Vulkan): eq. 7's local shading and the BSDF form,
// with Takagi's Lambda approximated or read from its Smith table. The tests compile it to
// SPIR-V with glslang.
#include "aniso.glsl"

layout(std140, binding = 0) uniform Shading {
    vec4 u_params;           // xyz: the model's parameters in the registry's order
    vec4 u_bsdf;             // x: normalization, yz: lambda_alpha, w: smith_ratio
    vec4 u_fresnel_first;    // rgb: F0 or eta
    vec4 u_fresnel_second;   // rgb: tint or k
    ivec4 u_kinds;           // x: ANISO_MODEL_*, y: ANISO_FRESNEL_*, z: smith_swapped, w: 1 for the BSDF
};
layout(binding = 1) uniform sampler2D u_smith; // Takagi's Smith table (aniso export --smith-table)

layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec3 v_tangent; // the brush direction
layout(location = 2) in vec3 v_light;   // towards the light
layout(location = 3) in vec3 v_view;    // towards the eye
layout(location = 0) out vec4 o_colour;

void main() {
    if (u_kinds.w == 0) {
        // The metal preset: k = 0.9 / peak (the peak of eq. 9 is 2c).
        AnisoMaterial metal = AnisoMaterial(u_kinds.x, u_params.xyz, 0.0, 0.0, 0.9 / (2.0 * u_params.z),
                                            vec3(0.0), vec3(0.9));
        o_colour = vec4(aniso_shade(metal, v_normal, v_tangent, v_light, v_view), 1.0);
        return;
    }
    AnisoBsdf b = AnisoBsdf(u_kinds.x, u_params.xyz, u_bsdf.x, u_bsdf.yz, u_bsdf.w, u_kinds.z != 0,
                            AnisoFresnel(u_kinds.y, u_fresnel_first.rgb, u_fresnel_second.rgb));
    float cos_light = max(dot(normalize(v_normal), normalize(v_light)), 0.0);
    vec3 approximate = aniso_bsdf_eval(b, v_normal, v_tangent, v_light, v_view);
    vec3 tabulated = aniso_bsdf_eval_smith_table(b, u_smith, v_normal, v_tangent, v_light, v_view);
    o_colour = vec4((u_kinds.w == 1 ? approximate : tabulated) * cos_light, 1.0);
}
