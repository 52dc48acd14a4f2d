// The CUDA backend's glue (cuda/*.cu but the physics launchers, which
// fake_physics_*.cpp build) compiled by the host compiler against the
// emulated CUDA runtime and CUB in this folder (see cuda_runtime.h here), as
// one translation unit.
#include "../../../cuda/gpu_autotune.cu"
#include "../../../cuda/gpu_feed.cu"
#include "../../../cuda/gpu_ghosts.cu"
#include "../../../cuda/gpu_migration.cu"
#include "../../../cuda/gpu_neighbors.cu"
#include "../../../cuda/gpu_tuning.cu"
#include "../../../cuda/particle_system_gpu.cu"
