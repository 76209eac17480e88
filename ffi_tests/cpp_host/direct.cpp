#include "direct.hpp"

#include "png_output.hpp"
#include "tiles.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

namespace cpp_host {

namespace {

// The brightest specular factor found on a face and the azimuth theta of its point.
struct Highlight {
    bool found = false;
    float factor = 0.0f, theta = 0.0f;
    bool brighter(float f) const { return (!found || f > factor) && f > 0.0f; }
    void offer(float f, float t) {
        if (brighter(f)) {
            found = true;
            factor = f;
            theta = t;
        }
    }
};

// A tile's hits as the SoA columns of the C ABI's shading batches, and where each one goes.
struct TileHits {
    Soa3 normal, light, view, position;
    Soa3 light_unshadowed;   // the light direction also where `light` is zero (shadowed)
    std::vector<int> pixel;  // (y - y0) * 16 + (x - x0) in the tile
    std::vector<Face> face;
    size_t size() const { return pixel.size(); }
};

// One block of 4x4 pixels: a packet of camera rays, then one of shadow rays.
struct alignas(64) BlockRays {
    int camera_valid[16], shadow_valid[16];
    RTCRayHit16 camera;
    RTCRay16 shadow;
    V3 directions[16], points[16], normals[16];
    bool hit(int lane) const { return camera_valid[lane] && camera.hit.geomID[lane] != RTC_INVALID_GEOMETRY_ID; }
};

// The azimuth of a highlight in degrees in [0, 360), one decimal; "none" without one.
std::string degrees(const Highlight &highlight) {
    if (!highlight.found) return std::string("none");
    float t = std::fmod(highlight.theta, 6.2831855f);
    if (t < 0) t += 6.2831855f;
    char text[32];
    std::snprintf(text, sizeof text, "%.1f", t * 57.29578f);
    return std::string(text);
}

class DirectRenderer {
  public:
    DirectRenderer(const Api &api, const SpecularModel &model, const Scene &scene, const Embree &embree,
                   const AnisoMaterial *material)
        : api_(api), model_(model), scene_(scene), embree_(embree), material_(material),
          packets_(embree.native_packets()), grid_(scene.camera.width, scene.camera.height),
          image_(3 * static_cast<size_t>(grid_.width) * grid_.height, scene.background), top_(grid_.count()),
          side_(grid_.count()), rays_(grid_.count(), 0) {}

    const TileGrid &grid() const { return grid_; }

    void render_tile(int index) {
        const Tile tile = grid_.tile(index);
        TileHits hits;
        // Blocks of 4x4 pixels: one packet of camera rays, then one of shadow rays (ray by ray
        // where Embree has no native 16-ray packets), as `aniso render` traces them.
        for (int by = tile.y0; by < tile.y1; by += 4) {
            for (int bx = tile.x0; bx < tile.x1; bx += 4) {
                BlockRays block{};
                trace_camera_rays(tile, bx, by, block, rays_[index]);
                trace_shadow_rays(block, rays_[index]);
                collect_hits(tile, bx, by, block, hits);
            }
        }
        if (hits.size() == 0) return;
        shade(tile, index, hits);
    }

    // The time and ray rate, the image, and the highlight centres.
    void report(double seconds, const std::string &out) const {
        Highlight top, side;
        for (size_t i = 0; i < rays_.size(); i++) {
            if (top_[i].found) top.offer(top_[i].factor, top_[i].theta);
            if (side_[i].found) side.offer(side_[i].factor, side_[i].theta);
        }
        std::printf("rendered %dx%d in %.1f ms (%.2f Mrays/s)\n", grid_.width, grid_.height, seconds * 1e3,
                    total_rays(rays_) / seconds / 1e6);
        write_png(out, grid_.width, grid_.height, image_, api_);
        // The top is symmetric under theta + pi (eq. 18): fold it into the half-turn nearest the
        // side's centre, as `aniso render` prints it.
        if (top.found && side.found) {
            float d = std::remainder(top.theta - side.theta, 6.2831855f);
            if (std::fabs(d) > 1.5707964f) top.theta += 3.1415927f;
        }
        std::printf("highlight %s: top=%s side=%s\n", model_.label().c_str(), degrees(top).c_str(),
                    degrees(side).c_str());
    }

  private:
    void trace_camera_rays(const Tile &tile, int bx, int by, BlockRays &block, unsigned long long &rays) const {
        const Camera &camera = scene_.camera;
        for (int lane = 0; lane < 16; lane++) {
            const int x = bx + lane % 4, y = by + lane / 4;
            block.camera.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
            if (x >= tile.x1 || y >= tile.y1) continue;
            const V3 d = camera.ray(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f);
            block.directions[lane] = d;
            block.camera_valid[lane] = -1;
            set_lane(block.camera.ray, lane, camera.origin, d);
            rays++;
        }
        intersect16(embree_.scene(), packets_, block.camera_valid, block.camera);
    }

