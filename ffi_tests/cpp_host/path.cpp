#include "path.hpp"

#include "environment.hpp"
#include "png_output.hpp"
#include "sampling.hpp"
#include "tiles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace cpp_host {

namespace {

constexpr float kExposure = 1.0f;  // `aniso render --integrator path`'s default

struct Path {
    V3 origin, direction, throughput{1, 1, 1}, radiance{0, 0, 0};
    float pdf = 0.0f;  // the BSDF density of `direction`; 0 for a camera ray
    bool alive = true;
    Random random;
};

// Where a path's ray hit on this bounce.
struct PathHit {
    size_t path;
    V3 point, normal;
    bool on_ground;
};

// The hits of one bounce; those on the object (not the ground) also as SoA columns with their
// brush tangents, for the BSDF batches.
struct Bounce {
    std::vector<PathHit> hits;
    std::vector<size_t> object_hits;  // indices into `hits`
    std::vector<int> object_slot;     // per hit: its index in `object_hits`, -1 on the ground
    Soa3 normals, positions, tangents;
};

// Environment samples on the object that reached the light, for one aniso_bsdf_eval_pdf batch.
struct LightSamples {
    Soa3 normal, tangent, light, view;
    std::vector<size_t> path;
    std::vector<V3> radiance_over_pdf;  // Le / pdf_light
    std::vector<float> light_pdf;
};

// Each pixel's sum of samples and of their squares.
struct PixelSums {
    std::vector<V3> sum, sum_of_squares;
    explicit PixelSums(size_t pixels) : sum(pixels, V3{0, 0, 0}), sum_of_squares(sum) {}
};

class PathTracer {
  public:
    PathTracer(const Api &api, const AnisoBsdf *bsdf, const Scene &scene, const Embree &embree,
               const Environment &environment, const PathOptions &options)
        : api_(api), bsdf_(bsdf), scene_(scene), embree_(embree), environment_(environment), options_(options) {}

    // One sample of every path of a tile, bounce by bounce: the object's hits go through the C
    // ABI's BSDF batches, the ground's through Lambert's law.
    void trace(std::vector<Path> &paths, unsigned long long &rays) const {
        for (int depth = 0; depth <= options_.max_depth; depth++) {
            Bounce bounce;
            find_hits(paths, depth, bounce, rays);
            if (depth == options_.max_depth || bounce.hits.empty()) return;
            brush_tangents(bounce);
            sample_environment(paths, bounce, rays);
            continue_paths(paths, bounce);
            russian_roulette(paths, bounce, depth);
        }
    }

  private:
    // The nearest hits of the live paths; an escaped path ends in the environment, weighted
    // against its own sampling.
    void find_hits(std::vector<Path> &paths, int depth, Bounce &bounce, unsigned long long &rays) const {
        for (size_t i = 0; i < paths.size(); i++) {
            Path &path = paths[i];
            if (!path.alive) continue;
            float distance;
            const unsigned id = intersect1(embree_.scene(), unbounded_ray(path.origin, path.direction), distance);
            rays++;
            if (id == RTC_INVALID_GEOMETRY_ID) {
                float light_pdf;
                const V3 radiance = environment_.lookup(path.direction, light_pdf);
                const float weight = depth == 0 ? 1.0f : power_heuristic(path.pdf, light_pdf);
                path.radiance = path.radiance + path.throughput * radiance * weight;
                path.alive = false;
                continue;
            }
            const V3 p = path.origin + path.direction * distance;
            const bool ground = id == options_.ground_id;
            bounce.hits.push_back({i, p, ground ? V3{0, 1, 0} : scene_.segments[id].normal(p), ground});
        }
    }

