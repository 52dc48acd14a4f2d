#pragma once
/// \file gpu_device.cuh
/// The device side of ParticleSystemGPU (particle_system_gpu.hpp): the
/// mirrors, the work buffers of the step, the neighbour pipeline, ghost
/// staging and migration, and the small helpers they share. Included by the
/// backend's .cu files only, which are split by job: particle_system_gpu.cu
/// (construction, whole-state copies, the step), gpu_neighbors.cu (the
/// neighbour-list pipeline), gpu_ghosts.cu (ghost staging), gpu_migration.cu
/// (the rebuild's migration), gpu_tuning.cu (environment knobs),
/// gpu_autotune.cu (the force kernel's launch, measured).
#include <cuda_runtime.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "cuda_check.cuh"
#include "for_each.cuh"
#include "gpu_buffers.cuh"
#include "gpu_layout.cuh"
#include "gpu_profile.cuh"
#include "gpu_tuning.cuh"
#include "particle_system_gpu.hpp"
#include "physics_launch.cuh"

namespace icedem {

struct ParticleSystemGPU::Device {
  int device = 0;
  cudaDeviceProp prop{};
  cudaStream_t stream = nullptr;
  const gpu::PhysicsLaunchers* phys = nullptr;  ///< tune.phys
  gpu::GpuTuning tune;                          ///< the environment's knobs, read once
  gpu::GpuProfile prof;                         ///< ICEDEM_GPU_PROFILE

  ParticleView v;        ///< device pointers (capacity `cap` particles), current counts
  size_t cap = 0;        ///< particles the mirrors can hold
  bool current = false;  ///< the device holds the authoritative state
  /// The shared bond copies (kernels/bond_copies.hpp, shapes "...o"): the
  /// parity of the next step's force evaluation, and whether a step has left
  /// one copy of a bond behind since the last settleBonds.
  int bond_parity = 0;
  bool bonds_split = false;

  gpu::DeviceArray<int32_t> local_of_gid, cell_idx, sorted_idx, cell_start, sel_idx;
  gpu::DeviceArray<uint32_t> cell, sorted_cell;
  gpu::DeviceArray<double> scratch, reduce_out;
  gpu::DeviceArray<int64_t> sums;
  /// tallyCounts' sums since takeCounts (StepCountsBody's order), zeroed by it.
  gpu::DeviceArray<int64_t> tally;
  /// The pile (StepParams::pile points here), advanced on the device by
  /// advancePile or written by setPileState; staged through the pinned copy.
  gpu::DeviceArray<PileState> pile_state;
  gpu::PinnedArray<PileState> h_pile_state;
  gpu::DeviceArray<int> num_selected;
  gpu::DeviceArray<unsigned char> temp;
  gpu::DeviceArray<PileContribution> pile;
  gpu::PinnedArray<double> h_reduce;
  gpu::PinnedArray<int64_t> h_sums;
  gpu::PinnedArray<PileContribution> h_pile;

  /// Ghost index lists (two: left and right), uploaded when they change.
  struct GhostIndex {
    std::vector<int32_t> host;
    gpu::DeviceArray<int32_t> dev;
    bool valid = false;
  } ghost_index[2];
  int ghost_next = 0;
  /// Ghost records per side (0 left, 1 right) on the device, handed to a
  /// CUDA-aware MPI or staged through the pinned buffers.
  gpu::DeviceArray<double> ghost_side_out[2], ghost_side_in[2];
  gpu::PinnedArray<double> ghost_pinned_out[2], ghost_pinned_in[2];
  bool refresh_on_device = false;  ///< run.cuda_aware_mpi: MPI reads the device buffers

  /// The force parts (ForcePart) of the last build: 0 Interior, 1 Halo;
  /// their marks (MarkHaloDependent) and compacted lists.
  gpu::DeviceArray<int32_t> part_mark[2], part_list[2];
  int part_count[2] = {0, 0};

