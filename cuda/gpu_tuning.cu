// The CUDA backend's environment knobs (gpu_tuning.cuh).
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "gpu_tuning.cuh"

namespace icedem {
namespace gpu {

namespace {

// The force kernel's launch by default (docs/benchmarks.md, GPU section).
// With the slot-major layout every slot access is coalesced and the kernel
// is latency-bound: more resident warps pay, even at the price of spills.
// Measured on an H100 (Bohai, 2026-12-15): __launch_bounds__(128, 4), at
// most 128 registers a thread and 16 warps per SM, 1.33 ms; 128 threads
// without bounds (162 registers, 12 warps) 1.50 ms; 192 threads and one
// block per SM (the best of the particle-major layout) 2.54 ms.
// kForceBoundsDefault: minimum resident blocks of 128 threads per SM
// (4, 5 or 6), 0: no launch bounds, the LaunchShape below.
constexpr int kForceBoundsDefault = 4;
// Without bounds: threads per block, blocks per multiprocessor at most (0:
// no cap), the shared-memory carveout in percent (-1: the driver's choice).
constexpr int kForceBlockDefault = 128;
constexpr int kForceBlocksPerSmDefault = 0;
constexpr int kForceCarveoutDefault = -1;

bool envFlag(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::strcmp(v, "0") != 0;
}

}  // namespace

GpuTuning GpuTuning::fromEnvironment(int multiprocessors) {
  GpuTuning t;
  t.phys = envFlag("ICEDEM_GPU_FMAD") ? &physicsFma() : &physicsExact();
  t.profile = envFlag("ICEDEM_GPU_PROFILE");
  t.force_split = envFlag("ICEDEM_GPU_FORCE_SPLIT");
  t.force_bounds = kForceBoundsDefault;
  if (const char* b = std::getenv("ICEDEM_GPU_FORCE_BOUNDS")) {
    const std::string v = b;
    if (v != "0" && v != "4" && v != "5" && v != "6")
      throw std::runtime_error("ICEDEM_GPU_FORCE_BOUNDS = \"" + v +
                               "\": must be 0 (no launch bounds) or 4, 5, 6 (resident blocks of "
                               "128 threads per multiprocessor); unset it for the default (" +
                               std::to_string(kForceBoundsDefault) + ")");
    t.force_bounds = std::stoi(v);
  }
  // The force kernel's launch (docs/gpu.md, measured in docs/benchmarks.md).
  t.force_shape.block = kForceBlockDefault;
  t.force_shape.max_grid = kForceBlocksPerSmDefault * multiprocessors;
  t.force_shape.carveout = kForceCarveoutDefault;
  if (const char* b = std::getenv("ICEDEM_GPU_FORCE_BLOCK")) {
    const int k = std::atoi(b);
    if (k >= 32 && k <= 1024 && k % 32 == 0) t.force_shape.block = k;
  }
  if (const char* b = std::getenv("ICEDEM_GPU_FORCE_BLOCKS_PER_SM")) {
    const int k = std::atoi(b);
    if (k >= 0 && k <= 64) t.force_shape.max_grid = k * multiprocessors;
  }
  if (const char* b = std::getenv("ICEDEM_GPU_FORCE_CARVEOUT")) {
    const int k = std::atoi(b);
    if (k >= -1 && k <= 100) t.force_shape.carveout = k;
  }
  return t;
}

void GpuTuning::describe(FILE* out) const {
  std::fprintf(out,
               "physics %s, force kernel launch bounds (128, %d)%s, block %d, grid cap %d, "
               "carveout %d\n",
               phys->name, force_bounds, force_split && force_bounds > 0 ? " split in two" : "",
               force_bounds > 0 ? 128 : force_shape.block, force_shape.max_grid,
               force_shape.carveout);
}

}  // namespace gpu
}  // namespace icedem