    void brush_tangents(Bounce &bounce) const {
        bounce.object_slot.assign(bounce.hits.size(), -1);
        for (size_t k = 0; k < bounce.hits.size(); k++) {
            if (bounce.hits[k].on_ground) continue;
            bounce.object_slot[k] = static_cast<int>(bounce.object_hits.size());
            bounce.object_hits.push_back(k);
            bounce.normals.push(bounce.hits[k].normal);
            bounce.positions.push(bounce.hits[k].point);
        }
        bounce.tangents.resize(bounce.object_hits.size());
        if (bounce.object_hits.empty()) return;
        const AnisoSoa3 normals = bounce.normals.in(), positions = bounce.positions.in();
        const AnisoSoa3Mut tangents = bounce.tangents.out();
        check(api_, api_.tangents_spun(&scene_.brush, &positions, &normals, bounce.object_hits.size(), &tangents),
              "tangents");
    }

    // One environment sample per hit with a shadow ray: on the ground through Lambert's law,
    // on the object through one aniso_bsdf_eval_pdf batch.
    void sample_environment(std::vector<Path> &paths, const Bounce &bounce, unsigned long long &rays) const {
        LightSamples samples;
        for (size_t k = 0; k < bounce.hits.size(); k++) {
            const PathHit &hit = bounce.hits[k];
            Path &path = paths[hit.path];
            const float u1 = path.random.uniform(), u2 = path.random.uniform();
            V3 direction, value;
            float pdf;
            if (!environment_.sample(u1, u2, direction, value, pdf) || dot(direction, hit.normal) <= 0.0f) continue;
            rays++;
            if (occluded1(embree_.scene(), unbounded_ray(hit.point + hit.normal * scene_.shadow_offset, direction)))
                continue;
            if (hit.on_ground) {
                const float cos = direction.y, f = options_.ground_albedo / kPi;
                const float weight = power_heuristic(pdf, cos / kPi);
                path.radiance = path.radiance + path.throughput * value * (f * cos * weight / pdf);
            } else {
                samples.normal.push(hit.normal);
                samples.tangent.push(bounce.tangents.at(static_cast<size_t>(bounce.object_slot[k])));
                samples.light.push(direction);
                samples.view.push(-path.direction);
                samples.path.push_back(hit.path);
                samples.radiance_over_pdf.push_back(value * (1.0f / pdf));
                samples.light_pdf.push_back(pdf);
            }
        }
        if (!samples.path.empty()) add_light_samples(paths, samples);
    }

    void add_light_samples(std::vector<Path> &paths, const LightSamples &samples) const {
        const size_t n = samples.path.size();
        Soa3 value;
        value.resize(n);
        std::vector<float> bsdf_pdf(n);
        const AnisoShadingSoa shading = {samples.normal.in(), samples.tangent.in(), samples.light.in(),
                                         samples.view.in()};
        const AnisoSoa3Mut value_out = value.out();
        // aniso_bsdf_eval and aniso_bsdf_pdf in one call (one evaluation).
        check(api_, api_.bsdf_eval_pdf(bsdf_, &shading, n, &value_out, bsdf_pdf.data()), "bsdf eval_pdf");
        for (size_t j = 0; j < n; j++) {
            Path &path = paths[samples.path[j]];
            const float cos = std::max(dot(samples.light.at(j), samples.normal.at(j)), 0.0f);
            const float weight = power_heuristic(samples.light_pdf[j], bsdf_pdf[j]);
            path.radiance = path.radiance + path.throughput * value.at(j) * samples.radiance_over_pdf[j] * (cos * weight);
        }
    }

