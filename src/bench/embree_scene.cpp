#include "bench/embree_scene.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <string>

namespace kdtrace {
namespace {

void setRay(const Ray& ray, float t_max, float& ox, float& oy, float& oz, float& dx, float& dy, float& dz,
            float& tnear, float& tfar) {
  ox = ray.origin.x;
  oy = ray.origin.y;
  oz = ray.origin.z;
  dx = ray.direction.x;
  dy = ray.direction.y;
  dz = ray.direction.z;
  tnear = 0;
  tfar = t_max;
}

// Embree's memory monitor: adds each allocation's bytes, and each free's
// (negative), to the total it is given. Embree may call it from several
// threads at once.
bool countBytes(void* total, ssize_t bytes, bool /*post*/) {
  static_cast<std::atomic<long long>*>(total)->fetch_add(bytes, std::memory_order_relaxed);
  return true;
}

}  // namespace

EmbreeScene::EmbreeScene(const Mesh& mesh, int threads) {
  std::string config = "threads=" + std::to_string(threads);
  device_ = rtcNewDevice(config.c_str());
  if (device_ == nullptr) throw std::runtime_error("Embree: cannot create a device");
  auto start = std::chrono::steady_clock::now();
  scene_ = rtcNewScene(device_);
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  // Embree reads vertices 16 bytes at a time: one float of padding at the end.
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.positions.size()));
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    vertices[3 * i] = mesh.positions[i].x;
    vertices[3 * i + 1] = mesh.positions[i].y;
    vertices[3 * i + 2] = mesh.positions[i].z;
  }
  auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangles.size()));
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) indices[3 * i + k] = mesh.triangles[i][k];
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  std::atomic<long long> bytes{0};
  rtcSetDeviceMemoryMonitorFunction(device_, countBytes, &bytes);
  rtcCommitScene(scene_);
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  rtcSetDeviceMemoryMonitorFunction(device_, nullptr, nullptr);
  bvh_bytes_ = static_cast<std::size_t>(std::max(0LL, bytes.load()));
}

EmbreeScene::~EmbreeScene() {
  rtcReleaseScene(scene_);
  rtcReleaseDevice(device_);
}

bool EmbreeSingleQueries::nearest(const Ray& ray, Hit& hit) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  setRay(ray, std::numeric_limits<float>::infinity(), rh.ray.org_x, rh.ray.org_y, rh.ray.org_z, rh.ray.dir_x,
         rh.ray.dir_y, rh.ray.dir_z, rh.ray.tnear, rh.ray.tfar);
  rh.ray.time = 0;
  rh.ray.mask = ~0u;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene_, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
  hit.t = rh.ray.tfar;
  hit.triangle = rh.hit.primID;
  // Embree's (u, v) weigh the second and third corners.
  hit.u = 1 - rh.hit.u - rh.hit.v;
  hit.v = rh.hit.u;
  return true;
}

bool EmbreeSingleQueries::occluded(const Ray& ray, float t_max) {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r;
  setRay(ray, t_max, r.org_x, r.org_y, r.org_z, r.dir_x, r.dir_y, r.dir_z, r.tnear, r.tfar);
  r.time = 0;
  r.mask = ~0u;
  r.id = 0;
  r.flags = 0;
  rtcOccluded1(scene_, &context, &r);
  return r.tfar < 0;  // Embree sets tfar to -inf when occluded
}

namespace {

// Embree's packet types and calls for a width.
template <typename RayHitType, typename RaysType, void (*IntersectCall)(const int*, RTCScene, RTCIntersectContext*, RayHitType*),
          void (*OccludedCall)(const int*, RTCScene, RTCIntersectContext*, RaysType*)>
struct EmbreePacketCalls {
  using RayHit = RayHitType;
  using Rays = RaysType;
  static constexpr auto intersect = IntersectCall;
  static constexpr auto occluded = OccludedCall;
};

template <int Width>
struct EmbreePacket;
template <>
struct EmbreePacket<4> : EmbreePacketCalls<RTCRayHit4, RTCRay4, rtcIntersect4, rtcOccluded4> {};
template <>
struct EmbreePacket<8> : EmbreePacketCalls<RTCRayHit8, RTCRay8, rtcIntersect8, rtcOccluded8> {};

// One lane of an Embree packet of rays.
template <typename Rays>
void setLane(Rays& rays, int i, const Ray& ray, float t_max) {
  setRay(ray, t_max, rays.org_x[i], rays.org_y[i], rays.org_z[i], rays.dir_x[i], rays.dir_y[i], rays.dir_z[i],
         rays.tnear[i], rays.tfar[i]);
  rays.time[i] = 0;
  rays.mask[i] = ~0u;
  rays.id[i] = static_cast<unsigned>(i);
  rays.flags[i] = 0;
}

}  // namespace

template <int Width>
void EmbreePacketWorker<Width>::traceTile(const Tile& tile, const Camera& camera, const CourseLighting& lighting,
                                          ImageCounts& counts) {
  forEachPacket<Width>(tile, camera,
                       [&](const PixelPacket<Width>& packet) { tracePacket(packet, lighting, true, counts); });
}

template <int Width>
void EmbreePacketWorker<Width>::tracePacket(const PixelPacket<Width>& packet, const CourseLighting& lighting,
                                            bool shadows, ImageCounts& counts) {
  using Packet = EmbreePacket<Width>;
  alignas(32) int valid[Width];
  alignas(32) typename Packet::RayHit primary;
  for (int i = 0; i < Width; ++i) {
    valid[i] = packet.active[i] ? -1 : 0;
    setLane(primary.ray, i, packet.rays[i], std::numeric_limits<float>::infinity());
    primary.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  Packet::intersect(valid, scene_, &context, &primary);
  alignas(32) int shadow_valid[Width];
  alignas(32) typename Packet::Rays shadow;
  for (int i = 0; i < Width; ++i) {
    shadow_valid[i] = valid[i] && primary.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID ? -1 : 0;
    counts.hits += shadow_valid[i] != 0;
  }
  if (!shadows) return;
  for (int i = 0; i < Width; ++i) {
    Hit h;
    h.t = shadow_valid[i] ? primary.ray.tfar[i] : 0;
    setLane(shadow, i, lighting.shadowRay(packet.rays[i], h), 1.0f);
  }
  rtcInitIntersectContext(&context);
  Packet::occluded(shadow_valid, scene_, &context, &shadow);
  for (int i = 0; i < Width; ++i) counts.occluded += shadow_valid[i] && shadow.tfar[i] < 0;
}

template class EmbreePacketWorker<4>;
template class EmbreePacketWorker<8>;

}  // namespace kdtrace
