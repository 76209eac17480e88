// The host's images: 8-bit sRGB PNG files (libpng), and the path tracer's tone mapping.
#pragma once

#include "api.hpp"

#include <string>
#include <vector>

namespace cpp_host {

// ACES filmic (Narkowicz's fit), as `aniso render --integrator path` writes its PNG.
float aces(float x);

// `rgb` (linear, 3 floats per pixel, rows top to bottom) as an sRGB PNG file, and the line
// `wrote PATH (aniso VERSION, linked|plugin)` on stdout.
void write_png(const std::string &path, int width, int height, const std::vector<float> &rgb, const Api &api);

}  // namespace cpp_host