    // The next direction: a cosine sample on the ground, one aniso_bsdf_sample batch on the
    // object (a failed sample ends its path).
    void continue_paths(std::vector<Path> &paths, const Bounce &bounce) const {
        Soa3 view;
        std::vector<float> u1s, u2s;
        for (const PathHit &hit : bounce.hits) {
            Path &path = paths[hit.path];
            const float u1 = path.random.uniform(), u2 = path.random.uniform();
            if (hit.on_ground) {
                const V3 direction = cosine_hemisphere_up(u1, u2);
                path.throughput = path.throughput * options_.ground_albedo;
                path.origin = hit.point + V3{0, 1, 0} * scene_.shadow_offset;
                path.direction = direction;
                path.pdf = direction.y / kPi;
            } else {
                view.push(-path.direction);
                u1s.push_back(u1);
                u2s.push_back(u2);
            }
        }
        if (bounce.object_hits.empty()) return;
        const size_t n = bounce.object_hits.size();
        Soa3 direction, weight;
        direction.resize(n);
        weight.resize(n);
        std::vector<float> pdf(n);
        const AnisoSampleSoa in = {bounce.normals.in(), bounce.tangents.in(), view.in(), u1s.data(), u2s.data()};
        const AnisoSampleOut out = {direction.out(), pdf.data(), weight.out()};
        check(api_, api_.bsdf_sample(bsdf_, &in, n, &out), "bsdf sample");
        for (size_t j = 0; j < n; j++) {
            const PathHit &hit = bounce.hits[bounce.object_hits[j]];
            Path &path = paths[hit.path];
            if (pdf[j] > 0.0f) {
                path.throughput = path.throughput * weight.at(j);
                path.origin = hit.point + hit.normal * scene_.shadow_offset;
                path.direction = direction.at(j);
                path.pdf = pdf[j];
            } else {
                path.alive = false;
            }
        }
    }

    // From `roulette_depth` bounces on (every live path draws its number on every bounce).
    void russian_roulette(std::vector<Path> &paths, const Bounce &bounce, int depth) const {
        for (const PathHit &hit : bounce.hits) {
            Path &path = paths[hit.path];
            if (!path.alive) continue;
            const float u = path.random.uniform();
            if (depth + 1 >= options_.roulette_depth) {
                const float survive =
                    std::clamp(std::max(path.throughput.x, std::max(path.throughput.y, path.throughput.z)), 0.05f, 1.0f);
                if (u >= survive) path.alive = false;
                else path.throughput = path.throughput * (1.0f / survive);
            }
        }
    }

