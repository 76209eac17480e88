// The C++ Embree host of aniso: builds the cylinder scene of scenes/default.scene in Embree 4,
// traces it, and shades every hit through libaniso's C ABI in SoA batches per tile, as a C++
// renderer would. The image must match `aniso render` (see ffi_tests/run.sh).
//
// With --integrator path it is the reference integration of the BSDFs in a path tracer:
// aniso_bsdf_sample / _eval / _pdf in SoA batches per bounce, the environment (studio or file) sampled
// directly and combined with BSDF sampling by MIS, a diffuse ground, Russian roulette, as
// `aniso render --integrator path` does (compared tile by tile, statistically: check.sh).
//
//   cpp_host        --scene FILE --model microfacet|ohira --out FILE.png [--width W --height H] [--threads N]
//                   [--integrator direct|path] [--spp N] [--max-depth N] [--env studio|FILE.hdr|FILE.exr]
//                   [--tile-stats FILE]
//   cpp_host_plugin --plugin libaniso.so ... (the same options): uses nothing but aniso_plugin()
#include <aniso.h>
#include <embree4/rtcore.h>
#include <png.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <stb/stb_image.h>

#include <dlfcn.h>

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <array>
#include <atomic>
#include <cstdint>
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
    AnisoStatus (*bsdf_new_metal)(const AnisoSpecular *, AnisoMetal, AnisoBsdf **);
    void (*bsdf_free)(AnisoBsdf *);
    AnisoStatus (*bsdf_eval_pdf)(const AnisoBsdf *, const AnisoShadingSoa *, size_t, const AnisoSoa3Mut *, float *);
    AnisoStatus (*bsdf_sample)(const AnisoBsdf *, const AnisoSampleSoa *, size_t, const AnisoSampleOut *);
};

void check(const Api &api, AnisoStatus status, const char *what) {
    if (status != ANISO_STATUS_OK) fail(std::string(what) + ": " + api.status_message(status));
}

#ifdef ANISO_HOST_LINKED
Api linked_api() {
    return Api{aniso_microfacet_eval, aniso_ohira_eval,    aniso_material_new_metal, aniso_material_free,
               aniso_material_shade,  aniso_tangents_spun, aniso_status_message,     aniso_version_string(),
               aniso_bsdf_new_metal,  aniso_bsdf_free,     aniso_bsdf_eval_pdf,      aniso_bsdf_sample};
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
               plugin->material_shade,  plugin->tangents_spun, plugin->status_message,     plugin->version,
               plugin->bsdf_new_metal,  plugin->bsdf_free,     plugin->bsdf_eval_pdf,      plugin->bsdf_sample};
}
#endif

