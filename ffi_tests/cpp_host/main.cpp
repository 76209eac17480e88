// The C++ Embree host of aniso: builds the cylinder scene of scenes/default.scene in Embree 4,
// traces it, and shades every hit through libaniso's C ABI in SoA batches per tile, as a C++
// renderer would. The image must match `aniso render` (see ffi_tests/run.sh).
//
//   cpp_host        --scene FILE --model microfacet|ohira --out FILE.png [--width W --height H] [--threads N]
//   cpp_host_plugin --plugin libaniso.so ... (the same options): uses nothing but aniso_plugin()
#include <aniso.h>
#include <embree4/rtcore.h>
#include <png.h>

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

[[noreturn]] void fail(const std::string &message) {
    std::fprintf(stderr, "cpp_host: error: %s\n", message.c_str());
    std::exit(2);
}

// The entry points the host uses: from the linked library or from the plugin table.
struct Api {
    AnisoStatus (*microfacet_eval)(const AnisoMicrofacetParams *, const AnisoShadingSoa *, size_t, float *);
    AnisoStatus (*ohira_eval)(const AnisoOhiraParams *, const AnisoShadingSoa *, size_t, float *);
    AnisoStatus (*material_new_metal)(const AnisoSpecular *, AnisoVec3, AnisoMaterial **);
    void (*material_free)(AnisoMaterial *);
    AnisoStatus (*material_shade)(const AnisoMaterial *, const AnisoShadingSoa *, size_t, const AnisoSoa3Mut *);
    AnisoStatus (*tangents_spun)(const AnisoSpunField *, const AnisoSoa3 *, const AnisoSoa3 *, size_t,
                                 const AnisoSoa3Mut *);
    const char *(*status_message)(AnisoStatus);
    const char *version;
};

void check(const Api &api, AnisoStatus status, const char *what) {
    if (status != ANISO_STATUS_OK) fail(std::string(what) + ": " + api.status_message(status));
}

#ifdef ANISO_HOST_LINKED
Api linked_api() {
    return Api{aniso_microfacet_eval, aniso_ohira_eval,   aniso_material_new_metal, aniso_material_free,
               aniso_material_shade,  aniso_tangents_spun, aniso_status_message,    aniso_version_string()};
}
#else
Api plugin_api(const std::string &path) {
    void *library = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!library) fail(std::string("dlopen: ") + dlerror());
    using Entry = const AnisoPlugin *(*)();
    auto entry = reinterpret_cast<Entry>(dlsym(library, "aniso_plugin"));
    if (!entry) fail("the library has no aniso_plugin symbol");
    const AnisoPlugin *plugin = entry();
    if (!plugin || plugin->abi_version != ANISO_ABI_VERSION || plugin->struct_size < sizeof(AnisoPlugin))
        fail("the plugin's ABI version or table size does not match this host's header");
    return Api{plugin->microfacet_eval, plugin->ohira_eval,     plugin->material_new_metal, plugin->material_free,
               plugin->material_shade,  plugin->tangents_spun, plugin->status_message,     plugin->version};
}
#endif

