#include "embree.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace cpp_host {

namespace {

void embree_error(void *, RTCError code, const char *message) {
    fail("Embree error " + std::to_string(static_cast<int>(code)) + ": " + (message ? message : ""));
}

void attach(RTCDevice device, RTCScene scene, const Mesh &mesh, unsigned id) {
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto *vertices = static_cast<float *>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, mesh.vertices.size() / 3));
    auto *indices = static_cast<unsigned *>(
        rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, mesh.indices.size() / 3));
    std::copy(mesh.vertices.begin(), mesh.vertices.end(), vertices);
    std::copy(mesh.indices.begin(), mesh.indices.end(), indices);
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(scene, geometry, id);
    rtcReleaseGeometry(geometry);
}

// Lane `lane` of a packet as a single ray.
RTCRay lane_ray(const RTCRay16 &ray, int lane) {
    return {ray.org_x[lane], ray.org_y[lane], ray.org_z[lane], ray.tnear[lane], ray.dir_x[lane], ray.dir_y[lane],
            ray.dir_z[lane], 0.0f, ray.tfar[lane], ray.mask[lane], 0, 0};
}

}  // namespace

Embree::Embree(const std::vector<Mesh> &meshes) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) fail("rtcNewDevice failed");
    rtcSetDeviceErrorFunction(device_, embree_error, nullptr);
    scene_ = rtcNewScene(device_);
    rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
    for (size_t id = 0; id < meshes.size(); id++) attach(device_, scene_, meshes[id], static_cast<unsigned>(id));
    rtcCommitScene(scene_);
}

Embree::~Embree() {
    if (scene_) rtcReleaseScene(scene_);
    if (device_) rtcReleaseDevice(device_);
}

bool Embree::native_packets() const {
    return rtcGetDeviceProperty(device_, RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) != 0;
}

RTCRay unbounded_ray(V3 origin, V3 direction) {
    return {origin.x, origin.y, origin.z, 0.0f, direction.x, direction.y, direction.z, 0.0f, INFINITY, 0xffffffffu, 0, 0};
}

unsigned intersect1(RTCScene scene, const RTCRay &ray, float &distance) {
    RTCRayHit query{};
    query.ray = ray;
    query.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    query.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &query);
    distance = query.ray.tfar;
    return query.hit.geomID;
}

bool occluded1(RTCScene scene, const RTCRay &ray) {
    RTCRay shadow = ray;
    rtcOccluded1(scene, &shadow);
    return shadow.tfar == -INFINITY;
}

void set_lane(RTCRay16 &ray, int lane, V3 origin, V3 direction) {
    ray.org_x[lane] = origin.x, ray.org_y[lane] = origin.y, ray.org_z[lane] = origin.z;
    ray.dir_x[lane] = direction.x, ray.dir_y[lane] = direction.y, ray.dir_z[lane] = direction.z;
    ray.tnear[lane] = 0.0f, ray.tfar[lane] = INFINITY, ray.mask[lane] = 0xffffffffu;
}

void intersect16(RTCScene scene, bool native, const int *valid, RTCRayHit16 &query) {
    if (native) {
        rtcIntersect16(valid, scene, &query);
        return;
    }
    for (int lane = 0; lane < 16; lane++) {
        if (!valid[lane]) continue;
        query.hit.geomID[lane] = intersect1(scene, lane_ray(query.ray, lane), query.ray.tfar[lane]);
    }
}

void occluded16(RTCScene scene, bool native, const int *valid, RTCRay16 &ray) {
    if (native) {
        rtcOccluded16(valid, scene, &ray);
        return;
    }
    for (int lane = 0; lane < 16; lane++) {
        if (!valid[lane]) continue;
        if (occluded1(scene, lane_ray(ray, lane))) ray.tfar[lane] = -INFINITY;
    }
}

}  // namespace cpp_host
