#include "png_output.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cpp_host {

namespace {

// The sRGB encoding of a linear value in [0, 1], scaled to [0.5, 255.5) for truncation.
float srgb(float linear) {
    float v = std::isnan(linear) ? 0.0f : std::min(std::max(linear, 0.0f), 1.0f);
    float encoded = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
    return encoded * 255.0f + 0.5f;
}

}  // namespace

float aces(float x) {
    x = std::max(x, 0.0f);
    if (!std::isfinite(x)) return std::isnan(x) ? 0.0f : 1.0f;
    return std::clamp(x * (2.51f * x + 0.03f) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
}

void write_png(const std::string &path, int width, int height, const std::vector<float> &rgb, const Api &api) {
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
    std::printf("wrote %s (aniso %s, %s)\n", path.c_str(), api.version, api.binding);
}

}  // namespace cpp_host
