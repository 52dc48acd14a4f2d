// The force kernel's launch, measured at the first force evaluation
// (docs/gpu.md, "Launch shapes"). The decision (precedence, cache, choice)
// is launch_tuning's plain C++ (src/launch_tuning.cpp); this file launches
// and times.
//
// The force kernel is not a pure function of the state into the force
// arrays: it updates the bond states, the contact and pile-contact
// histories and the bond status in place (kernels/forces.hpp). So every
// timed launch runs on a scratch view whose every array is a device copy of
// the run's, refreshed from the run's before each launch: each candidate
// times the same work, the real state is never written, and the run goes on
// from it with the chosen shape as if nothing had been timed. Every shape
// computes each particle in one thread, alone, with the same instructions'
// arithmetic (--fmad=false): the same bits whatever is chosen
// (GpuBackend.TunedLaunchGivesTheSameBits).
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "gpu_device.cuh"

namespace icedem {

using launch_tuning::ForceShape;

void ParticleSystemGPU::Device::launchForces(const ForceShape& shape, const ParticleView& base,
                                             const StepParams& s, const int32_t* list, int n) {
  // The bond copies shared or not is the view's (kernels/bond_copies.hpp).
  ParticleView view = base;
  view.bond_parity = shape.once ? bond_parity : -1;
  if (shape.bounds > 0)
    phys->computeForcesBounded(view, s, shape.bounds, shape.split, shape.readonly, shape.prefetch,
                               list, n, stream);
  else
    phys->computeForces(view, s, gpu::plainLaunch(shape, prop.multiProcessorCount), shape.readonly,
                        shape.prefetch, list, n, stream);
}

std::vector<std::vector<double>> ParticleSystemGPU::Device::timeForceShapes(
    const StepParams& s, const std::vector<ForceShape>& shapes) {
  const int n = v.n_owned;
  if (n == 0) return {};
  // Both bond copies level, so that every candidate times the same work.
  settleBonds();
  // The scratch view: a copy of every mirrored array (the whole view).
  struct Copy {
    void* dst;
    const void* src;
    size_t bytes;
  };
  std::vector<Copy> copies;
  ParticleView sv = v;
  ParticleStore dummy;
  bool ok = true;
  gpu::forEachArray(dummy, sv, [&](auto& hv, auto*& dp, int per, bool) {
    using T = typename std::decay_t<decltype(hv)>::value_type;
    if (!ok || !dp) return;
    const size_t bytes = cap * static_cast<size_t>(per) * sizeof(T);
    T* q = nullptr;
    if (cudaMalloc(&q, bytes) != cudaSuccess) {
      cudaGetLastError();  // not sticky: clear it, and time nothing
      ok = false;
      return;
    }
    copies.push_back(Copy{q, dp, bytes});
    dp = q;
  });
  std::vector<std::vector<double>> times;
  if (ok) {
    cudaEvent_t e0 = nullptr, e1 = nullptr;
    ICEDEM_CUDA_CHECK(cudaEventCreate(&e0));
    ICEDEM_CUDA_CHECK(cudaEventCreate(&e1));
    times.resize(shapes.size());
    for (size_t k = 0; k < shapes.size(); ++k)
      for (int r = 0; r < launch_tuning::kWarmupLaunches + launch_tuning::kTimedLaunches; ++r) {
        for (const Copy& c : copies)
          ICEDEM_CUDA_CHECK(
              cudaMemcpyAsync(c.dst, c.src, c.bytes, cudaMemcpyDeviceToDevice, stream));
        ICEDEM_CUDA_CHECK(cudaEventRecord(e0, stream));
        launchForces(shapes[k], sv, s, nullptr, n);
        ICEDEM_CUDA_CHECK(cudaEventRecord(e1, stream));
        ICEDEM_CUDA_CHECK(cudaEventSynchronize(e1));
        float ms = 0.0f;
        ICEDEM_CUDA_CHECK(cudaEventElapsedTime(&ms, e0, e1));
        if (r >= launch_tuning::kWarmupLaunches) times[k].push_back(static_cast<double>(ms));
      }
    ICEDEM_CUDA_CHECK(cudaEventDestroy(e0));
    ICEDEM_CUDA_CHECK(cudaEventDestroy(e1));
  } else {
    std::fprintf(stderr,
                 "gpu tuning: device %d: no memory for a scratch copy of the state; the force "
                 "kernel keeps its default launch\n",
                 device);
  }
  sync();
  for (const Copy& c : copies) ICEDEM_CUDA_CHECK(cudaFree(c.dst));
  return times;
}

void ParticleSystemGPU::Device::tuneForces(const StepParams& s) {
  launch_tuning::CacheKey key;
  key.device = prop.name;
  key.cc_major = prop.major;
  key.cc_minor = prop.minor;
  key.multiprocessors = prop.multiProcessorCount;
  key.size_bucket = launch_tuning::sizeBucket(v.n_owned);
  key.arithmetic = phys->name;
  key.build = launch_tuning::buildId();
  const auto clock = [] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
  const launch_tuning::Decision dec = launch_tuning::decide(
      tune.knobs, key,
      [&](const std::vector<ForceShape>& shapes) { return timeForceShapes(s, shapes); }, clock);
  tune.force = dec.shape;
  tune.decided = true;
  tune.line = launch_tuning::describe(dec);
  std::fprintf(stderr, "%s [device %d, %d particles]\n", tune.line.c_str(), device, v.n_owned);
  std::fflush(stderr);
}

}  // namespace icedem
