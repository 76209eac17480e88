// The environment of `aniso render --integrator path` (crates/aniso-render/src/environment.rs):
// a lat-long map, top row the zenith, theta = acos(d.y), phi = atan2(d.z, d.x), importance-
// sampled per texel by luminance times sin(theta). The built-in studio, or a Radiance .hdr
// (stb_image) or OpenEXR (the OpenEXR library) file.
#pragma once

#include "common.hpp"
#include "sampling.hpp"

#include <string>
#include <vector>

namespace cpp_host {

class Environment {
  public:
    Environment(int width, int height, std::vector<V3> texels);
    // `studio` or a .hdr / .exr file; every texel must be finite and >= 0.
    static Environment load(const std::string &name);
    // A dim dome, brighter towards the zenith, and three rectangular softboxes.
    static Environment studio();

    // The radiance from direction d and the solid-angle density with which `sample` draws it.
    V3 lookup(V3 d, float &pdf) const;
    // A direction, its radiance and its solid-angle density; false at the poles.
    bool sample(float u1, float u2, V3 &direction, V3 &value, float &pdf) const;

  private:
    int width_ = 0, height_ = 0;
    std::vector<V3> rgb_;
    std::vector<Distribution1D> rows_;
    Distribution1D marginal_{std::vector<float>(1, 1.0f)};
};

}  // namespace cpp_host
