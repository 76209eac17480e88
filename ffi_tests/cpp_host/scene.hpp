// The cylinder scene of a scene file (scenes/default.scene): its revolved profile, brush,
// finish, light and camera, read as the Rust parser reads them.
#pragma once

#include "common.hpp"

#include <aniso.h>

#include <map>
#include <string>
#include <vector>

namespace cpp_host {

enum class Face { Top, Side, Other };

// One segment of the profile, (r0, y0) to (r1, y1) in the (radius, height) plane, revolved
// about the y axis.
struct Segment {
    float r0, y0, r1, y1;
    Face face;
    // The analytic outward normal of the revolved segment: (-dy, dr) in the (r, y) plane.
    V3 normal(V3 p) const;
};

// The pinhole camera of the Rust renderer, framing the object in a width x height image.
struct Camera {
    int width = 0, height = 0;
    V3 origin{0, 0, 0}, forward{0, 0, 0}, right{0, 0, 0}, up{0, 0, 0};
    float tan_half = 0.0f;
    // The unit direction through the image point (x, y), in pixels from the top-left corner.
    V3 ray(float x, float y) const;
};

struct Scene {
    std::vector<Segment> segments;
    int segments_around = 0;     // the tessellation's steps around the axis
    float rings_per_unit = 0.0f;  // and rings per unit length of the profile
    V3 centre{0, 0, 0};
    AnisoSpunField brush{};
    V3 metal{0, 0, 0};  // the finish's specular colour
    float radius = 0.0f, shadow_offset = 0.0f, background = 0.0f, exposure = 0.0f;
    V3 light_towards{0, 0, 0};  // unit direction to the directional light
    // Every `key = value` of the file: the models' keys (a model's name or alias, with its
    // parameters) are looked up against the library's registry (model_descs in main.cpp).
    std::map<std::string, std::string> entries;
    Camera camera;
};

// The scene of `path`; `width` and `height` override the file's when > 0.
Scene load_scene(const std::string &path, int width, int height);

}  // namespace cpp_host