// --- float vectors, with the operation order of glam (the Rust renderer) ---------------
struct V3 {
    float x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(V3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
V3 operator*(V3 a, V3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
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
// With `ground_half > 0`, a square ground of that half-size at height `ground_y` is added last.
void build(Embree &embree, const std::vector<Segment> &segments, int steps, float rings_per_unit,
           float ground_y = 0.0f, float ground_half = 0.0f, V3 centre = {0, 0, 0}) {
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
    if (ground_half > 0.0f) {
        RTCGeometry geometry = rtcNewGeometry(embree.device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto *v = static_cast<float *>(
            rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, 4));
        auto *t = static_cast<unsigned *>(
            rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, 2));
        const float h = ground_half, cx = centre.x, cz = centre.z;
        const float corners[12] = {cx - h, ground_y, cz - h, cx + h, ground_y, cz - h,
                                   cx + h, ground_y, cz + h, cx - h, ground_y, cz + h};
        const unsigned triangles[6] = {0, 2, 1, 0, 3, 2};
        std::copy(corners, corners + 12, v);
        std::copy(triangles, triangles + 6, t);
        rtcCommitGeometry(geometry);
        rtcAttachGeometryByID(embree.scene, geometry, static_cast<unsigned>(segments.size()));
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
    bool beats(float v) const { return (!found || v > value) && v > 0.0f; }
    void offer(float v, float t) {
        if (beats(v)) {
            found = true;
            value = v;
            theta = t;
        }
    }
};

// Lane `lane` of a packet: the unbounded ray from `o` along `d`; and a lane as a single ray.
void set_lane(RTCRay16 &ray, int lane, V3 o, V3 d) {
    ray.org_x[lane] = o.x, ray.org_y[lane] = o.y, ray.org_z[lane] = o.z;
    ray.dir_x[lane] = d.x, ray.dir_y[lane] = d.y, ray.dir_z[lane] = d.z;
    ray.tnear[lane] = 0.0f, ray.tfar[lane] = INFINITY, ray.mask[lane] = 0xffffffffu;
}
RTCRay lane_ray(const RTCRay16 &ray, int lane) {
    return {ray.org_x[lane], ray.org_y[lane], ray.org_z[lane], ray.tnear[lane], ray.dir_x[lane], ray.dir_y[lane],
            ray.dir_z[lane], 0.0f, ray.tfar[lane], ray.mask[lane], 0, 0};
}

// The nearest hits of a packet's valid rays: one rtcIntersect16 where Embree traces 16-ray
// packets natively (`native`), else one rtcIntersect1 per valid ray.
void intersect16(RTCScene scene, bool native, const int *valid, RTCRayHit16 &query) {
    if (native) {
        rtcIntersect16(valid, scene, &query);
        return;
    }
    for (int lane = 0; lane < 16; lane++) {
        if (!valid[lane]) continue;
        RTCRayHit one{};
        one.ray = lane_ray(query.ray, lane);
        one.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        one.hit.primID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &one);
        query.ray.tfar[lane] = one.ray.tfar;
        query.hit.geomID[lane] = one.hit.geomID;
    }
}

// Occlusion of a packet's valid rays (tfar = -inf where blocked), as `intersect16`.
void occluded16(RTCScene scene, bool native, const int *valid, RTCRay16 &ray) {
    if (native) {
        rtcOccluded16(valid, scene, &ray);
        return;
    }
    for (int lane = 0; lane < 16; lane++) {
        if (!valid[lane]) continue;
        RTCRay one = lane_ray(ray, lane);
        rtcOccluded1(scene, &one);
        ray.tfar[lane] = one.tfar;
    }
}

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

// --- path tracing: the reference integration of the BSDFs ---------------------------------

constexpr float kPi = 3.14159265f;

// Counter-based random numbers, exactly `aniso render`'s: SplitMix64 (Vigna's reference
// generator), whose d-th output hashes key + d * golden, keyed by the first output of a
// SplitMix64 seeded with base ^ (pixel << 32 | sample), base the first output of one seeded
// with the seed. An image does not depend on the thread count.
struct Random {
    static constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ull;
    static constexpr std::uint64_t kSeed = 0x00616e69736full;  // `PathSettings::default().seed`
    std::uint64_t state;
    static std::uint64_t next(std::uint64_t &x) {
        std::uint64_t z = (x += kGolden);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    Random(std::uint64_t pixel, std::uint32_t sample) {
        std::uint64_t seed = kSeed;
        state = next(seed) ^ (pixel << 32 | sample);
        state = next(state);  // the key: from here on, output d hashes key + d * golden
    }
    float uniform() { return static_cast<float>(next(state) >> 40) * (1.0f / 16777216.0f); }
};

// A piecewise-constant density over [0, 1) proportional to the weights, and its inversion
// (the normalized CDF in double; weights all zero are sampled uniformly, with integral 0).
struct Distribution1D {
    std::vector<float> density;
    std::vector<double> cdf;
    double integral = 0.0;
    explicit Distribution1D(const std::vector<float> &weights) : density(weights.size(), 1.0f), cdf(weights.size() + 1, 0.0) {
        const double n = static_cast<double>(weights.size());
        for (size_t i = 0; i < weights.size(); i++) cdf[i + 1] = cdf[i] + std::max(weights[i], 0.0f) / n;
        integral = cdf.back();
        for (size_t i = 0; i <= weights.size(); i++) cdf[i] = integral > 0.0 ? cdf[i] / integral : static_cast<double>(i) / n;
        if (integral > 0.0)
            for (size_t i = 0; i < weights.size(); i++) density[i] = static_cast<float>(std::max(weights[i], 0.0f) / integral);
    }
    size_t bin_of(float x) const {
        return std::min(static_cast<size_t>(x * static_cast<float>(density.size())), density.size() - 1);
    }
    // x in [0, 1), its density and its bin.
    float sample(float u, float &pdf, size_t &bin) const {
        const double target = static_cast<double>(std::clamp(u, 0.0f, 1.0f));
        bin = static_cast<size_t>(std::upper_bound(cdf.begin(), cdf.end(), target) - cdf.begin());
        bin = std::min(std::max(bin, size_t{1}), density.size()) - 1;
        // (bin + (target - cdf[bin]) / mass) / n, with one division.
        const double start = cdf[bin], mass = cdf[bin + 1] - cdf[bin], b = static_cast<double>(bin);
        const double n = static_cast<double>(density.size());
        const double x = mass > 0.0 ? (b * mass + std::clamp(target - start, 0.0, mass)) / (mass * n) : (b + 0.5) / n;
        pdf = density[bin];
        return static_cast<float>(std::min(x, 1.0 - DBL_EPSILON));
    }
};

// The environment of `aniso render --integrator path` (crates/aniso-render/src/environment.rs):
// a lat-long map, top row the zenith, theta = acos(d.y), phi = atan2(d.z, d.x), importance-
// sampled per texel by luminance times sin(theta). The built-in studio, or a Radiance .hdr
// (stb_image) or OpenEXR (the OpenEXR library) file.
struct Environment {
    int width = 0, height = 0;
    std::vector<V3> rgb;
    std::vector<Distribution1D> rows;
    Distribution1D marginal{std::vector<float>(1, 1.0f)};

    Environment(int w, int h, std::vector<V3> texels) : width(w), height(h), rgb(std::move(texels)) {
        std::vector<float> row_integrals;
        for (int y = 0; y < height; y++) {
            const float sin_theta = std::sin(kPi * (static_cast<float>(y) + 0.5f) / static_cast<float>(height));
            std::vector<float> weights(static_cast<size_t>(width));
            for (int x = 0; x < width; x++) {
                const V3 c = rgb[static_cast<size_t>(y) * width + x];
                weights[x] = std::max(0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z, 0.0f) * sin_theta;
            }
            rows.emplace_back(std::move(weights));
            row_integrals.push_back(static_cast<float>(rows.back().integral));
        }
        marginal = Distribution1D(row_integrals);
    }

    // A dim dome, brighter towards the zenith, and three rectangular softboxes.
    static Environment studio() {
        const int width = 256, height = 128;
        std::vector<V3> rgb;
        for (int y = 0; y < height; y++) {
            for (int x = 0; x < width; x++) {
                const float theta = 180.0f * (static_cast<float>(y) + 0.5f) / height;
                const float phi = 360.0f * (static_cast<float>(x) + 0.5f) / width;
                const float elevation = 90.0f - theta;
                V3 dome = elevation > 0.0f ? V3{0.06f, 0.065f, 0.075f} * (0.35f + 0.65f * (elevation / 90.0f))
                                           : V3{0.01f, 0.01f, 0.01f};
                auto inside = [&](float t0, float t1, float p0, float p1) {
                    return theta >= t0 && theta < t1 && phi >= p0 && phi < p1;
                };
                V3 light = inside(30, 55, 20, 55)    ? V3{14, 14, 14}
                           : inside(45, 80, 190, 250) ? V3{3.0f, 3.1f, 3.4f}
                           : inside(4, 16, 80, 280)   ? V3{5, 5, 5}
                                                      : V3{0, 0, 0};
                rgb.push_back(dome + light);
            }
        }
        return Environment(width, height, std::move(rgb));
    }

    // `studio` or a .hdr / .exr file; every texel must be finite and >= 0.
    static Environment load(const std::string &name) {
        if (name == "studio") return studio();
        auto ends_with = [&](const char *suffix) {
            const std::string s(suffix);
            if (name.size() < s.size()) return false;
            std::string tail = name.substr(name.size() - s.size());
            std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return std::tolower(c); });
            return tail == s;
        };
        int w = 0, h = 0;
        std::vector<float> values;  // RGB per texel
        if (ends_with(".hdr")) {
            int channels = 0;
            float *data = stbi_loadf(name.c_str(), &w, &h, &channels, 3);
            if (!data) fail("cannot read environment " + name + ": " + stbi_failure_reason());
            values.assign(data, data + static_cast<size_t>(w) * h * 3);
            stbi_image_free(data);
        } else if (ends_with(".exr")) {
            // Any EXR (scan lines or tiles, half or float): R, G, B of the data window as float;
            // a missing channel reads as 0.
            try {
                Imf::InputFile file(name.c_str());
                const Imath::Box2i window = file.header().dataWindow();
                w = window.max.x - window.min.x + 1;
                h = window.max.y - window.min.y + 1;
                values.assign(static_cast<size_t>(w) * h * 3, 0.0f);
                Imf::FrameBuffer frame;
                const size_t pixel = 3 * sizeof(float), row = pixel * static_cast<size_t>(w);
                const char *channels[] = {"R", "G", "B"};
                for (size_t k = 0; k < 3; k++)
                    frame.insert(channels[k], Imf::Slice::Make(Imf::FLOAT, values.data() + k, window, pixel, row));
                file.setFrameBuffer(frame);
                file.readPixels(window.min.y, window.max.y);
            } catch (const std::exception &e) {
                fail("cannot read environment " + name + ": " + e.what());
            }
        } else {
            fail("--env must be studio or a .hdr or .exr file, got " + name);
        }
        if (w < 1 || h < 1) fail("environment " + name + " has no texels");
        std::vector<V3> rgb;
        for (size_t i = 0; i < values.size(); i += 3) {
            for (size_t k = 0; k < 3; k++) {
                if (!(std::isfinite(values[i + k]) && values[i + k] >= 0.0f))
                    fail("environment " + name + ": texel " + std::to_string(i + k) + " is " +
                         std::to_string(values[i + k]) + ", not a finite value >= 0");
            }
            rgb.push_back({values[i], values[i + 1], values[i + 2]});
        }
        return Environment(w, h, std::move(rgb));
    }
    // The radiance from direction d and the solid-angle density with which `sample` draws it.
    V3 lookup(V3 d, float &pdf) const {
        d = normalize(d);
        const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
        float phi = std::atan2(d.z, d.x);
        if (phi < 0.0f) phi += 2.0f * kPi;
        const float u = phi / (2.0f * kPi), v = theta / kPi;
        const size_t row = marginal.bin_of(v), column = rows[row].bin_of(u);
        const float s = std::sqrt(d.x * d.x + d.z * d.z);
        pdf = s > 0.0f ? marginal.density[row] * rows[row].density[column] / (2.0f * kPi * kPi * s) : 0.0f;
        return rgb[row * static_cast<size_t>(width) + column];
    }
    // A direction, its radiance and its solid-angle density; false at the poles.
    bool sample(float u1, float u2, V3 &direction, V3 &value, float &pdf) const {
        float pdf_v, pdf_u;
        size_t row, column;
        const float v = marginal.sample(u1, pdf_v, row);
        const float u = rows[row].sample(u2, pdf_u, column);
        const float theta = v * kPi, phi = u * 2.0f * kPi, s = std::sin(theta);
        if (!(s > 0.0f && pdf_v * pdf_u > 0.0f)) return false;
        direction = {s * std::cos(phi), std::cos(theta), s * std::sin(phi)};
        value = rgb[row * static_cast<size_t>(width) + column];
        pdf = pdf_v * pdf_u / (2.0f * kPi * kPi * s);
        return true;
    }
};

float power_heuristic(float a, float b) {
    const float a2 = a * a, b2 = b * b;
    if (a2 + b2 > 0.0f && std::isfinite(a2 + b2)) return a2 / (a2 + b2);
    return a > b ? 1.0f : 0.0f;
}

V3 cosine_hemisphere_up(float u1, float u2) {
    const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
    return normalize(V3{r * std::cos(phi), std::sqrt(std::max(1.0f - u1, 0.0f)), r * std::sin(phi)});
}

// ACES filmic (Narkowicz's fit), as `aniso render --integrator path` writes its PNG.
float aces(float x) {
    x = std::max(x, 0.0f);
    if (!std::isfinite(x)) return std::isnan(x) ? 0.0f : 1.0f;
    return std::clamp(x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
}

struct PathOptions {
    int spp = 64, max_depth = 5, roulette_depth = 3;
    float ground_albedo = 0.18f;
    unsigned ground_id = 0;
};

// SoA columns for the C ABI's batches.
struct Soa {
    std::vector<float> x, y, z;
    void push(V3 v) {
        x.push_back(v.x);
        y.push_back(v.y);
        z.push_back(v.z);
    }
    void resize(size_t n) {
        x.assign(n, 0.0f);
        y.assign(n, 0.0f);
        z.assign(n, 0.0f);
    }
    V3 at(size_t i) const { return {x[i], y[i], z[i]}; }
    AnisoSoa3 in() const { return {x.data(), y.data(), z.data()}; }
    AnisoSoa3Mut out() { return {x.data(), y.data(), z.data()}; }
    size_t size() const { return x.size(); }
};

struct Path {
    V3 origin, direction, throughput{1, 1, 1}, radiance{0, 0, 0};
    float pdf = 0.0f;  // the BSDF density of `direction`; 0 for a camera ray
    bool alive = true;
    Random random;
};

// One sample of every path of a tile, bounce by bounce: the object's hits go through the C
// ABI's BSDF batches, the ground's through Lambert's law.
void trace_paths(const Api &api, const AnisoBsdf *bsdf, const Embree &embree, const std::vector<Segment> &segments,
                 const AnisoSpunField &field, const Environment &environment, const PathOptions &options, float shadow_offset,
                 std::vector<Path> &paths, unsigned long long &rays) {
    for (int depth = 0; depth <= options.max_depth; depth++) {
        struct Hit {
            size_t path;
            V3 p, normal;
            bool ground;
        };
        std::vector<Hit> hits;
        for (size_t i = 0; i < paths.size(); i++) {
            Path &path = paths[i];
            if (!path.alive) continue;
            RTCRayHit query{};
            query.ray = {path.origin.x, path.origin.y, path.origin.z, 0.0f, path.direction.x, path.direction.y,
                         path.direction.z, 0.0f, INFINITY, 0xffffffffu, 0, 0};
            query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            query.hit.primID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(embree.scene, &query);
            rays++;
            if (query.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
                // Escaped: the environment, weighted against its own sampling.
                float light_pdf;
                const V3 radiance = environment.lookup(path.direction, light_pdf);
                const float weight = depth == 0 ? 1.0f : power_heuristic(path.pdf, light_pdf);
                path.radiance = path.radiance + path.throughput * radiance * weight;
                path.alive = false;
                continue;
            }
            const V3 p = path.origin + path.direction * query.ray.tfar;
            const bool ground = query.hit.geomID == options.ground_id;
            hits.push_back({i, p, ground ? V3{0, 1, 0} : segments[query.hit.geomID].normal(p), ground});
        }
        if (depth == options.max_depth || hits.empty()) return;
        // The brush tangents of the object's hits.
        Soa normals, positions, tangents;
        std::vector<size_t> object;
        for (size_t k = 0; k < hits.size(); k++) {
            if (hits[k].ground) continue;
            object.push_back(k);
            normals.push(hits[k].normal);
            positions.push(hits[k].p);
        }
        tangents.resize(object.size());
        if (!object.empty()) {
            const AnisoSoa3 n_in = normals.in(), p_in = positions.in();
            const AnisoSoa3Mut t_out = tangents.out();
            check(api, api.tangents_spun(&field, &p_in, &n_in, object.size(), &t_out), "tangents");
        }
        std::vector<int> object_index(hits.size(), -1);
        for (size_t j = 0; j < object.size(); j++) object_index[object[j]] = static_cast<int>(j);
        // Environment samples with shadow rays; the object's go through aniso_bsdf_eval_pdf.
        Soa s_normal, s_tangent, s_light, s_view;
        std::vector<std::pair<size_t, V3>> pending;  // path, Le / pdf_light
        std::vector<float> light_pdfs;
        for (size_t k = 0; k < hits.size(); k++) {
            Path &path = paths[hits[k].path];
            const float u1 = path.random.uniform(), u2 = path.random.uniform();
            V3 direction, value;
            float pdf;
            if (!environment.sample(u1, u2, direction, value, pdf) || dot(direction, hits[k].normal) <= 0.0f) continue;
            const V3 start = hits[k].p + hits[k].normal * shadow_offset;
            RTCRay shadow = {start.x, start.y, start.z, 0.0f, direction.x, direction.y, direction.z, 0.0f,
                             INFINITY, 0xffffffffu, 0, 0};
            rtcOccluded1(embree.scene, &shadow);
            rays++;
            if (shadow.tfar == -INFINITY) continue;
            if (hits[k].ground) {
                const float cos = direction.y, f = options.ground_albedo / kPi;
                const float weight = power_heuristic(pdf, cos / kPi);
                path.radiance = path.radiance + path.throughput * value * (f * cos * weight / pdf);
            } else {
                s_normal.push(hits[k].normal);
                s_tangent.push(tangents.at(static_cast<size_t>(object_index[k])));
                s_light.push(direction);
                s_view.push(-path.direction);
                pending.emplace_back(hits[k].path, value * (1.0f / pdf));
                light_pdfs.push_back(pdf);
            }
        }
        if (!pending.empty()) {
            const size_t n = pending.size();
            Soa f;
            f.resize(n);
            std::vector<float> bsdf_pdf(n);
            const AnisoShadingSoa shading = {s_normal.in(), s_tangent.in(), s_light.in(), s_view.in()};
            const AnisoSoa3Mut f_out = f.out();
            // aniso_bsdf_eval and aniso_bsdf_pdf in one call (one evaluation).
            check(api, api.bsdf_eval_pdf(bsdf, &shading, n, &f_out, bsdf_pdf.data()), "bsdf eval_pdf");
            for (size_t j = 0; j < n; j++) {
                Path &path = paths[pending[j].first];
                const float cos = std::max(dot(s_light.at(j), s_normal.at(j)), 0.0f);
                const float weight = power_heuristic(light_pdfs[j], bsdf_pdf[j]);
                path.radiance = path.radiance + path.throughput * f.at(j) * pending[j].second * (cos * weight);
            }
        }
        // Continue: aniso_bsdf_sample for the object, cosine samples for the ground.
        Soa b_view;
        std::vector<float> u1s, u2s;
        for (size_t k = 0; k < hits.size(); k++) {
            Path &path = paths[hits[k].path];
            const float u1 = path.random.uniform(), u2 = path.random.uniform();
            if (hits[k].ground) {
                const V3 direction = cosine_hemisphere_up(u1, u2);
                path.throughput = path.throughput * options.ground_albedo;
                path.origin = hits[k].p + V3{0, 1, 0} * shadow_offset;
                path.direction = direction;
                path.pdf = direction.y / kPi;
            } else {
                b_view.push(-path.direction);
                u1s.push_back(u1);
                u2s.push_back(u2);
            }
        }
        if (!object.empty()) {
            const size_t n = object.size();
            Soa light, weight;
            light.resize(n);
            weight.resize(n);
            std::vector<float> pdf(n);
            const AnisoSampleSoa in = {normals.in(), tangents.in(), b_view.in(), u1s.data(), u2s.data()};
            const AnisoSampleOut out = {light.out(), pdf.data(), weight.out()};
            check(api, api.bsdf_sample(bsdf, &in, n, &out), "bsdf sample");
            for (size_t j = 0; j < n; j++) {
                const Hit &hit = hits[object[j]];
                Path &path = paths[hit.path];
                if (pdf[j] > 0.0f) {
                    path.throughput = path.throughput * weight.at(j);
                    path.origin = hit.p + hit.normal * shadow_offset;
                    path.direction = light.at(j);
                    path.pdf = pdf[j];
                } else {
                    path.alive = false;
                }
            }
        }
        // Russian roulette from `roulette_depth` bounces on.
        for (const Hit &hit : hits) {
            Path &path = paths[hit.path];
            if (!path.alive) continue;
            const float u = path.random.uniform();
            if (depth + 1 >= options.roulette_depth) {
                const float survive =
                    std::clamp(std::max(path.throughput.x, std::max(path.throughput.y, path.throughput.z)), 0.05f, 1.0f);
                if (u >= survive) path.alive = false;
                else path.throughput = path.throughput * (1.0f / survive);
            }
        }
    }
}

}  // namespace

int main(int argc, char **argv) {
    std::string scene_path = "scenes/default.scene", model = "microfacet", out, plugin, integrator = "direct";
    std::string tile_stats, env = "studio";
    int width = 0, height = 0;
    PathOptions path_options;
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
        else if (arg == "--integrator") integrator = value();
        else if (arg == "--spp") path_options.spp = std::atoi(value().c_str());
        else if (arg == "--max-depth") path_options.max_depth = std::atoi(value().c_str());
        else if (arg == "--tile-stats") tile_stats = value();
        else if (arg == "--env") env = value();
        else fail("unknown option " + arg);
    }
    if (integrator != "direct" && integrator != "path") fail("--integrator must be direct or path");
    if (path_options.spp < 1 || path_options.max_depth < 1) fail("--spp and --max-depth must be at least 1");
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
    const float exposure_path = 1.0f;  // `aniso render --integrator path`'s default
    const V3 light_towards = normalize(file.vector("light"));
    // The models' keys are optional; missing, they keep the paper's parameters (figure 26 and
    // Ohira's lobe matched to it), as the Rust parser does.
    const std::vector<float> m = file.numbers_or("microfacet", {1, 4, 40}), o = file.numbers_or("ohira", {1, 4, 20});
    if (m.size() != 3 || o.size() != 3) fail("scene file: microfacet and ohira need three numbers each");

