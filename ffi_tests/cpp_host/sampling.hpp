// Sampling for the path tracer, exactly as `aniso render --integrator path` samples.
#pragma once

#include "common.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace cpp_host {

// Counter-based random numbers, exactly `aniso render`'s: SplitMix64 (Vigna's reference
// generator), whose d-th output hashes key + d * golden, keyed by the first output of a
// SplitMix64 seeded with base ^ (pixel << 32 | sample), base the first output of one seeded
// with the seed. An image does not depend on the thread count.
class Random {
  public:
    Random(std::uint64_t pixel, std::uint32_t sample) {
        std::uint64_t seed = kSeed;
        state_ = next(seed) ^ (pixel << 32 | sample);
        state_ = next(state_);  // the key: from here on, output d hashes key + d * golden
    }
    // A uniform number in [0, 1), 24 bits.
    float uniform() { return static_cast<float>(next(state_) >> 40) * (1.0f / 16777216.0f); }

  private:
    static constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ull;
    static constexpr std::uint64_t kSeed = 0x00616e69736full;  // `PathSettings::default().seed`
    static std::uint64_t next(std::uint64_t &x) {
        std::uint64_t z = (x += kGolden);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    std::uint64_t state_;
};

// A piecewise-constant density over [0, 1) proportional to the weights, and its inversion
// (the normalized CDF in double; weights all zero are sampled uniformly, with integral 0).
struct Distribution1D {
    std::vector<float> density;
    std::vector<double> cdf;
    double integral = 0.0;
    explicit Distribution1D(const std::vector<float> &weights);
    size_t bin_of(float x) const;
    // x in [0, 1), its density and its bin.
    float sample(float u, float &pdf, size_t &bin) const;
};

// The weight of a sample of density `a` against another strategy of density `b` (MIS).
float power_heuristic(float a, float b);

// A cosine-distributed direction about +y.
V3 cosine_hemisphere_up(float u1, float u2);

}  // namespace cpp_host