    // From the hits facing the light, towards it.
    void trace_shadow_rays(BlockRays &block, unsigned long long &rays) const {
        const V3 light = scene_.light_towards;
        for (int lane = 0; lane < 16; lane++) {
            if (!block.hit(lane)) continue;
            block.points[lane] = scene_.camera.origin + block.directions[lane] * block.camera.ray.tfar[lane];
            block.normals[lane] = scene_.segments[block.camera.hit.geomID[lane]].normal(block.points[lane]);
            if (dot(block.normals[lane], light) <= 0.0f) continue;
            block.shadow_valid[lane] = -1;
            set_lane(block.shadow, lane, block.points[lane] + block.normals[lane] * scene_.shadow_offset, light);
            rays++;
        }
        occluded16(embree_.scene(), packets_, block.shadow_valid, block.shadow);
    }

    void collect_hits(const Tile &tile, int bx, int by, const BlockRays &block, TileHits &hits) const {
        for (int lane = 0; lane < 16; lane++) {
            if (!block.hit(lane)) continue;
            // Shadowed: a zero light is degenerate, ambient only.
            const bool shadowed = block.shadow_valid[lane] && block.shadow.tfar[lane] == -INFINITY;
            const V3 light = shadowed ? V3{0, 0, 0} : scene_.light_towards;
            hits.normal.push(block.normals[lane]);
            hits.light.push(light);
            hits.view.push(-block.directions[lane]);
            hits.position.push(block.points[lane]);
            hits.light_unshadowed.push(scene_.light_towards);
            hits.pixel.push_back((by - tile.y0 + lane / 4) * TileGrid::kSize + (bx - tile.x0 + lane % 4));
            hits.face.push_back(scene_.segments[block.camera.hit.geomID[lane]].face);
        }
    }

    // The colours of the hits (tangents, material), the specular factor alone (unshadowed) for
    // the highlight centres, into the image and the tile's highlights.
    void shade(const Tile &tile, int index, const TileHits &hits) {
        const size_t n = hits.size();
        Soa3 tangents, colours;
        tangents.resize(n);
        colours.resize(n);
        std::vector<float> factor(n);
        const AnisoSoa3 normals = hits.normal.in(), positions = hits.position.in();
        const AnisoSoa3Mut tangents_out = tangents.out();
        check(api_, api_.tangents_spun(&scene_.brush, &positions, &normals, n, &tangents_out), "tangents");
        const AnisoShadingSoa shading = {normals, tangents.in(), hits.light.in(), hits.view.in()};
        const AnisoSoa3Mut colours_out = colours.out();
        check(api_, api_.material_shade(material_, &shading, n, &colours_out), "shade");
        const AnisoShadingSoa unshadowed = {normals, tangents.in(), hits.light_unshadowed.in(), hits.view.in()};
        model_.eval(unshadowed, n, factor.data());
        for (size_t i = 0; i < n; i++) {
            const int px = tile.x0 + hits.pixel[i] % TileGrid::kSize, py = tile.y0 + hits.pixel[i] / TileGrid::kSize;
            float *pixel = &image_[3 * (static_cast<size_t>(py) * grid_.width + px)];
            pixel[0] = scene_.exposure * colours.x[i];
            pixel[1] = scene_.exposure * colours.y[i];
            pixel[2] = scene_.exposure * colours.z[i];
            const V3 normal = hits.normal.at(i), view = hits.view.at(i);
            if (dot(normal, scene_.light_towards) <= 0.0f || dot(normal, view) <= 0.0f) continue;
            Highlight *best = hits.face[i] == Face::Top ? &top_[index] : hits.face[i] == Face::Side ? &side_[index] : nullptr;
            // theta only for a new best.
            if (best && best->brighter(factor[i]))
                best->offer(factor[i], std::atan2(hits.position.z[i], hits.position.x[i]));
        }
    }

    const Api &api_;
    const SpecularModel &model_;
    const Scene &scene_;
    const Embree &embree_;
    const AnisoMaterial *material_;
    const bool packets_;  // trace 16-ray packets (where this CPU runs them natively)
    const TileGrid grid_;
    std::vector<float> image_;
    std::vector<Highlight> top_, side_;  // per tile
    std::vector<unsigned long long> rays_;
};

}  // namespace

void render_direct(const Api &api, const SpecularModel &model, const Scene &scene, const Embree &embree,
                   unsigned threads, const std::string &out) {
    AnisoMaterial *material = model.new_metal_material(scene.metal);
    DirectRenderer renderer(api, model, scene, embree, material);
    const double seconds = render_tiles(renderer.grid(), threads, [&](int index) { renderer.render_tile(index); });
    api.material_free(material);
    renderer.report(seconds, out);
}

}  // namespace cpp_host
