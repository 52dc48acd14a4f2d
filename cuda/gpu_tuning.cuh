#pragma once
/// \file gpu_tuning.cuh
/// The CUDA backend's environment knobs (docs/gpu.md), read and validated
/// once when the backend is made (launch_tuning::readKnobs, plain C++): which
/// physics build (ICEDEM_GPU_FMAD), the profile (ICEDEM_GPU_PROFILE), the
/// tuner (ICEDEM_GPU_TUNE, ICEDEM_GPU_TUNE_CACHE) and explicit force-kernel
/// launches (ICEDEM_GPU_FORCE_*, which override the tuner). None changes a
/// result bit except ICEDEM_GPU_FMAD.
#include <cstdio>
#include <string>

#include "for_each.cuh"
#include "icedem/launch_tuning.hpp"
#include "physics_launch.cuh"

namespace icedem {
namespace gpu {

struct GpuTuning {
  const PhysicsLaunchers* phys = nullptr;  ///< exact (default) or FMA-contracted physics
  bool profile = false;                    ///< ICEDEM_GPU_PROFILE
  launch_tuning::Knobs knobs;              ///< the environment, validated
  /// The force kernel's launch in use: the knobs' or the default until the
  /// tuner decided (at the first force evaluation, gpu_autotune.cu).
  launch_tuning::ForceShape force;
  bool decided = false;  ///< force is final (tuned, cached, or not to be tuned)
  std::string line;      ///< the decision, as printed (launch_tuning::describe)

  /// The environment's knobs; throws ConfigError naming a knob with a bad value.
  static GpuTuning fromEnvironment();
  /// One line for the profile's header (device already printed by the caller).
  void describe(FILE* out) const;
};

/// LaunchShape of a shape without launch bounds on a device of `multiprocessors`.
LaunchShape plainLaunch(const launch_tuning::ForceShape& f, int multiprocessors);

}  // namespace gpu
}  // namespace icedem
