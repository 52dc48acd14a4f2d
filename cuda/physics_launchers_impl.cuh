#pragma once
/// \file physics_launchers_impl.cuh
/// The launchers declared in physics_launch.cuh. Included by exactly one .cu
/// per floating-point mode, with ICEDEM_PHYSICS_GETTER naming its getter.
/// The bodies are wrapped in a type of this file's anonymous namespace, so
/// the two translation units instantiate distinct kernels (each with its own
/// host-side launch function) although they run the same body.
#include "for_each.cuh"
#include "icedem/kernels/forces.hpp"
#include "icedem/kernels/integrate.hpp"
#include "icedem/kernels/neighbors.hpp"
#include "icedem/kernels/pile_update.hpp"
#include "physics_launch.cuh"
#include "read_only_loads.cuh"

#ifndef ICEDEM_PHYSICS_GETTER
#error "define ICEDEM_PHYSICS_GETTER and ICEDEM_PHYSICS_NAME before including this file"
#endif

namespace icedem {
namespace gpu {
namespace {

template <class Body>
struct Local {
  Body body;
  __device__ void operator()(int i) const { body(i); }
};
template <class Body>
Local<Body> local(const Body& b) {
  return Local<Body>{b};
}

// 128 threads for the neighbour build and the force kernel with launch
// bounds (without them the force kernel runs at a LaunchShape: see
// particle_system_gpu.cu).
constexpr int kForceBlock = 128;

void kickDriftLaunch(const ParticleView& v, const StepParams& s, double speed_mid,
                     cudaStream_t st) {
  forEachDevice(v.n_owned, local(KickDrift{v, s, speed_mid}), st);
}
// The whole owned range launches the body itself (no index load); a part
// (ForcePart) goes through its list.
template <class Body>
void plainOver(const ParticleView& v, const Body& body, const LaunchShape& shape,
               const int32_t* list, int n, cudaStream_t st) {
  if (!list)
    forEachDevice(v.n_owned, local(body), st, shape);
  else
    forEachDevice(n, local(OverList<Body>{list, body}), st, shape);
}
// Calls launch(body) with the whole force body (ComputeForcesT) over the
// loads the shape names: plain, read-only (ld.global.nc), or read-only with
// prefetch kind 1 to 4 (PrefetchLoads, read_only_loads.cuh), the last only
// where WithPrefetch (each variant is a kernel more to compile).
template <bool WithPrefetch, class Launch>
void withForceBody(const ParticleView& v, const StepParams& s, bool readonly, int prefetch,
                   const Launch& launch) {
  if constexpr (WithPrefetch) {
    if (readonly) {
      switch (prefetch) {
        case 1:
          return launch(ComputeForcesT<PrefetchLoads<1>>{v, s});
        case 2:
          return launch(ComputeForcesT<PrefetchLoads<2>>{v, s});
        case 3:
          return launch(ComputeForcesT<PrefetchLoads<3>>{v, s});
        case 4:
          return launch(ComputeForcesT<PrefetchLoads<4>>{v, s});
        default:
          break;
      }
    }
  }
  if (readonly) return launch(ComputeForcesT<ReadOnlyLoads>{v, s});
  launch(ComputeForces{v, s});
}
void computeForcesLaunch(const ParticleView& v, const StepParams& s, const LaunchShape& shape,
                         bool readonly, int prefetch, const int32_t* list, int n, cudaStream_t st) {
  withForceBody<true>(v, s, readonly, prefetch,
                      [&](const auto& body) { plainOver(v, body, shape, list, n, st); });
}
template <int MinBlocks, class Body>
void boundedOver(const ParticleView& v, const Body& body, const int32_t* list, int n,
                 cudaStream_t st) {
  if (!list)
    forEachDeviceBounded<kForceBlock, MinBlocks>(v.n_owned, local(body), st);
  else
    forEachDeviceBounded<kForceBlock, MinBlocks>(n, local(OverList<Body>{list, body}), st);
}
// split: the bond half and the contact half as two kernels, in that order
// on the stream (the same sums, fewer registers each). Otherwise the whole
// body over its loads (withForceBody); readonly never comes with split
// (launch_tuning::readKnobs refuses it), and the prefetching bodies are
// built for bounds 4 only (launch_tuning refuses them with 5 or 6: their
// spills left nothing to gain).
template <int MinBlocks>
void forcesBounded(const ParticleView& v, const StepParams& s, bool split, bool readonly,
                   int prefetch, const int32_t* list, int n, cudaStream_t st) {
  if (split && !readonly) {
    boundedOver<MinBlocks>(v, BondForceSum{v, s}, list, n, st);
    boundedOver<MinBlocks>(v, ContactForceSum{v, s}, list, n, st);
    return;
  }
  withForceBody<MinBlocks == 4>(v, s, readonly, prefetch, [&](const auto& body) {
    boundedOver<MinBlocks>(v, body, list, n, st);
  });
}
void computeForcesBoundedLaunch(const ParticleView& v, const StepParams& s, int min_blocks,
                                bool split, bool readonly, int prefetch, const int32_t* list, int n,
                                cudaStream_t st) {
  switch (min_blocks) {
    case 5:
      forcesBounded<5>(v, s, split, readonly, prefetch, list, n, st);
      break;
    case 6:
      forcesBounded<6>(v, s, split, readonly, prefetch, list, n, st);
      break;
    default:
      forcesBounded<4>(v, s, split, readonly, prefetch, list, n, st);
  }
}

void kickLaunch(const ParticleView& v, const StepParams& s, cudaStream_t st) {
  forEachDevice(v.n_owned, local(Kick{v, s}), st);
}
void advancePileLaunch(const ParticleView& v, const int32_t* touching, const int* count,
                       PileState* pile, double dt_finish, double dt_begin, cudaStream_t st) {
  forEachDevice(1, local(AdvancePile{v, touching, count, pile, dt_finish, dt_begin}), st);
}
void displacementSqLaunch(const ParticleView& v, double* out, cudaStream_t st) {
  forEachDevice(v.n_owned, local(DisplacementSq{v, out}), st);
}
void cellIndexLaunch(const ParticleView& v, const CellGridView& g, int32_t* cell, cudaStream_t st) {
  forEachDevice(v.n_total, local(CellIndex{v, g, cell}), st);
}
void buildNeighborsLaunch(const ParticleView& v, const CellGridView& g, double cutoff2,
                          cudaStream_t st) {
  forEachDevice(v.n_owned, local(BuildNeighbors{v, g, cutoff2}), st, kForceBlock);
}
void rebuildAllowanceLaunch(const ParticleView& v, const CellGridView& g, const NeighborBuild& b,
                            cudaStream_t st) {
  forEachDevice(v.n_owned, local(RebuildAllowance{v, g, b}), st, kForceBlock);
}

}  // namespace

const PhysicsLaunchers& ICEDEM_PHYSICS_GETTER() {
  static const PhysicsLaunchers launchers{
      ICEDEM_PHYSICS_NAME,  kickDriftLaunch,       computeForcesLaunch,  computeForcesBoundedLaunch,
      kickLaunch,           advancePileLaunch,     displacementSqLaunch, cellIndexLaunch,
      buildNeighborsLaunch, rebuildAllowanceLaunch};
  return launchers;
}

}  // namespace gpu
}  // namespace icedem