    const Api &api_;
    const AnisoBsdf *bsdf_;
    const Scene &scene_;
    const Embree &embree_;
    const Environment &environment_;
    const PathOptions &options_;
};

// Every sample of every pixel of tile `index` into `sums` (a non-finite sample counts as 0).
void render_tile(const PathTracer &tracer, const Camera &camera, const TileGrid &grid, int index, int spp,
                 PixelSums &sums, unsigned long long &rays) {
    const Tile tile = grid.tile(index);
    for (int sample = 0; sample < spp; sample++) {
        std::vector<Path> paths;
        std::vector<size_t> pixels;
        for (int y = tile.y0; y < tile.y1; y++) {
            for (int x = tile.x0; x < tile.x1; x++) {
                const size_t pixel = static_cast<size_t>(y) * grid.width + x;
                Random random(pixel, static_cast<std::uint32_t>(sample));
                const float jx = random.uniform(), jy = random.uniform();
                const V3 direction = camera.ray(static_cast<float>(x) + jx, static_cast<float>(y) + jy);
                paths.push_back(Path{camera.origin, direction, {1, 1, 1}, {0, 0, 0}, 0.0f, true, random});
                pixels.push_back(pixel);
            }
        }
        tracer.trace(paths, rays);
        for (size_t i = 0; i < paths.size(); i++) {
            V3 value = paths[i].radiance;
            if (!std::isfinite(value.x + value.y + value.z)) value = {0, 0, 0};
            sums.sum[pixels[i]] = sums.sum[pixels[i]] + value;
            sums.sum_of_squares[pixels[i]] = sums.sum_of_squares[pixels[i]] + value * value;
        }
    }
}

// Per pixel the mean of `spp` samples and its variance (the sample variance over spp).
void mean_and_variance(const PixelSums &sums, int spp, std::vector<V3> &mean, std::vector<V3> &variance) {
    const float n = static_cast<float>(spp);
    mean.resize(sums.sum.size());
    variance.resize(sums.sum.size());
    for (size_t i = 0; i < sums.sum.size(); i++) {
        const V3 m = sums.sum[i] * (1.0f / n);
        const V3 second = sums.sum_of_squares[i] * (1.0f / n);
        const float bessel = n / std::max(n - 1.0f, 1.0f) / n;
        variance[i] = {std::max(second.x - m.x * m.x, 0.0f) * bessel, std::max(second.y - m.y * m.y, 0.0f) * bessel,
                       std::max(second.z - m.z * m.z, 0.0f) * bessel};
        mean[i] = m;
    }
}

// The means tone-mapped as `aniso render` writes them.
std::vector<float> display(const std::vector<V3> &mean) {
    std::vector<float> rgb(3 * mean.size());
    for (size_t i = 0; i < mean.size(); i++) {
        rgb[3 * i] = aces(kExposure * mean[i].x);
        rgb[3 * i + 1] = aces(kExposure * mean[i].y);
        rgb[3 * i + 2] = aces(kExposure * mean[i].z);
    }
    return rgb;
}

// Per tile `x0 y0`, the mean of each channel and its standard error from the pixels' variances.
void write_tile_stats(const std::string &path, const TileGrid &grid, const std::vector<V3> &mean,
                      const std::vector<V3> &variance) {
    FILE *stats = std::fopen(path.c_str(), "w");
    if (!stats) fail("cannot write " + path);
    for (int index = 0; index < grid.count(); index++) {
        const Tile tile = grid.tile(index);
        double m[3] = {0, 0, 0}, v[3] = {0, 0, 0}, count = 0;
        for (int y = tile.y0; y < tile.y1; y++) {
            for (int x = tile.x0; x < tile.x1; x++) {
                const size_t i = static_cast<size_t>(y) * grid.width + x;
                m[0] += mean[i].x, m[1] += mean[i].y, m[2] += mean[i].z;
                v[0] += variance[i].x, v[1] += variance[i].y, v[2] += variance[i].z;
                count += 1;
            }
        }
        std::fprintf(stats, "%d %d %.9g %.9g %.9g %.9g %.9g %.9g\n", tile.x0, tile.y0, m[0] / count, m[1] / count,
                     m[2] / count, std::sqrt(v[0]) / count, std::sqrt(v[1]) / count, std::sqrt(v[2]) / count);
    }
    std::fclose(stats);
}

}  // namespace

void render_path(const Api &api, const SpecularModel &model, const Scene &scene, const Embree &embree,
                 const PathOptions &options, unsigned threads, const std::string &out) {
    // An aluminium conductor of the model, in the environment, on the ground.
    AnisoBsdf *bsdf = model.new_aluminium_bsdf(options.bsdf_flags);
    const Environment environment = Environment::load(options.env);
    const TileGrid grid(scene.camera.width, scene.camera.height);
    PixelSums sums(static_cast<size_t>(grid.width) * grid.height);
    std::vector<unsigned long long> rays(grid.count(), 0);
    const PathTracer tracer(api, bsdf, scene, embree, environment, options);
    const double seconds = render_tiles(grid, threads, [&](int index) {
        render_tile(tracer, scene.camera, grid, index, options.spp, sums, rays[index]);
    });
    api.bsdf_free(bsdf);
    std::vector<V3> mean, variance;
    mean_and_variance(sums, options.spp, mean, variance);
    std::printf("rendered %dx%d, %d spp in %.2f s (%.2f Mrays/s)\n", grid.width, grid.height, options.spp, seconds,
                total_rays(rays) / seconds / 1e6);
    write_png(out, grid.width, grid.height, display(mean), api);
    if (!options.tile_stats.empty()) write_tile_stats(options.tile_stats, grid, mean, variance);
}

}  // namespace cpp_host
