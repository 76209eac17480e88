#include "sampling.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace cpp_host {

Distribution1D::Distribution1D(const std::vector<float> &weights)
    : density(weights.size(), 1.0f), cdf(weights.size() + 1, 0.0) {
    const double n = static_cast<double>(weights.size());
    for (size_t i = 0; i < weights.size(); i++) cdf[i + 1] = cdf[i] + std::max(weights[i], 0.0f) / n;
    integral = cdf.back();
    for (size_t i = 0; i <= weights.size(); i++) cdf[i] = integral > 0.0 ? cdf[i] / integral : static_cast<double>(i) / n;
    if (integral > 0.0)
        for (size_t i = 0; i < weights.size(); i++) density[i] = static_cast<float>(std::max(weights[i], 0.0f) / integral);
}

size_t Distribution1D::bin_of(float x) const {
    return std::min(static_cast<size_t>(x * static_cast<float>(density.size())), density.size() - 1);
}

float Distribution1D::sample(float u, float &pdf, size_t &bin) const {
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

float power_heuristic(float a, float b) {
    const float a2 = a * a, b2 = b * b;
    if (a2 + b2 > 0.0f && std::isfinite(a2 + b2)) return a2 / (a2 + b2);
    return a > b ? 1.0f : 0.0f;
}

V3 cosine_hemisphere_up(float u1, float u2) {
    const float r = std::sqrt(u1), phi = 2.0f * kPi * u2;
    return normalize(V3{r * std::cos(phi), std::sqrt(std::max(1.0f - u1, 0.0f)), r * std::sin(phi)});
}

}  // namespace cpp_host
