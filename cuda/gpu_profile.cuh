#pragma once
/// \file gpu_profile.cuh
/// ICEDEM_GPU_PROFILE: wall time per ParticleSystemGPU method, printed to
/// stderr when the backend is destroyed. A Timed object synchronises the
/// stream at the end of its method, so the split is by method rather than
/// by launch (and the profile itself slows the run down).
#include <cuda_runtime.h>

#include <chrono>
#include <cstdio>

namespace icedem {
namespace gpu {

enum Method {
  kKickDrift,
  kForces,
  kKick,
  kDisplacement,
  kCounts,
  kPile,
  kNeighbors,
  kPackGhosts,
  kUnpackGhosts,
  kToHost,
  kToDevice,
  kOwnedX,
  kPackParticles,
  kReplaceOwned,
  kResizeGhosts,
  kMethods
};

using Clock = std::chrono::steady_clock;
inline double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct GpuProfile {
  bool on = false;
  double method_s[kMethods] = {};
  long long method_calls[kMethods] = {};

  /// The table, one row per method called (after a header line the caller prints).
  void report(FILE* out) const {
    static const char* const names[kMethods] = {
        "kickDrift",     "computeForces",     "kick",           "maxDisplacementSq",
        "counts",        "pileContributions", "buildNeighbors", "packGhosts",
        "unpackGhosts",  "syncToHost",        "syncToDevice",   "ownedX",
        "packParticles", "replaceOwned",      "resizeGhosts"};
    std::fprintf(out, "gpu profile: %-18s %9s %11s %11s\n", "method", "calls", "total [s]",
                 "mean [us]");
    for (int m = 0; m < kMethods; ++m)
      if (method_calls[m] > 0)
        std::fprintf(out, "gpu profile: %-18s %9lld %11.4f %11.1f\n", names[m], method_calls[m],
                     method_s[m], 1e6 * method_s[m] / static_cast<double>(method_calls[m]));
  }
};

/// Times one method call when the profile is on.
class Timed {
 public:
  Timed(GpuProfile& p, cudaStream_t stream, Method m)
      : m_p(p), m_stream(stream), m_m(m), m_t0(Clock::now()) {}
  ~Timed() {
    if (!m_p.on) return;
    cudaStreamSynchronize(m_stream);
    m_p.method_s[m_m] += secondsSince(m_t0);
    ++m_p.method_calls[m_m];
  }
  Timed(const Timed&) = delete;
  Timed& operator=(const Timed&) = delete;

 private:
  GpuProfile& m_p;
  cudaStream_t m_stream;
  Method m_m;
  Clock::time_point m_t0;
};

}  // namespace gpu
}  // namespace icedem
