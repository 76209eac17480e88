/* Links aniso through its installed CMake package or pkg-config file and evaluates eq. 9
 * once at the mirror configuration, where phi(H) = 2c. */
#include <aniso.h>
#include <stdio.h>

int main(void) {
    AnisoMicrofacetParams params = {1.0f, 4.0f, 40.0f};
    AnisoVec3 normal = {0.0f, 1.0f, 0.0f}, tangent = {1.0f, 0.0f, 0.0f};
    float phi = 0.0f;
    AnisoStatus status = aniso_microfacet_eval_one(&params, normal, tangent, normal, normal, &phi);
    printf("aniso %s: phi = %g (%s)\n", aniso_version_string(), phi, aniso_status_message(status));
    return status == ANISO_STATUS_OK && phi == 80.0f ? 0 : 1;
}
