#include "environment.hpp"

#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <stb/stb_image.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>

namespace cpp_host {

namespace {

// RGB floats per texel of an image file, and its size.
struct Texels {
    int width = 0, height = 0;
    std::vector<float> rgb;
};

bool has_suffix_ignoring_case(const std::string &name, const std::string &suffix) {
    if (name.size() < suffix.size()) return false;
    std::string tail = name.substr(name.size() - suffix.size());
    std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return std::tolower(c); });
    return tail == suffix;
}

Texels read_hdr(const std::string &name) {
    Texels texels;
    int channels = 0;
    float *data = stbi_loadf(name.c_str(), &texels.width, &texels.height, &channels, 3);
    if (!data) fail("cannot read environment " + name + ": " + stbi_failure_reason());
    texels.rgb.assign(data, data + static_cast<size_t>(texels.width) * texels.height * 3);
    stbi_image_free(data);
    return texels;
}

// Any EXR (scan lines or tiles, half or float): R, G, B of the data window as float; a missing
// channel reads as 0.
Texels read_exr(const std::string &name) {
    Texels texels;
    try {
        Imf::InputFile file(name.c_str());
        const Imath::Box2i window = file.header().dataWindow();
        texels.width = window.max.x - window.min.x + 1;
        texels.height = window.max.y - window.min.y + 1;
        texels.rgb.assign(static_cast<size_t>(texels.width) * texels.height * 3, 0.0f);
        Imf::FrameBuffer frame;
        const size_t pixel = 3 * sizeof(float), row = pixel * static_cast<size_t>(texels.width);
        const char *channels[] = {"R", "G", "B"};
        for (size_t k = 0; k < 3; k++)
            frame.insert(channels[k], Imf::Slice::Make(Imf::FLOAT, texels.rgb.data() + k, window, pixel, row));
        file.setFrameBuffer(frame);
        file.readPixels(window.min.y, window.max.y);
    } catch (const std::exception &e) {
        fail("cannot read environment " + name + ": " + e.what());
    }
    return texels;
}

// The texels as vectors; each value must be finite and >= 0.
std::vector<V3> checked_texels(const std::string &name, const std::vector<float> &values) {
    std::vector<V3> rgb;
    for (size_t i = 0; i < values.size(); i += 3) {
        for (size_t k = 0; k < 3; k++) {
            if (!(std::isfinite(values[i + k]) && values[i + k] >= 0.0f))
                fail("environment " + name + ": texel " + std::to_string(i + k) + " is " +
                     std::to_string(values[i + k]) + ", not a finite value >= 0");
        }
        rgb.push_back({values[i], values[i + 1], values[i + 2]});
    }
    return rgb;
}

}  // namespace

Environment::Environment(int width, int height, std::vector<V3> texels)
    : width_(width), height_(height), rgb_(std::move(texels)) {
    std::vector<float> row_integrals;
    for (int y = 0; y < height_; y++) {
        const float sin_theta = std::sin(kPi * (static_cast<float>(y) + 0.5f) / static_cast<float>(height_));
        std::vector<float> weights(static_cast<size_t>(width_));
        for (int x = 0; x < width_; x++) {
            const V3 c = rgb_[static_cast<size_t>(y) * width_ + x];
            weights[x] = std::max(0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z, 0.0f) * sin_theta;
        }
        rows_.emplace_back(std::move(weights));
        row_integrals.push_back(static_cast<float>(rows_.back().integral));
    }
    marginal_ = Distribution1D(row_integrals);
}

Environment Environment::studio() {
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
            V3 softbox = inside(30, 55, 20, 55)    ? V3{14, 14, 14}
                         : inside(45, 80, 190, 250) ? V3{3.0f, 3.1f, 3.4f}
                         : inside(4, 16, 80, 280)   ? V3{5, 5, 5}
                                                    : V3{0, 0, 0};
            rgb.push_back(dome + softbox);
        }
    }
    return Environment(width, height, std::move(rgb));
}

Environment Environment::load(const std::string &name) {
    if (name == "studio") return studio();
    Texels texels;
    if (has_suffix_ignoring_case(name, ".hdr")) texels = read_hdr(name);
    else if (has_suffix_ignoring_case(name, ".exr")) texels = read_exr(name);
    else fail("--env must be studio or a .hdr or .exr file, got " + name);
    if (texels.width < 1 || texels.height < 1) fail("environment " + name + " has no texels");
    return Environment(texels.width, texels.height, checked_texels(name, texels.rgb));
}

V3 Environment::lookup(V3 d, float &pdf) const {
    d = normalize(d);
    const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
    float phi = std::atan2(d.z, d.x);
    if (phi < 0.0f) phi += 2.0f * kPi;
    const float u = phi / (2.0f * kPi), v = theta / kPi;
    const size_t row = marginal_.bin_of(v), column = rows_[row].bin_of(u);
    const float s = std::sqrt(d.x * d.x + d.z * d.z);
    pdf = s > 0.0f ? marginal_.density[row] * rows_[row].density[column] / (2.0f * kPi * kPi * s) : 0.0f;
    return rgb_[row * static_cast<size_t>(width_) + column];
}

bool Environment::sample(float u1, float u2, V3 &direction, V3 &value, float &pdf) const {
    float pdf_v, pdf_u;
    size_t row, column;
    const float v = marginal_.sample(u1, pdf_v, row);
    const float u = rows_[row].sample(u2, pdf_u, column);
    const float theta = v * kPi, phi = u * 2.0f * kPi, s = std::sin(theta);
    if (!(s > 0.0f && pdf_v * pdf_u > 0.0f)) return false;
    direction = {s * std::cos(phi), std::cos(theta), s * std::sin(phi)};
    value = rgb_[row * static_cast<size_t>(width_) + column];
    pdf = pdf_v * pdf_u / (2.0f * kPi * kPi * s);
    return true;
}

}  // namespace cpp_host
