// Embree 4: the device and scene of the host's meshes, single rays and 16-ray packets.
#pragma once

#include "common.hpp"
#include "tessellation.hpp"

#include <embree4/rtcore.h>

#include <vector>

namespace cpp_host {

// A committed scene of triangle meshes, geometry id = index in `meshes`.
class Embree {
  public:
    explicit Embree(const std::vector<Mesh> &meshes);
    ~Embree();
    Embree(const Embree &) = delete;
    Embree &operator=(const Embree &) = delete;
    RTCScene scene() const { return scene_; }
    // Whether this CPU traces 16-ray packets natively.
    bool native_packets() const;

  private:
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
};

// The unbounded ray from `origin` along `direction`.
RTCRay unbounded_ray(V3 origin, V3 direction);

// The nearest hit of `ray`: its geometry id (RTC_INVALID_GEOMETRY_ID for none) and distance.
unsigned intersect1(RTCScene scene, const RTCRay &ray, float &distance);

// Whether anything blocks `ray`.
bool occluded1(RTCScene scene, const RTCRay &ray);

// Lane `lane` of a packet: the unbounded ray from `origin` along `direction`.
void set_lane(RTCRay16 &ray, int lane, V3 origin, V3 direction);

// The nearest hits of a packet's valid rays: one rtcIntersect16 where Embree traces 16-ray
// packets natively (`native`), else one rtcIntersect1 per valid ray.
void intersect16(RTCScene scene, bool native, const int *valid, RTCRayHit16 &query);

// Occlusion of a packet's valid rays (tfar = -inf where blocked), as `intersect16`.
void occluded16(RTCScene scene, bool native, const int *valid, RTCRay16 &ray);

}  // namespace cpp_host
