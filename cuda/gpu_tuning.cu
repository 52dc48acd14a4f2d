// The CUDA backend's environment knobs (gpu_tuning.cuh). The force kernel's
// default launch and the candidates of the tuner are launch_tuning's
// (src/launch_tuning.cpp; measured in docs/benchmarks.md, GPU section).
#include "gpu_tuning.cuh"

namespace icedem {
namespace gpu {

GpuTuning GpuTuning::fromEnvironment() {
  GpuTuning t;
  t.knobs = launch_tuning::readKnobs();
  t.phys = t.knobs.fmad ? &physicsFma() : &physicsExact();
  t.profile = t.knobs.profile;
  t.force = t.knobs.shape;  // the default shape unless a knob says otherwise
  return t;
}

LaunchShape plainLaunch(const launch_tuning::ForceShape& f, int multiprocessors) {
  LaunchShape s;
  s.block = f.block;
  s.max_grid = f.blocks_per_sm * multiprocessors;
  s.carveout = f.carveout;
  return s;
}

void GpuTuning::describe(FILE* out) const {
  std::fprintf(out, "physics %s, force kernel %s (%s)\n", phys->name, force.name().c_str(),
               decided ? line.c_str() : "not launched");
}

}  // namespace gpu
}  // namespace icedem
