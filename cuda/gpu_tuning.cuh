#pragma once
/// \file gpu_tuning.cuh
/// The CUDA backend's environment knobs (docs/gpu.md), read once when the
/// backend is made: which physics build (ICEDEM_GPU_FMAD), the profile
/// (ICEDEM_GPU_PROFILE) and the force kernel's launch (ICEDEM_GPU_FORCE_*).
/// None changes a result bit except ICEDEM_GPU_FMAD.
#include <cstdio>

#include "for_each.cuh"
#include "physics_launch.cuh"

namespace icedem {
namespace gpu {

struct GpuTuning {
  const PhysicsLaunchers* phys = nullptr;  ///< exact (default) or FMA-contracted physics
  bool profile = false;                    ///< ICEDEM_GPU_PROFILE
  int force_bounds = 0;      ///< ICEDEM_GPU_FORCE_BOUNDS (0: force_shape, no launch bounds)
  bool force_split = false;  ///< ICEDEM_GPU_FORCE_SPLIT: bond and contact halves as two kernels
  LaunchShape force_shape;   ///< ICEDEM_GPU_FORCE_BLOCK / _BLOCKS_PER_SM / _CARVEOUT

  /// The defaults with the environment's overrides; throws std::runtime_error
  /// naming the knob on a bad ICEDEM_GPU_FORCE_BOUNDS.
  static GpuTuning fromEnvironment(int multiprocessors);
  /// One line for the profile's header (device already printed by the caller).
  void describe(FILE* out) const;
};

}  // namespace gpu
}  // namespace icedem