  // Rebuild staging: transposes of whole-state copies, migration.
  gpu::DeviceArray<unsigned char> stage;  ///< one array's worth, slot-major <-> particle-major
  gpu::DeviceArray<int32_t> move_idx;     ///< packed or kept local indices
  gpu::DeviceArray<double> records;       ///< migration records on the device
  gpu::PinnedArray<int32_t> move_idx_pinned;
  gpu::PinnedArray<double> records_pinned, x_pinned;
  gpu::DeviceArray<int64_t> feed_list[3];  ///< a feed event's lists (FeedEditLists)
  gpu::PinnedArray<int64_t> feed_pinned[3];
  gpu::DeviceArray<int32_t> feed_marks;  ///< ClearMark per owned particle
  gpu::PinnedArray<int32_t> feed_marks_pinned;
  std::vector<double> x_host;           ///< ownedX()
  std::vector<int32_t> nbr_count_host;  ///< neighborCounts(), from the last build

  int64_t last_touching = -1;  ///< from counts() since the last computeForces, else -1

  double to_host_s = 0, to_device_s = 0, sync_bytes = 0;
  long long copies_to_host = 0, copies_to_device = 0;

  void sync() { ICEDEM_CUDA_CHECK(cudaStreamSynchronize(stream)); }

  /// CUB's two-phase call: size query, then the call with scratch space.
  template <class Call>
  void cub(Call&& call) {
    size_t bytes = 0;
    ICEDEM_CUDA_CHECK(call(static_cast<void*>(nullptr), bytes));
    void* t = temp.reserve(std::max<size_t>(bytes, 1));
    ICEDEM_CUDA_CHECK(call(t, bytes));
  }

  void release() {
    ParticleStore dummy;
    gpu::forEachArray(dummy, v, [](auto&, auto*& dp, int, bool) {
      if (dp) cudaFree(dp);
      dp = nullptr;
    });
    cap = 0;
  }

  /// Capacity for n_total particles with headroom; slot indices (k*cap + i)
  /// must stay below 2^31.
  static size_t capacityFor(int n_total) {
    const size_t want = static_cast<size_t>(n_total) + static_cast<size_t>(n_total) / 4 + 1024;
    if (want * static_cast<size_t>(kMaxNeighbors) > 0x7FFFFFFFu)
      throw std::runtime_error("CUDA backend: " + std::to_string(n_total) +
                               " particles on one rank exceed the slot index range (about " +
                               std::to_string(0x7FFFFFFF / kMaxNeighbors / 5 * 4) +
                               "); run on more ranks");
    return want;
  }

  /// Mirrors big enough for n_total particles (contents lost on growth, so
  /// only called before a whole-state upload).
  void ensureCapacity(int n_total) {
    if (static_cast<size_t>(n_total) <= cap && cap > 0) return;
    release();
    const size_t want = capacityFor(n_total);
    ParticleStore dummy;
    gpu::forEachArray(dummy, v, [&](auto& hv, auto*& dp, int per, bool) {
      using T = typename std::decay_t<decltype(hv)>::value_type;
      ICEDEM_CUDA_CHECK(cudaMalloc(&dp, want * static_cast<size_t>(per) * sizeof(T)));
    });
    cap = want;
    v.slot_stride = static_cast<int>(cap);
  }

  /// Mirrors big enough for n_total particles, keeping the current owned
  /// and ghost rows (migration arrivals, more ghosts).
  void grow(int n_total) {
    if (static_cast<size_t>(n_total) <= cap && cap > 0) return;
    const size_t want = capacityFor(n_total);
    sync();
    ParticleStore dummy;
    gpu::forEachArray(dummy, v, [&](auto& hv, auto*& dp, int per, bool owned) {
      using T = typename std::decay_t<decltype(hv)>::value_type;
      T* np = nullptr;
      ICEDEM_CUDA_CHECK(cudaMalloc(&np, want * static_cast<size_t>(per) * sizeof(T)));
      const size_t rows = static_cast<size_t>(owned ? v.n_owned : v.n_total);
      if (rows > 0 && dp)
        ICEDEM_CUDA_CHECK(cudaMemcpy2DAsync(np, want * sizeof(T), dp, cap * sizeof(T),
                                            rows * sizeof(T), static_cast<size_t>(per),
                                            cudaMemcpyDeviceToDevice, stream));
      sync();
      if (dp) ICEDEM_CUDA_CHECK(cudaFree(dp));
      dp = np;
    });
    cap = want;
    v.slot_stride = static_cast<int>(cap);
  }