// --- float vectors, with the operation order of glam (the Rust renderer) ---------------
struct V3 {
    float x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(V3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
V3 operator-(V3 a) { return {-a.x, -a.y, -a.z}; }
float dot(V3 a, V3 b) { return (a.x * b.x) + (a.y * b.y) + (a.z * b.z); }
V3 cross(V3 a, V3 b) { return {a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y}; }
V3 normalize(V3 v) { return v * (1.0f / std::sqrt(dot(v, v))); }

// --- the scene file ---------------------------------------------------------------------
struct SceneFile {
    std::map<std::string, std::string> entries;

    explicit SceneFile(const std::string &path) {
        std::ifstream file(path);
        if (!file) fail("cannot read " + path);
        std::string line;
        while (std::getline(file, line)) {
            line = line.substr(0, line.find('#'));
            auto eq = line.find('=');
            if (eq == std::string::npos) continue;
            auto trim = [](std::string s) {
                s.erase(0, s.find_first_not_of(" \t"));
                s.erase(s.find_last_not_of(" \t") + 1);
                return s;
            };
            entries[trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
        }
    }
    const std::string &text(const std::string &key) const {
        auto it = entries.find(key);
        if (it == entries.end()) fail("scene file: missing key " + key);
        return it->second;
    }
    std::vector<float> numbers(const std::string &key, size_t skip_words = 0) const {
        std::istringstream in(text(key));
        std::string word;
        for (size_t i = 0; i < skip_words; i++) in >> word;
        std::vector<float> out;
        float v;
        while (in >> v) out.push_back(v);
        return out;
    }
    // A key that may be missing: `fallback` then (the models' parameters, as in Rust).
    std::vector<float> numbers_or(const std::string &key, std::vector<float> fallback) const {
        return entries.count(key) ? numbers(key) : fallback;
    }
    float number(const std::string &key) const {
        auto v = numbers(key);
        if (v.size() != 1) fail("scene file: " + key + " needs one number");
        return v[0];
    }
    V3 vector(const std::string &key, size_t skip_words = 0) const {
        auto v = numbers(key, skip_words);
        if (v.size() != 3) fail("scene file: " + key + " needs three numbers");
        return {v[0], v[1], v[2]};
    }
};

enum class Face { Top, Side, Other };

struct Segment {
    float r0, y0, r1, y1;
    Face face;
    // The analytic outward normal of the revolved segment: (-dy, dr) in the (r, y) plane.
    V3 normal(V3 p) const {
        float dr = r1 - r0, dy = y1 - y0;
        float length = std::sqrt(dr * dr + dy * dy);
        float radial = -dy / length, up = dr / length;
        float r = std::sqrt(p.x * p.x + p.z * p.z);
        if (r > 0.0f) return {radial * p.x / r, up, radial * p.z / r};
        return {0.0f, up > 0.0f ? 1.0f : (up < 0.0f ? -1.0f : 0.0f), 0.0f};
    }
};

struct Embree {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    ~Embree() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
};

void embree_error(void *, RTCError code, const char *message) {
    fail("Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : ""));
}

// One geometry per profile segment, with rings along the profile (as the Rust renderer).
void build(Embree &embree, const std::vector<Segment> &segments, int steps, float rings_per_unit) {
    embree.device = rtcNewDevice(nullptr);
    if (!embree.device) fail("rtcNewDevice failed");
    rtcSetDeviceErrorFunction(embree.device, embree_error, nullptr);
    embree.scene = rtcNewScene(embree.device);
    rtcSetSceneFlags(embree.scene, RTC_SCENE_FLAG_ROBUST);
    const float tau = 6.2831855f;
    for (size_t id = 0; id < segments.size(); id++) {
        const Segment &s = segments[id];
        float length = std::sqrt((s.r1 - s.r0) * (s.r1 - s.r0) + (s.y1 - s.y0) * (s.y1 - s.y0));
        int rings = std::clamp(static_cast<int>(std::ceil(length * rings_per_unit)), 1, 256);
        RTCGeometry geometry = rtcNewGeometry(embree.device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto *vertices = static_cast<float *>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, static_cast<size_t>(rings + 1) * steps));
        auto *indices = static_cast<unsigned *>(rtcSetNewGeometryBuffer(
            geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, static_cast<size_t>(2) * rings * steps));
        for (int k = 0; k <= rings; k++) {
            float f = static_cast<float>(k) / static_cast<float>(rings);
            float r = s.r0 + f * (s.r1 - s.r0), y = s.y0 + f * (s.y1 - s.y0);
            for (int i = 0; i < steps; i++) {
                float angle = tau * static_cast<float>(i) / static_cast<float>(steps);
                float *v = vertices + 3 * (static_cast<size_t>(k) * steps + i);
                v[0] = r * std::cos(angle);
                v[1] = y;
                v[2] = r * std::sin(angle);
            }
        }
        auto index = [steps](int k, int i) { return static_cast<unsigned>(k * steps + i % steps); };
        unsigned *t = indices;
        for (int k = 0; k < rings; k++) {
            for (int i = 0; i < steps; i++) {
                unsigned a[6] = {index(k, i), index(k + 1, i), index(k + 1, i + 1),
                                 index(k, i), index(k + 1, i + 1), index(k, i + 1)};
                std::copy(a, a + 6, t);
                t += 6;
            }
        }
        rtcCommitGeometry(geometry);
        rtcAttachGeometryByID(embree.scene, geometry, static_cast<unsigned>(id));
        rtcReleaseGeometry(geometry);
    }
    rtcCommitScene(embree.scene);
}

float srgb(float linear) {
    float v = std::isnan(linear) ? 0.0f : std::min(std::max(linear, 0.0f), 1.0f);
    float encoded = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
    return encoded * 255.0f + 0.5f;
}

void write_png(const std::string &path, int width, int height, const std::vector<float> &rgb) {
    FILE *file = std::fopen(path.c_str(), "wb");
    if (!file) fail("cannot write " + path);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    if (!png || !info || setjmp(png_jmpbuf(png))) fail("libpng failed on " + path);
    png_init_io(png, file);
    png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    std::vector<unsigned char> row(3 * static_cast<size_t>(width));
    for (int y = 0; y < height; y++) {
        for (int i = 0; i < 3 * width; i++) row[i] = static_cast<unsigned char>(srgb(rgb[3 * static_cast<size_t>(y) * width + i]));
        png_write_row(png, row.data());
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
}

struct Best {
    bool found = false;
    float value = 0.0f, theta = 0.0f;
    void offer(float v, float t) {
        if ((!found || v > value) && v > 0.0f) {
            found = true;
            value = v;
            theta = t;
        }
    }
};

// Columns of a tile's hits, for the C ABI's SoA batches.
struct Columns {
    std::vector<float> c[15];  // normal, light (shadowed), view, position, light (unshadowed)
    AnisoSoa3 soa(int first) const { return {c[first].data(), c[first + 1].data(), c[first + 2].data()}; }
    void push(int first, V3 v) {
        c[first].push_back(v.x);
        c[first + 1].push_back(v.y);
        c[first + 2].push_back(v.z);
    }
};

}  // namespace

int main(int argc, char **argv) {
    std::string scene_path = "scenes/default.scene", model = "microfacet", out, plugin;
    int width = 0, height = 0;
    unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    for (int i = 1; i < argc; i++) {
        std::string arg = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) fail("missing value after " + arg);
            return argv[++i];
        };
        if (arg == "--scene") scene_path = value();
        else if (arg == "--model") model = value();
        else if (arg == "--out") out = value();
        else if (arg == "--plugin") plugin = value();
        else if (arg == "--width") width = std::atoi(value().c_str());
        else if (arg == "--height") height = std::atoi(value().c_str());
        else if (arg == "--threads") threads = static_cast<unsigned>(std::max(1, std::atoi(value().c_str())));
        else fail("unknown option " + arg);
    }
    if (out.empty()) fail("--out FILE.png is required");
    if (model != "microfacet" && model != "ohira") fail("--model must be microfacet or ohira");
#ifdef ANISO_HOST_LINKED
    if (!plugin.empty()) fail("this build links libaniso; use cpp_host_plugin for --plugin");
    const Api api = linked_api();
#else
    if (plugin.empty()) fail("--plugin path/to/libaniso.so is required");
    const Api api = plugin_api(plugin);
#endif

    const SceneFile file(scene_path);
    if (file.text("scene") != "cylinder") fail("the host renders the cylinder scene only");
    std::vector<float> profile = file.numbers("profile");
    std::istringstream face_words(file.text("faces"));
    std::vector<Segment> segments;
    for (size_t k = 0; k + 3 < profile.size(); k += 2) {
        std::string word;
        face_words >> word;
        Face face = word == "top" ? Face::Top : word == "side" ? Face::Side : Face::Other;
        segments.push_back({profile[k], profile[k + 1], profile[k + 2], profile[k + 3], face});
    }
    if (width <= 0) width = static_cast<int>(file.number("width"));
    if (height <= 0) height = static_cast<int>(file.number("height"));
    const V3 centre = file.vector("centre");
    const std::vector<float> brush = file.numbers("brush", 1);
    if (file.text("brush").rfind("spun", 0) != 0 || brush.size() != 6) fail("brush must be spun cx cy cz ax ay az");
    if (file.text("finish").rfind("metal", 0) != 0) fail("finish must be metal");
    const V3 metal = file.vector("finish", 1);
    const float radius = file.number("radius"), distance = file.number("distance") * radius;
    const float fit = file.number("fit"), shadow_offset = file.number("shadow_offset");
    const float background = file.number("background"), exposure = file.number("exposure");
    const V3 light_towards = normalize(file.vector("light"));
    // The models' keys are optional; missing, they keep the paper's parameters (figure 26 and
    // Ohira's lobe matched to it), as the Rust parser does.
    const std::vector<float> m = file.numbers_or("microfacet", {1, 4, 40}), o = file.numbers_or("ohira", {1, 4, 20});
    if (m.size() != 3 || o.size() != 3) fail("scene file: microfacet and ohira need three numbers each");

    Embree embree;
    build(embree, segments, static_cast<int>(file.number("segments")), file.number("rings"));

    // The camera, as the Rust renderer's.
    const V3 eye_direction = normalize(file.vector("eye"));
    const V3 origin = centre + eye_direction * distance;
    const V3 forward = -eye_direction;
    const V3 world_up = std::fabs(forward.y) > 0.999f ? V3{0, 0, 1} : V3{0, 1, 0};
    const V3 right = normalize(cross(forward, world_up));
    const V3 up = cross(right, forward);
    const float tan_half = fit * radius / std::sqrt(std::max(distance * distance - radius * radius, 1e-6f));

    const AnisoMicrofacetParams microfacet = {m.at(0), m.at(1), m.at(2)};
    const AnisoOhiraParams ohira = {o.at(0), o.at(1), o.at(2)};
    AnisoSpecular specular{};
    specular.model = model == "microfacet" ? ANISO_MODEL_MICROFACET : ANISO_MODEL_OHIRA;
    specular.microfacet = microfacet;
    specular.ohira = ohira;
    AnisoMaterial *material = nullptr;
    check(api, api.material_new_metal(&specular, AnisoVec3{metal.x, metal.y, metal.z}, &material), "material");
    const AnisoSpunField field = {{brush[0], brush[1], brush[2]}, {brush[3], brush[4], brush[5]}};

    const int tile = 16;
    const int tiles_x = (width + tile - 1) / tile, tiles_y = (height + tile - 1) / tile;
    std::vector<float> image(3 * static_cast<size_t>(width) * height, background);
    std::vector<Best> top(tiles_x * tiles_y), side(tiles_x * tiles_y);
    std::vector<unsigned long long> rays(tiles_x * tiles_y, 0);
    std::atomic<int> next{0};

    auto work = [&]() {
        for (int index = next++; index < tiles_x * tiles_y; index = next++) {
            const int x0 = (index % tiles_x) * tile, y0 = (index / tiles_x) * tile;
            Columns columns;
            std::vector<int> pixels;
            std::vector<Face> faces;
            std::vector<float> thetas;
            for (int y = y0; y < std::min(y0 + tile, height); y++) {
                for (int x = x0; x < std::min(x0 + tile, width); x++) {
                    float aspect = static_cast<float>(width) / static_cast<float>(height);
                    float sx = (2.0f * (static_cast<float>(x) + 0.5f) / static_cast<float>(width) - 1.0f) * aspect * tan_half;
                    float sy = (1.0f - 2.0f * (static_cast<float>(y) + 0.5f) / static_cast<float>(height)) * tan_half;
                    V3 direction = normalize(forward + right * sx + up * sy);
                    RTCRayHit query{};
                    query.ray = {origin.x, origin.y, origin.z, 0.0f, direction.x, direction.y, direction.z, 0.0f,
                                 INFINITY, 0xffffffffu, 0, 0};
                    query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                    query.hit.primID = RTC_INVALID_GEOMETRY_ID;
                    rtcIntersect1(embree.scene, &query);
                    rays[index]++;
                    if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
                    const Segment &segment = segments[query.hit.geomID];
                    V3 p = origin + direction * query.ray.tfar;
                    V3 normal = segment.normal(p);
                    V3 light = light_towards;
                    if (dot(normal, light) > 0.0f) {
                        rays[index]++;
                        V3 start = p + normal * shadow_offset;
                        RTCRay shadow = {start.x, start.y, start.z, 0.0f, light.x, light.y, light.z, 0.0f,
                                         INFINITY, 0xffffffffu, 0, 0};
                        rtcOccluded1(embree.scene, &shadow);
                        if (shadow.tfar == -INFINITY) light = {0, 0, 0};  // degenerate: ambient only
                    }
                    columns.push(0, normal);
                    columns.push(3, light);
                    columns.push(6, -direction);
                    columns.push(9, p);
                    columns.push(12, light_towards);
                    pixels.push_back((y - y0) * tile + (x - x0));
                    faces.push_back(segment.face);
                    thetas.push_back(std::atan2(p.z, p.x));
                }
            }
            const size_t n = pixels.size();
            if (n == 0) continue;
            std::vector<float> tangent[3], rgb[3], factor(n);
            for (auto &v : tangent) v.resize(n);
            for (auto &v : rgb) v.resize(n);
            const AnisoSoa3 normals = columns.soa(0), positions = columns.soa(9);
            const AnisoSoa3Mut tangents = {tangent[0].data(), tangent[1].data(), tangent[2].data()};
            check(api, api.tangents_spun(&field, &positions, &normals, n, &tangents), "tangents");
            const AnisoSoa3 tangent_soa = {tangent[0].data(), tangent[1].data(), tangent[2].data()};
            const AnisoShadingSoa shading = {normals, tangent_soa, columns.soa(3), columns.soa(6)};
            const AnisoSoa3Mut colour = {rgb[0].data(), rgb[1].data(), rgb[2].data()};
            check(api, api.material_shade(material, &shading, n, &colour), "shade");
            // The specular factor alone, unshadowed, for the highlight centres.
            const AnisoShadingSoa unshadowed = {normals, tangent_soa, columns.soa(12), columns.soa(6)};
            if (model == "microfacet") check(api, api.microfacet_eval(&microfacet, &unshadowed, n, factor.data()), "eval");
            else check(api, api.ohira_eval(&ohira, &unshadowed, n, factor.data()), "eval");
            for (size_t i = 0; i < n; i++) {
                int px = x0 + pixels[i] % tile, py = y0 + pixels[i] / tile;
                for (int k = 0; k < 3; k++) image[3 * (static_cast<size_t>(py) * width + px) + k] = exposure * rgb[k][i];
                V3 normal = {columns.c[0][i], columns.c[1][i], columns.c[2][i]};
                V3 view = {columns.c[6][i], columns.c[7][i], columns.c[8][i]};
                if (dot(normal, light_towards) <= 0.0f || dot(normal, view) <= 0.0f) continue;
                if (faces[i] == Face::Top) top[index].offer(factor[i], thetas[i]);
                if (faces[i] == Face::Side) side[index].offer(factor[i], thetas[i]);
            }
        }
    };
    auto start = std::chrono::steady_clock::now();
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; t++) pool.emplace_back(work);
    for (auto &t : pool) t.join();
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    unsigned long long total = 0;
    Best best_top, best_side;
    for (size_t i = 0; i < rays.size(); i++) {
        total += rays[i];
        if (top[i].found) best_top.offer(top[i].value, top[i].theta);
        if (side[i].found) best_side.offer(side[i].value, side[i].theta);
    }
    api.material_free(material);
    std::printf("rendered %dx%d in %.1f ms (%.2f Mrays/s)\n", width, height, seconds * 1e3, total / seconds / 1e6);
    write_png(out, width, height, image);
    std::printf("wrote %s (aniso %s, %s)\n", out.c_str(), api.version, plugin.empty() ? "linked" : "plugin");
    // The top is symmetric under theta + pi (eq. 18): fold it into the half-turn nearest the
    // side's centre, as `aniso render` prints it.
    if (best_top.found && best_side.found) {
        float d = std::remainder(best_top.theta - best_side.theta, 6.2831855f);
        if (std::fabs(d) > 1.5707964f) best_top.theta += 3.1415927f;
    }
    auto degrees = [](const Best &b) {
        if (!b.found) return std::string("none");
        float t = std::fmod(b.theta, 6.2831855f);
        if (t < 0) t += 6.2831855f;
        char text[32];
        std::snprintf(text, sizeof text, "%.1f", t * 57.29578f);
        return std::string(text);
    };
    std::printf("highlight %s: top=%s side=%s\n", model.c_str(), degrees(best_top).c_str(),
                degrees(best_side).c_str());
    return 0;
}
