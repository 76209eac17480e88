/* A plugin whose table is aniso 0.2's (it ends at bsdf_eval_pdf): libaniso's table with a
 * smaller struct_size. check.sh builds it to see cpp_host_plugin refuse it with a message, as
 * it must a library older than the model registry. LIBANISO: the real library's path. */
#include <aniso.h>
#include <dlfcn.h>
#include <stddef.h>
#include <string.h>

const AnisoPlugin *aniso_plugin(void) {
    static AnisoPlugin table;
    void *library = dlopen(LIBANISO, RTLD_NOW | RTLD_LOCAL);
    if (!library) return NULL;
    const AnisoPlugin *(*entry)(void) = (const AnisoPlugin *(*)(void))dlsym(library, "aniso_plugin");
    if (!entry) return NULL;
    memcpy(&table, entry(), sizeof table);
    table.struct_size = (uint32_t)offsetof(AnisoPlugin, model_count);
    return &table;
}