    // The ground of the path tracer: just below the lowest point of the profile.
    float lowest = INFINITY;
    for (const Segment &segment : segments) lowest = std::min(lowest, std::min(segment.y0, segment.y1));
    const bool path = integrator == "path";
    path_options.ground_id = static_cast<unsigned>(segments.size());
    Embree embree;
    build(embree, segments, static_cast<int>(file.number("segments")), file.number("rings"),
          lowest - 1e-3f * file.number("radius"), path ? 50.0f * file.number("radius") : 0.0f, centre);
    // The direct render traces 16-ray packets where this CPU runs them natively.
    const bool packets = rtcGetDeviceProperty(embree.device, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) != 0;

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
    const AnisoSpunField field = {{brush[0], brush[1], brush[2]}, {brush[3], brush[4], brush[5]}};
    const int tile = 16;
    const int tiles_x = (width + tile - 1) / tile, tiles_y = (height + tile - 1) / tile;
    std::atomic<int> next{0};
    auto camera_ray = [&](float x, float y) {
        float aspect = static_cast<float>(width) / static_cast<float>(height);
        float sx = (2.0f * x / static_cast<float>(width) - 1.0f) * aspect * tan_half;
        float sy = (1.0f - 2.0f * y / static_cast<float>(height)) * tan_half;
        return normalize(forward + right * sx + up * sy);
    };

