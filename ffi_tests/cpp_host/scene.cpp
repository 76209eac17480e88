#include "scene.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

namespace cpp_host {

namespace {

// `key = value` lines, `#` comments.
class SceneFile {
  public:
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
            entries_[trim(line.substr(0, eq))] = trim(line.substr(eq + 1));
        }
    }
    const std::string &text(const std::string &key) const {
        auto it = entries_.find(key);
        if (it == entries_.end()) fail("scene file: missing key " + key);
        return it->second;
    }
    const std::map<std::string, std::string> &entries() const { return entries_; }
    std::vector<float> numbers(const std::string &key, size_t skip_words = 0) const {
        std::istringstream in(text(key));
        std::string word;
        for (size_t i = 0; i < skip_words; i++) in >> word;
        std::vector<float> out;
        float v;
        while (in >> v) out.push_back(v);
        return out;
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

  private:
    std::map<std::string, std::string> entries_;
};

// The profile's points pairwise, each segment with its word of `faces`.
std::vector<Segment> profile_segments(const SceneFile &file) {
    std::vector<float> profile = file.numbers("profile");
    std::istringstream face_words(file.text("faces"));
    std::vector<Segment> segments;
    for (size_t k = 0; k + 3 < profile.size(); k += 2) {
        std::string word;
        face_words >> word;
        Face face = word == "top" ? Face::Top : word == "side" ? Face::Side : Face::Other;
        segments.push_back({profile[k], profile[k + 1], profile[k + 2], profile[k + 3], face});
    }
    return segments;
}

// The camera, as the Rust renderer's: towards the centre from `distance` along `eye`, the
// tangent of its half field of view `fit` times that of the sphere of `radius` it sees.
Camera make_camera(const SceneFile &file, int width, int height, V3 centre, float radius, float distance,
                   float fit) {
    Camera camera;
    camera.width = width;
    camera.height = height;
    const V3 eye_direction = normalize(file.vector("eye"));
    camera.origin = centre + eye_direction * distance;
    camera.forward = -eye_direction;
    const V3 world_up = std::fabs(camera.forward.y) > 0.999f ? V3{0, 0, 1} : V3{0, 1, 0};
    camera.right = normalize(cross(camera.forward, world_up));
    camera.up = cross(camera.right, camera.forward);
    camera.tan_half = fit * radius / std::sqrt(std::max(distance * distance - radius * radius, 1e-6f));
    return camera;
}

}  // namespace

V3 Segment::normal(V3 p) const {
    float dr = r1 - r0, dy = y1 - y0;
    float length = std::sqrt(dr * dr + dy * dy);
    float radial = -dy / length, up = dr / length;
    float r = std::sqrt(p.x * p.x + p.z * p.z);
    if (r > 0.0f) return {radial * p.x / r, up, radial * p.z / r};
    return {0.0f, up > 0.0f ? 1.0f : (up < 0.0f ? -1.0f : 0.0f), 0.0f};
}

V3 Camera::ray(float x, float y) const {
    float aspect = static_cast<float>(width) / static_cast<float>(height);
    float sx = (2.0f * x / static_cast<float>(width) - 1.0f) * aspect * tan_half;
    float sy = (1.0f - 2.0f * y / static_cast<float>(height)) * tan_half;
    return normalize(forward + right * sx + up * sy);
}

// The keys are read (and a missing one reported) in the order of the original host.
Scene load_scene(const std::string &path, int width, int height) {
    const SceneFile file(path);
    if (file.text("scene") != "cylinder") fail("the host renders the cylinder scene only");
    Scene scene;
    scene.segments = profile_segments(file);
    if (width <= 0) width = static_cast<int>(file.number("width"));
    if (height <= 0) height = static_cast<int>(file.number("height"));
    scene.centre = file.vector("centre");
    const std::vector<float> brush = file.numbers("brush", 1);
    if (file.text("brush").rfind("spun", 0) != 0 || brush.size() != 6) fail("brush must be spun cx cy cz ax ay az");
    scene.brush = {{brush[0], brush[1], brush[2]}, {brush[3], brush[4], brush[5]}};
    if (file.text("finish").rfind("metal", 0) != 0) fail("finish must be metal");
    scene.metal = file.vector("finish", 1);
    scene.radius = file.number("radius");
    const float distance = file.number("distance") * scene.radius;
    const float fit = file.number("fit");
    scene.shadow_offset = file.number("shadow_offset");
    scene.background = file.number("background");
    scene.exposure = file.number("exposure");
    scene.light_towards = normalize(file.vector("light"));
    scene.entries = file.entries();
    scene.segments_around = static_cast<int>(file.number("segments"));
    scene.rings_per_unit = file.number("rings");
    scene.camera = make_camera(file, width, height, scene.centre, scene.radius, distance, fit);
    return scene;
}

}  // namespace cpp_host
