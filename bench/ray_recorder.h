#pragma once
// Benchmark support: records every Embree query a thread makes, so the same rays can be
// traced again with no shading (Accelerator::Replay). The library's queries carry no
// recording code: the bench binaries are linked with ld's --wrap for Embree's four query
// functions (bench/CMakeLists.txt), and the wrappers (ray_recorder.cpp) append to the log
// of the calling thread when it has one.

#include <adaptrace/accel/accelerator.h>

namespace adaptrace::bench {

// While alive, the calling thread's queries are appended to `log`.
class RayRecording {
 public:
  explicit RayRecording(Accelerator::RayLog* log);
  ~RayRecording();
  RayRecording(const RayRecording&) = delete;
  RayRecording& operator=(const RayRecording&) = delete;
};

}  // namespace adaptrace::bench