    if (path) {
        // The path tracer: an aluminium conductor of the model, in the environment, on the ground.
        AnisoBsdf *bsdf = nullptr;
        check(api, api.bsdf_new_metal(&specular, ANISO_METAL_ALUMINIUM, &bsdf), "bsdf");
        const Environment environment = Environment::load(env);
        std::vector<V3> sum(static_cast<size_t>(width) * height, V3{0, 0, 0}), sum2 = sum;
        std::vector<unsigned long long> rays(tiles_x * tiles_y, 0);
        auto work = [&]() {
            for (int index = next++; index < tiles_x * tiles_y; index = next++) {
                const int x0 = (index % tiles_x) * tile, y0 = (index / tiles_x) * tile;
                for (int sample = 0; sample < path_options.spp; sample++) {
                    std::vector<Path> paths;
                    std::vector<size_t> pixels;
                    for (int y = y0; y < std::min(y0 + tile, height); y++) {
                        for (int x = x0; x < std::min(x0 + tile, width); x++) {
                            const size_t pixel = static_cast<size_t>(y) * width + x;
                            Random random(pixel, static_cast<std::uint32_t>(sample));
                            const float jx = random.uniform(), jy = random.uniform();
                            const V3 direction = camera_ray(static_cast<float>(x) + jx, static_cast<float>(y) + jy);
                            paths.push_back(Path{origin, direction, {1, 1, 1}, {0, 0, 0}, 0.0f, true, random});
                            pixels.push_back(pixel);
                        }
                    }
                    trace_paths(api, bsdf, embree, segments, field, environment, path_options, shadow_offset, paths,
                                rays[index]);
                    for (size_t i = 0; i < paths.size(); i++) {
                        V3 value = paths[i].radiance;
                        if (!std::isfinite(value.x + value.y + value.z)) value = {0, 0, 0};
                        sum[pixels[i]] = sum[pixels[i]] + value;
                        sum2[pixels[i]] = sum2[pixels[i]] + value * value;
                    }
                }
            }
        };
        auto start = std::chrono::steady_clock::now();
        std::vector<std::thread> pool;
        for (unsigned t = 0; t < threads; t++) pool.emplace_back(work);
        for (auto &t : pool) t.join();
        double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        api.bsdf_free(bsdf);
        unsigned long long total = 0;
        for (auto r : rays) total += r;
        // The mean per pixel, tone-mapped as `aniso render` writes it; per tile, the mean of
        // each channel and its standard error from the pixels' sample variances.
        const float n = static_cast<float>(path_options.spp);
        std::vector<float> display(3 * static_cast<size_t>(width) * height);
        std::vector<V3> variance(sum.size());
        for (size_t i = 0; i < sum.size(); i++) {
            const V3 mean = sum[i] * (1.0f / n);
            const V3 second = sum2[i] * (1.0f / n);
            const float bessel = n / std::max(n - 1.0f, 1.0f) / n;
            variance[i] = {std::max(second.x - mean.x * mean.x, 0.0f) * bessel,
                           std::max(second.y - mean.y * mean.y, 0.0f) * bessel,
                           std::max(second.z - mean.z * mean.z, 0.0f) * bessel};
            display[3 * i] = aces(exposure_path * mean.x);
            display[3 * i + 1] = aces(exposure_path * mean.y);
            display[3 * i + 2] = aces(exposure_path * mean.z);
            sum[i] = mean;
        }
        std::printf("rendered %dx%d, %d spp in %.2f s (%.2f Mrays/s)\n", width, height, path_options.spp, seconds,
                    total / seconds / 1e6);
        write_png(out, width, height, display);
        std::printf("wrote %s (aniso %s, %s)\n", out.c_str(), api.version, plugin.empty() ? "linked" : "plugin");
        if (!tile_stats.empty()) {
            FILE *stats = std::fopen(tile_stats.c_str(), "w");
            if (!stats) fail("cannot write " + tile_stats);
            for (int ty = 0; ty < tiles_y; ty++) {
                for (int tx = 0; tx < tiles_x; tx++) {
                    double m[3] = {0, 0, 0}, v[3] = {0, 0, 0}, count = 0;
                    for (int y = ty * tile; y < std::min((ty + 1) * tile, height); y++) {
                        for (int x = tx * tile; x < std::min((tx + 1) * tile, width); x++) {
                            const size_t i = static_cast<size_t>(y) * width + x;
                            m[0] += sum[i].x, m[1] += sum[i].y, m[2] += sum[i].z;
                            v[0] += variance[i].x, v[1] += variance[i].y, v[2] += variance[i].z;
                            count += 1;
                        }
                    }
                    std::fprintf(stats, "%d %d %.9g %.9g %.9g %.9g %.9g %.9g\n", tx * tile, ty * tile, m[0] / count,
                                 m[1] / count, m[2] / count, std::sqrt(v[0]) / count, std::sqrt(v[1]) / count,
                                 std::sqrt(v[2]) / count);
                }
            }
            std::fclose(stats);
        }
        return 0;
    }

