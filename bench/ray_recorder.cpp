#include "ray_recorder.h"

#include <embree3/rtcore.h>

namespace adaptrace::bench {
namespace {

thread_local Accelerator::RayLog* t_log = nullptr;

Ray FromEmbree(float ox, float oy, float oz, float dx, float dy, float dz, float tnear, float tfar,
               float time) {
  Ray ray;
  ray.origin = {ox, oy, oz};
  ray.direction = {dx, dy, dz};
  ray.tmin = tnear, ray.tmax = tfar, ray.time = time;
  return ray;
}
Ray FromEmbree(const RTCRay& r) {
  return FromEmbree(r.org_x, r.org_y, r.org_z, r.dir_x, r.dir_y, r.dir_z, r.tnear, r.tfar, r.time);
}
Ray Lane(const RTCRay8& r, int i) {
  return FromEmbree(r.org_x[i], r.org_y[i], r.org_z[i], r.dir_x[i], r.dir_y[i], r.dir_z[i],
                    r.tnear[i], r.tfar[i], r.time[i]);
}
// The valid lanes of a packet, as one logged packet.
std::vector<Ray> ValidLanes(const int* valid, const RTCRay8& r) {
  std::vector<Ray> rays;
  for (int i = 0; i < 8; ++i)
    if (valid[i] != 0) rays.push_back(Lane(r, i));
  return rays;
}

}  // namespace

RayRecording::RayRecording(Accelerator::RayLog* log) { t_log = log; }
RayRecording::~RayRecording() { t_log = nullptr; }

}  // namespace adaptrace::bench

// ld --wrap=f sends the library's calls of f to __wrap_f; __real_f is Embree's f.
extern "C" {
void __real_rtcIntersect1(RTCScene, RTCIntersectContext*, RTCRayHit*);
void __real_rtcOccluded1(RTCScene, RTCIntersectContext*, RTCRay*);
void __real_rtcIntersect8(const int*, RTCScene, RTCIntersectContext*, RTCRayHit8*);
void __real_rtcOccluded8(const int*, RTCScene, RTCIntersectContext*, RTCRay8*);

void __wrap_rtcIntersect1(RTCScene scene, RTCIntersectContext* context, RTCRayHit* rayhit) {
  using adaptrace::bench::t_log;
  if (t_log) t_log->closest.push_back(adaptrace::bench::FromEmbree(rayhit->ray));
  __real_rtcIntersect1(scene, context, rayhit);
}
void __wrap_rtcOccluded1(RTCScene scene, RTCIntersectContext* context, RTCRay* ray) {
  using adaptrace::bench::t_log;
  if (t_log) t_log->occlusion.push_back(adaptrace::bench::FromEmbree(*ray));
  __real_rtcOccluded1(scene, context, ray);
}
void __wrap_rtcIntersect8(const int* valid, RTCScene scene, RTCIntersectContext* context,
                          RTCRayHit8* rayhit) {
  using adaptrace::bench::t_log;
  if (t_log) t_log->packets.push_back(adaptrace::bench::ValidLanes(valid, rayhit->ray));
  __real_rtcIntersect8(valid, scene, context, rayhit);
}
void __wrap_rtcOccluded8(const int* valid, RTCScene scene, RTCIntersectContext* context,
                         RTCRay8* ray) {
  using adaptrace::bench::t_log;
  if (t_log) t_log->occlusion_packets.push_back(adaptrace::bench::ValidLanes(valid, *ray));
  __real_rtcOccluded8(valid, scene, context, ray);
}
}
