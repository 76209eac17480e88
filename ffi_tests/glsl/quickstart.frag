#version 300 es
precision highp float;
precision highp int;
#include "aniso.glsl"

uniform vec3 u_params; // (a, b, c) of Takagi's eq. 9
in vec3 v_normal;
in vec3 v_tangent;     // the brush direction
in vec3 v_light;       // towards the light
in vec3 v_view;        // towards the eye
out vec4 colour;

void main() {
    // The plastic preset: d = 0.05, k_d = 0.9, k = 0.9 / peak (the peak of eq. 9 is 2c).
    AnisoMaterial plastic = AnisoMaterial(ANISO_MODEL_TAKAGI, u_params, 0.05, 0.9, 0.9 / (2.0 * u_params.z),
                                          vec3(0.8, 0.3, 0.1), vec3(1.0));
    colour = vec4(aniso_shade(plastic, v_normal, v_tangent, v_light, v_view), 1.0);
}
