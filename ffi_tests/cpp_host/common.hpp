// What every file of the host uses: the error exit and float 3-vectors with the operation
// order of glam (the Rust renderer), so that both compute the same bits.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace cpp_host {

[[noreturn]] inline void fail(const std::string &message) {
    std::fprintf(stderr, "cpp_host: error: %s\n", message.c_str());
    std::exit(2);
}

constexpr float kPi = 3.14159265f;

struct V3 {
    float x, y, z;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator*(V3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline V3 operator*(V3 a, V3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline V3 operator-(V3 a) { return {-a.x, -a.y, -a.z}; }
inline float dot(V3 a, V3 b) { return (a.x * b.x) + (a.y * b.y) + (a.z * b.z); }
inline V3 cross(V3 a, V3 b) { return {a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y}; }
inline V3 normalize(V3 v) { return v * (1.0f / std::sqrt(dot(v, v))); }

}  // namespace cpp_host
