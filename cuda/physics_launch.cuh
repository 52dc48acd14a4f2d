#pragma once
/// \file physics_launch.cuh
/// Thin launchers of the physics bodies (integrate, forces, neighbours) with
/// plain arguments. They are compiled twice from physics_launchers_impl.cuh:
/// physics_exact.cu with --fmad=false (no fused multiply-add: the CPU's
/// -ffp-contract=off arithmetic, CPU and GPU agree to rounding of the
/// transcendental functions) and physics_fma.cu with nvcc's default
/// contraction. ParticleSystemGPU picks one at run time (ICEDEM_GPU_FMAD=1
/// selects the contracted one; docs/gpu.md gives the measured difference).
#include <cuda_runtime.h>

#include <cstdint>

#include "for_each.cuh"
#include "icedem/kernels/neighbors.hpp"
#include "icedem/kernels/step_params.hpp"
#include "icedem/particle_view.hpp"
#include "icedem/physics/pile_motion.hpp"

namespace icedem {
namespace gpu {

struct PhysicsLaunchers {
  const char* name;  ///< "exact (--fmad=false)" or "fma"
  void (*kickDrift)(const ParticleView& v, const StepParams& s, double speed_mid, cudaStream_t st);
  /// Forces of the n particles of `list` (ascending local indices), or of
  /// every owned particle when list is null (n is then ignored).
  /// \param shape  block, grid cap and L1 carveout (ICEDEM_GPU_FORCE_*; docs/gpu.md)
  /// \param readonly  the read-only arrays through ld.global.nc (read_only_loads.cuh)
  /// \param prefetch  with readonly, 1 to 4: the next bond's lines (PrefetchLoads; 0: none)
  void (*computeForces)(const ParticleView& v, const StepParams& s, const LaunchShape& shape,
                        bool readonly, int prefetch, const int32_t* list, int n, cudaStream_t st);
  /// The same with __launch_bounds__(128, min_blocks), min_blocks 4, 5 or
  /// 6: at most 128, 102 or 85 registers a thread, for more resident warps
  /// (ICEDEM_GPU_FORCE_BOUNDS; the default, docs/gpu.md). split: the bond
  /// and the contact half as two kernels (ICEDEM_GPU_FORCE_SPLIT); readonly
  /// and prefetch (not with split): as computeForces's.
  void (*computeForcesBounded)(const ParticleView& v, const StepParams& s, int min_blocks,
                               bool split, bool readonly, int prefetch, const int32_t* list, int n,
                               cudaStream_t st);
  void (*kick)(const ParticleView& v, const StepParams& s, cudaStream_t st);
  /// One thread: the pile's load over the `*count` particles of `touching`
  /// (count in device memory) and its step (AdvancePile).
  void (*advancePile)(const ParticleView& v, const int32_t* touching, const int* count,
                      PileState* pile, double dt_finish, double dt_begin, cudaStream_t st);
  /// out[i] = squared displacement since the last build, i < n_owned.
  void (*displacementSq)(const ParticleView& v, double* out, cudaStream_t st);
  /// cell[i] for i < n_total.
  void (*cellIndex)(const ParticleView& v, const CellGridView& g, int32_t* cell, cudaStream_t st);
  void (*buildNeighbors)(const ParticleView& v, const CellGridView& g, double cutoff2,
                         cudaStream_t st);
  /// slack2[i] for i < n_owned (RebuildAllowance), after buildNeighbors.
  void (*rebuildAllowance)(const ParticleView& v, const CellGridView& g, const NeighborBuild& b,
                           cudaStream_t st);
};

const PhysicsLaunchers& physicsExact();
const PhysicsLaunchers& physicsFma();

}  // namespace gpu
}  // namespace icedem