  /// Device words to a host vector through a pinned buffer (synchronises).
  void toHost(const double* dev, size_t words, gpu::PinnedArray<double>& pinned,
              std::vector<double>& out) {
    out.resize(words);
    if (words == 0) return;
    double* pin = pinned.reserve(words);
    ICEDEM_CUDA_CHECK(
        cudaMemcpyAsync(pin, dev, words * sizeof(double), cudaMemcpyDeviceToHost, stream));
    sync();
    std::memcpy(out.data(), pin, words * sizeof(double));
  }

  /// A host vector to a device buffer through a pinned buffer; returns the
  /// device copy (the copy is queued on the stream).
  template <class T>
  T* toDevice(const std::vector<T>& host, gpu::PinnedArray<T>& pinned, gpu::DeviceArray<T>& dev) {
    const size_t n = std::max<size_t>(host.size(), 1);
    T* pin = pinned.reserve(n);
    T* out = dev.reserve(n);
    sync();  // the pinned and device buffers may still feed earlier work
    if (!host.empty()) {
      std::memcpy(pin, host.data(), host.size() * sizeof(T));
      ICEDEM_CUDA_CHECK(
          cudaMemcpyAsync(out, pin, host.size() * sizeof(T), cudaMemcpyHostToDevice, stream));
    }
    return out;
  }

  /// Packs the ghost records of idx into the device buffer of `side`
  /// (queued on the stream, not synchronised).
  double* packGhostRecords(int side, const std::vector<int32_t>& idx);
  /// Unpacks n ghost records at `in` (device memory) into the ghosts
  /// from `first` (queued).
  void unpackGhostRecords(int first, int n, const double* in);

  /// The force kernel in `shape` over `view` (gpu_autotune.cu): the n
  /// particles of `list`, or every owned one when list is null.
  void launchForces(const launch_tuning::ForceShape& shape, const ParticleView& view,
                    const StepParams& s, const int32_t* list, int n);
  /// Launch times [ms] of each shape over every owned particle, each launch
  /// from a scratch copy of the whole state (the real one is not touched);
  /// empty when there is nothing or no memory to time with.
  std::vector<std::vector<double>> timeForceShapes(
      const StepParams& s, const std::vector<launch_tuning::ForceShape>& shapes);
  /// Decides tune.force once, before the first force evaluation (the
  /// precedence of launch_tuning.hpp), and prints the decision.
  void tuneForces(const StepParams& s);
  /// Brings every bond's two copies level (SettleBondCopies) when a step
  /// with shared copies left one behind; queued. Called before anything but
  /// the force kernel reads or moves the bond arrays: the host's copy,
  /// migration, feed events, the rebuild's partner refresh, the tuner, and
  /// a force evaluation that does not share the copies.
  void settleBonds();

  const int32_t* ghostIndex(const std::vector<int32_t>& idx) {
    for (GhostIndex& g : ghost_index)
      if (g.valid && g.host.size() == idx.size() &&
          std::memcmp(g.host.data(), idx.data(), idx.size() * sizeof(int32_t)) == 0)
        return g.dev.p;
    GhostIndex& g = ghost_index[ghost_next];
    ghost_next = 1 - ghost_next;
    g.host = idx;
    g.dev.reserve(idx.size());
    ICEDEM_CUDA_CHECK(cudaMemcpyAsync(g.dev.p, idx.data(), idx.size() * sizeof(int32_t),
                                      cudaMemcpyHostToDevice, stream));
    g.valid = true;
    return g.dev.p;
  }
};

}  // namespace icedem