    AnisoMaterial *material = nullptr;
    check(api, api.material_new_metal(&specular, AnisoVec3{metal.x, metal.y, metal.z}, &material), "material");

    std::vector<float> image(3 * static_cast<size_t>(width) * height, background);
    std::vector<Best> top(tiles_x * tiles_y), side(tiles_x * tiles_y);
    std::vector<unsigned long long> rays(tiles_x * tiles_y, 0);

    auto work = [&]() {
        for (int index = next++; index < tiles_x * tiles_y; index = next++) {
            const int x0 = (index % tiles_x) * tile, y0 = (index / tiles_x) * tile;
            Columns columns;
            std::vector<int> pixels;
            std::vector<Face> faces;
            // Blocks of 4x4 pixels: one packet of camera rays, then one of shadow rays (ray by
            // ray where Embree has no native 16-ray packets), as `aniso render` traces them.
            const int x1 = std::min(x0 + tile, width), y1 = std::min(y0 + tile, height);
            for (int by = y0; by < y1; by += 4) {
                for (int bx = x0; bx < x1; bx += 4) {
                    alignas(64) int valid[16] = {}, shadow_valid[16] = {};
                    alignas(64) RTCRayHit16 query{};
                    alignas(64) RTCRay16 shadow{};
                    V3 directions[16], points[16], normals[16];
                    for (int lane = 0; lane < 16; lane++) {
                        const int x = bx + lane % 4, y = by + lane / 4;
                        query.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
                        if (x >= x1 || y >= y1) continue;
                        const V3 d = camera_ray(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
                        directions[lane] = d;
                        valid[lane] = -1;
                        set_lane(query.ray, lane, origin, d);
                        rays[index]++;
                    }
                    intersect16(embree.scene, packets, valid, query);
                    for (int lane = 0; lane < 16; lane++) {
                        if (!valid[lane] || query.hit.geomID[lane] == RTC_INVALID_GEOMETRY_ID) continue;
                        points[lane] = origin + directions[lane] * query.ray.tfar[lane];
                        normals[lane] = segments[query.hit.geomID[lane]].normal(points[lane]);
                        if (dot(normals[lane], light_towards) <= 0.0f) continue;
                        shadow_valid[lane] = -1;
                        set_lane(shadow, lane, points[lane] + normals[lane] * shadow_offset, light_towards);
                        rays[index]++;
                    }
                    occluded16(embree.scene, packets, shadow_valid, shadow);
                    for (int lane = 0; lane < 16; lane++) {
                        if (!valid[lane] || query.hit.geomID[lane] == RTC_INVALID_GEOMETRY_ID) continue;
                        // Shadowed: a zero light is degenerate, ambient only.
                        const bool shadowed = shadow_valid[lane] && shadow.tfar[lane] == -INFINITY;
                        const V3 light = shadowed ? V3{0, 0, 0} : light_towards;
                        columns.push(0, normals[lane]);
                        columns.push(3, light);
                        columns.push(6, -directions[lane]);
                        columns.push(9, points[lane]);
                        columns.push(12, light_towards);
                        pixels.push_back((by - y0 + lane / 4) * tile + (bx - x0 + lane % 4));
                        faces.push_back(segments[query.hit.geomID[lane]].face);
                    }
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
                Best *best = faces[i] == Face::Top ? &top[index] : faces[i] == Face::Side ? &side[index] : nullptr;
                // theta only for a new best.
                if (best && best->beats(factor[i])) best->offer(factor[i], std::atan2(columns.c[11][i], columns.c[9][i]));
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
