// The CUDA backend (see particle_system_gpu.hpp). Only launch, memory, sort
// and reduction glue lives here; every per-particle body is the CPU's
// (include/icedem/kernels), launched through forEachDevice.
#include <thrust/iterator/counting_iterator.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_reduce.cuh>
#include <cub/device/device_select.cuh>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "cuda_check.cuh"
#include "for_each.cuh"
#include "gpu_backend.hpp"
#include "icedem/kernels/integrate.hpp"
#include "icedem/kernels/neighbors.hpp"
#include "icedem/kernels/pack.hpp"
#include "particle_system_gpu.hpp"
#include "physics_launch.cuh"

namespace icedem {

namespace gpu {

/// Device allocation that only grows (contents are not kept on growth).
template <class T>
struct DeviceArray {
  T* p = nullptr;
  size_t n = 0;
  DeviceArray() = default;
  DeviceArray(const DeviceArray&) = delete;
  DeviceArray& operator=(const DeviceArray&) = delete;
  ~DeviceArray() {
    if (p) cudaFree(p);
  }
  T* reserve(size_t k) {
    if (k <= n && p) return p;
    if (p) {
      // Work queued on a stream may still read the old buffer (growth is rare).
      ICEDEM_CUDA_CHECK(cudaDeviceSynchronize());
      ICEDEM_CUDA_CHECK(cudaFree(p));
    }
    p = nullptr;
    n = 0;
    const size_t want = std::max<size_t>(k + k / 4, 64);
    ICEDEM_CUDA_CHECK(cudaMalloc(&p, want * sizeof(T)));
    n = want;
    return p;
  }
};

/// Page-locked host allocation (cudaMallocHost) that only grows.
template <class T>
struct PinnedArray {
  T* p = nullptr;
  size_t n = 0;
  PinnedArray() = default;
  PinnedArray(const PinnedArray&) = delete;
  PinnedArray& operator=(const PinnedArray&) = delete;
  ~PinnedArray() {
    if (p) cudaFreeHost(p);
  }
  T* reserve(size_t k) {
    if (k <= n && p) return p;
    if (p) {
      ICEDEM_CUDA_CHECK(cudaDeviceSynchronize());
      ICEDEM_CUDA_CHECK(cudaFreeHost(p));
    }
    p = nullptr;
    n = 0;
    const size_t want = std::max<size_t>(k + k / 4, 64);
    ICEDEM_CUDA_CHECK(cudaMallocHost(&p, want * sizeof(T)));
    n = want;
    return p;
  }
};

}  // namespace gpu

namespace {

using gpu::DeviceArray;
using gpu::PinnedArray;

/// Every array of a ParticleStore with its device mirror in a ParticleView:
/// f(host vector, device pointer, elements per particle, sized by owned?).
/// The lists are particle_fields.hpp's, the same set ParticleStore::view()
/// points at.
template <class F>
void forEachArray(ParticleStore& h, ParticleView& d, F&& f) {
#define ICEDEM_ARRAY(name, T, empty, slots, rows) f(h.name, d.name, (slots), (rows) == kRowsOwned);
  ICEDEM_ALL_ARRAYS
#undef ICEDEM_ARRAY
}

// --- Glue bodies (no physics) -------------------------------------------

struct IotaBody {
  int32_t* out;
  __device__ void operator()(int i) const { out[i] = i; }
};

/// start[c] = first position of cell c in the sorted cells (lower bound),
/// c in [0, ncell]; start[ncell] = n.
struct CellStartsBody {
  const uint32_t* sorted;
  int n;
  int32_t* start;
  __device__ void operator()(int c) const {
    int lo = 0, hi = n;
    const uint32_t key = static_cast<uint32_t>(c);
    while (lo < hi) {
      const int mid = lo + (hi - lo) / 2;
      if (sorted[mid] < key)
        lo = mid + 1;
      else
        hi = mid;
    }
    start[c] = lo;
  }
};

/// Particle-major (i*per + k: host, records) to slot-major (k*stride + i:
/// device), item q = i*per + k.
template <class T>
struct ToSlotMajorBody {
  const T* in;
  T* out;
  int per, stride;
  __device__ void operator()(int q) const {
    const int i = q / per, k = q - i * per;
    out[k * stride + i] = in[q];
  }
};

/// Slot-major to particle-major, item q = i*per + k.
template <class T>
struct ToParticleMajorBody {
  const T* in;
  T* out;
  int per, stride;
  __device__ void operator()(int q) const {
    const int i = q / per, k = q - i * per;
    out[q] = in[k * stride + i];
  }
};

/// out row k, position m = in row k, position keep[m] (slot-major rows of
/// `stride`), item q = k*n_keep + m: the stable compaction of migration.
template <class T>
struct GatherKeptBody {
  const T* in;
  T* out;
  const int32_t* keep;
  int n_keep, stride;
  __device__ void operator()(int q) const {
    const int k = q / n_keep, m = q - k * n_keep;
    out[k * stride + m] = in[k * stride + keep[m]];
  }
};

/// The step's integer counts in one pass: per particle they are almost
/// always zero, so the atomics are rare; integer sums are exact in any
/// order. (One CUB sum per count costs a launch each and ~50 us a step on
/// Bohai.) The failures arrive packed by cause (tallyFailure).
constexpr int kStepCounts = 6;
struct StepCountsBody {
  const int32_t* failures;
  const int32_t* overflow;
  const int32_t* missing;
  const int32_t* touch;
  unsigned long long* out;
  __device__ void operator()(int i) const {
    const int32_t f = failures[i];
    const int32_t v[kStepCounts] = {tallyTotal(f), overflow[i],   missing[i],
                                    touch[i],      tallyShear(f), tallyInstant(f)};
    for (int k = 0; k < kStepCounts; ++k)
      if (v[k] != 0) atomicAdd(out + k, static_cast<unsigned long long>(v[k]));
  }
};

struct GatherPileBody {
  ParticleView p;
  const int32_t* idx;
  PileContribution* out;
  __device__ void operator()(int k) const {
    const int i = idx[k];
    out[k] = PileContribution{p.gid[i], p.pile_fx[i], p.pile_fy[i], p.pile_mz[i]};
  }
};

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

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
const char* const kMethodNames[kMethods] = {
    "kickDrift",         "computeForces",  "kick",          "maxDisplacementSq", "counts",
    "pileContributions", "buildNeighbors", "packGhosts",    "unpackGhosts",      "syncToHost",
    "syncToDevice",      "ownedX",         "packParticles", "replaceOwned",      "resizeGhosts"};

bool envFlag(const char* name) {
  const char* v = std::getenv(name);
  return v && *v && std::strcmp(v, "0") != 0;
}

}  // namespace

using gpu::DeviceArray;
using gpu::PinnedArray;

struct ParticleSystemGPU::Device {
  int device = 0;
  cudaDeviceProp prop{};
  cudaStream_t stream = nullptr;
  const gpu::PhysicsLaunchers* phys = nullptr;

  ParticleView v;        ///< device pointers (capacity `cap` particles), current counts
  size_t cap = 0;        ///< particles the mirrors can hold
  bool current = false;  ///< the device holds the authoritative state

  DeviceArray<int32_t> local_of_gid, cell_idx, sorted_idx, cell_start, sel_idx;
  DeviceArray<uint32_t> cell, sorted_cell;
  DeviceArray<double> scratch, reduce_out;
  DeviceArray<int64_t> sums;
  DeviceArray<int> num_selected;
  DeviceArray<unsigned char> temp;
  DeviceArray<PileContribution> pile;
  PinnedArray<double> h_reduce;
  PinnedArray<int64_t> h_sums;
  PinnedArray<PileContribution> h_pile;

  /// Ghost index lists (two: left and right), uploaded when they change.
  struct GhostIndex {
    std::vector<int32_t> host;
    DeviceArray<int32_t> dev;
    bool valid = false;
  } ghost_index[2];
  int ghost_next = 0;
  /// Ghost records per side (0 left, 1 right) on the device, handed to a
  /// CUDA-aware MPI or staged through the pinned buffers.
  DeviceArray<double> ghost_side_out[2], ghost_side_in[2];
  PinnedArray<double> ghost_pinned_out[2], ghost_pinned_in[2];
  bool refresh_on_device = false;  ///< run.cuda_aware_mpi: MPI reads the device buffers

  /// The force parts (ForcePart) of the last build: 0 Interior, 1 Halo;
  /// their marks (MarkHaloDependent) and compacted lists.
  DeviceArray<int32_t> part_mark[2], part_list[2];
  int part_count[2] = {0, 0};

  // Rebuild staging: transposes of whole-state copies, migration.
  DeviceArray<unsigned char> stage;  ///< one array's worth, slot-major <-> particle-major
  DeviceArray<int32_t> move_idx;     ///< packed or kept local indices
  DeviceArray<double> records;       ///< migration records on the device
  PinnedArray<int32_t> move_idx_pinned;
  PinnedArray<double> records_pinned, x_pinned;
  std::vector<double> x_host;           ///< ownedX()
  std::vector<int32_t> nbr_count_host;  ///< neighborCounts(), from the last build

  int64_t last_touching = -1;  ///< from counts() since the last computeForces, else -1

  double to_host_s = 0, to_device_s = 0, sync_bytes = 0;
  long long copies_to_host = 0, copies_to_device = 0;
  bool profile = false;
  int force_bounds = kForceBoundsDefault;  ///< ICEDEM_GPU_FORCE_BOUNDS (0: force_shape)
  bool force_split = false;  ///< ICEDEM_GPU_FORCE_SPLIT: bond and contact halves as two kernels
  LaunchShape force_shape;   ///< ICEDEM_GPU_FORCE_BLOCK / _BLOCKS_PER_SM / _CARVEOUT
  double method_s[kMethods] = {};
  long long method_calls[kMethods] = {};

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
    forEachArray(dummy, v, [](auto&, auto*& dp, int, bool) {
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
    forEachArray(dummy, v, [&](auto& hv, auto*& dp, int per, bool) {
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
    forEachArray(dummy, v, [&](auto& hv, auto*& dp, int per, bool owned) {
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
  void toHost(const double* dev, size_t words, PinnedArray<double>& pinned,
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
  T* toDevice(const std::vector<T>& host, PinnedArray<T>& pinned, DeviceArray<T>& dev) {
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

namespace {

/// Times a method when ICEDEM_GPU_PROFILE is set (synchronising the stream
/// at its end, so the split is by method rather than by launch).
class Timed {
 public:
  Timed(ParticleSystemGPU::Device& d, Method m) : m_d(d), m_m(m), m_t0(Clock::now()) {}
  ~Timed() {
    if (!m_d.profile) return;
    cudaStreamSynchronize(m_d.stream);
    m_d.method_s[m_m] += secondsSince(m_t0);
    ++m_d.method_calls[m_m];
  }
  Timed(const Timed&) = delete;
  Timed& operator=(const Timed&) = delete;

 private:
  ParticleSystemGPU::Device& m_d;
  Method m_m;
  Clock::time_point m_t0;
};

}  // namespace

ParticleSystemGPU::ParticleSystemGPU(int64_t global_count, int device)
    : ParticleSystem(global_count), m_d(std::make_unique<Device>()) {
  Device& d = *m_d;
  d.device = device;
  ICEDEM_CUDA_CHECK(cudaSetDevice(device));
  ICEDEM_CUDA_CHECK(cudaGetDeviceProperties(&d.prop, device));
  ICEDEM_CUDA_CHECK(cudaStreamCreateWithFlags(&d.stream, cudaStreamNonBlocking));
  d.phys = envFlag("ICEDEM_GPU_FMAD") ? &gpu::physicsFma() : &gpu::physicsExact();
  d.profile = envFlag("ICEDEM_GPU_PROFILE");
  d.force_split = envFlag("ICEDEM_GPU_FORCE_SPLIT");
  if (const char* b = std::getenv("ICEDEM_GPU_FORCE_BOUNDS")) {
    const std::string v = b;
    if (v != "0" && v != "4" && v != "5" && v != "6")
      throw std::runtime_error("ICEDEM_GPU_FORCE_BOUNDS = \"" + v +
                               "\": must be 0 (no launch bounds) or 4, 5, 6 (resident blocks of "
                               "128 threads per multiprocessor); unset it for the default (" +
                               std::to_string(kForceBoundsDefault) + ")");
    d.force_bounds = std::stoi(v);
  }
  // The force kernel's launch (docs/gpu.md, measured in docs/benchmarks.md).
  d.force_shape.block = kForceBlockDefault;
  d.force_shape.max_grid = kForceBlocksPerSmDefault * d.prop.multiProcessorCount;
  d.force_shape.carveout = kForceCarveoutDefault;
  if (const char* b = std::getenv("ICEDEM_GPU_FORCE_BLOCK")) {
    const int k = std::atoi(b);
    if (k >= 32 && k <= 1024 && k % 32 == 0) d.force_shape.block = k;
  }
  if (const char* b = std::getenv("ICEDEM_GPU_FORCE_BLOCKS_PER_SM")) {
    const int k = std::atoi(b);
    if (k >= 0 && k <= 64) d.force_shape.max_grid = k * d.prop.multiProcessorCount;
  }
  if (const char* b = std::getenv("ICEDEM_GPU_FORCE_CARVEOUT")) {
    const int k = std::atoi(b);
    if (k >= -1 && k <= 100) d.force_shape.carveout = k;
  }
  d.reduce_out.reserve(8);
  d.sums.reserve(8);
  d.num_selected.reserve(1);
  d.h_reduce.reserve(8);
  d.h_sums.reserve(8);
  d.local_of_gid.reserve(static_cast<size_t>(std::max<int64_t>(global_count, 1)));
}

ParticleSystemGPU::~ParticleSystemGPU() {
  Device& d = *m_d;
  if (d.profile) {
    std::fprintf(stderr,
                 "gpu profile: device %d (%s), physics %s, force kernel launch bounds (128, %d)%s, "
                 "block %d, grid cap %d, carveout %d\n",
                 d.device, d.prop.name, d.phys->name, d.force_bounds,
                 d.force_split && d.force_bounds > 0 ? " split in two" : "",
                 d.force_bounds > 0 ? 128 : d.force_shape.block, d.force_shape.max_grid,
                 d.force_shape.carveout);
    std::fprintf(stderr, "gpu profile: %-18s %9s %11s %11s\n", "method", "calls", "total [s]",
                 "mean [us]");
    for (int m = 0; m < kMethods; ++m)
      if (d.method_calls[m] > 0)
        std::fprintf(stderr, "gpu profile: %-18s %9lld %11.4f %11.1f\n", kMethodNames[m],
                     d.method_calls[m], d.method_s[m],
                     1e6 * d.method_s[m] / static_cast<double>(d.method_calls[m]));
  }
  cudaStreamSynchronize(d.stream);
  d.release();
  cudaStreamDestroy(d.stream);
}

bool ParticleSystemGPU::deviceCurrent() const { return m_d->current; }
double ParticleSystemGPU::lastSyncToHostSeconds() const { return m_d->to_host_s; }
double ParticleSystemGPU::lastSyncToDeviceSeconds() const { return m_d->to_device_s; }
double ParticleSystemGPU::lastSyncBytes() const { return m_d->sync_bytes; }
long long ParticleSystemGPU::copiesToHost() const { return m_d->copies_to_host; }
long long ParticleSystemGPU::copiesToDevice() const { return m_d->copies_to_device; }
const char* ParticleSystemGPU::arithmetic() const { return m_d->phys->name; }
int ParticleSystemGPU::device() const { return m_d->device; }
const char* ParticleSystemGPU::deviceName() const { return m_d->prop.name; }

void ParticleSystemGPU::syncToDevice() {
  Device& d = *m_d;
  Timed timed(d, kToDevice);
  const auto t0 = Clock::now();
  const int no = m_host.nOwned(), nt = m_host.nTotal();
  d.ensureCapacity(nt);
  double bytes = 0;
  forEachArray(m_host, d.v, [&](auto& hv, auto*& dp, int per, bool owned) {
    using T = typename std::decay_t<decltype(hv)>::value_type;
    const int rows = owned ? no : nt;
    const size_t n = static_cast<size_t>(per) * static_cast<size_t>(rows);
    if (hv.size() != n)
      throw std::logic_error("ParticleSystemGPU::syncToDevice: a host array has " +
                             std::to_string(hv.size()) + " elements, expected " +
                             std::to_string(n));
    bytes += static_cast<double>(n * sizeof(T));
    if (n == 0) return;
    if (per == 1) {
      ICEDEM_CUDA_CHECK(
          cudaMemcpyAsync(dp, hv.data(), n * sizeof(T), cudaMemcpyHostToDevice, d.stream));
      return;
    }
    // Slot arrays: particle-major on the host, slot-major on the device.
    T* st = reinterpret_cast<T*>(d.stage.reserve(n * sizeof(T)));
    ICEDEM_CUDA_CHECK(
        cudaMemcpyAsync(st, hv.data(), n * sizeof(T), cudaMemcpyHostToDevice, d.stream));
    forEachDevice(static_cast<int>(n), ToSlotMajorBody<T>{st, dp, per, d.v.slot_stride}, d.stream);
  });
  d.v.n_owned = no;
  d.v.n_total = nt;
  d.sync();
  d.current = true;
  d.last_touching = -1;
  ++d.copies_to_device;
  d.to_device_s = secondsSince(t0);
  d.sync_bytes = bytes;
}

void ParticleSystemGPU::syncToHost() {
  Device& d = *m_d;
  if (!d.current) return;  // nothing uploaded yet: the host holds the state
  Timed timed(d, kToHost);
  const auto t0 = Clock::now();
  const int no = d.v.n_owned, nt = d.v.n_total;
  m_host.resize(no, nt);
  double bytes = 0;
  forEachArray(m_host, d.v, [&](auto& hv, auto*& dp, int per, bool owned) {
    using T = typename std::decay_t<decltype(hv)>::value_type;
    const size_t n = static_cast<size_t>(per) * static_cast<size_t>(owned ? no : nt);
    hv.resize(n);
    bytes += static_cast<double>(n * sizeof(T));
    if (n == 0) return;
    if (per == 1) {
      ICEDEM_CUDA_CHECK(
          cudaMemcpyAsync(hv.data(), dp, n * sizeof(T), cudaMemcpyDeviceToHost, d.stream));
      return;
    }
    T* st = reinterpret_cast<T*>(d.stage.reserve(n * sizeof(T)));
    forEachDevice(static_cast<int>(n), ToParticleMajorBody<T>{dp, st, per, d.v.slot_stride},
                  d.stream);
    ICEDEM_CUDA_CHECK(
        cudaMemcpyAsync(hv.data(), st, n * sizeof(T), cudaMemcpyDeviceToHost, d.stream));
  });
  d.sync();
  ++d.copies_to_host;
  d.to_host_s = secondsSince(t0);
  d.sync_bytes = bytes;
}

void ParticleSystemGPU::ensureDevice() {
  if (!m_d->current) syncToDevice();
}

int ParticleSystemGPU::nOwned() { return m_d->current ? m_d->v.n_owned : m_host.nOwned(); }
int ParticleSystemGPU::nTotal() { return m_d->current ? m_d->v.n_total : m_host.nTotal(); }

const int32_t* ParticleSystemGPU::neighborCounts() {
  // Before the first build the counts are zero, as in a fresh host store.
  std::vector<int32_t>& c = m_d->nbr_count_host;
  const size_t n = static_cast<size_t>(nOwned());
  if (c.size() != n) c.assign(n, 0);
  return c.data();
}

const double* ParticleSystemGPU::ownedX() {
  ensureDevice();
  Device& d = *m_d;
  Timed timed(d, kOwnedX);
  d.toHost(d.v.x, static_cast<size_t>(d.v.n_owned), d.x_pinned, d.x_host);
  return d.x_host.data();
}

void ParticleSystemGPU::packParticles(const std::vector<int32_t>& idx, std::vector<double>& out) {
  ensureDevice();
  Device& d = *m_d;
  Timed timed(d, kPackParticles);
  const size_t n = idx.size(), words = n * kParticleRecordWords;
  if (n == 0) {
    out.clear();
    return;
  }
  const int32_t* di = d.toDevice(idx, d.move_idx_pinned, d.move_idx);
  double* buf = d.records.reserve(words);
  forEachDevice(static_cast<int>(n), PackParticles{d.v, di, buf}, d.stream);
  d.toHost(buf, words, d.records_pinned, out);
}

void ParticleSystemGPU::replaceOwned(const std::vector<int32_t>& keep,
                                     const std::vector<double>& arrivals) {
  ensureDevice();
  Device& d = *m_d;
  Timed timed(d, kReplaceOwned);
  const int kept = static_cast<int>(keep.size());
  bool identity = kept <= d.v.n_owned;
  for (int k = 0; identity && k < kept; ++k) identity = keep[static_cast<size_t>(k)] == k;
  if (!identity && kept > 0) {
    // Stable compaction, array by array through the staging buffer.
    const int32_t* dk = d.toDevice(keep, d.move_idx_pinned, d.move_idx);
    ParticleStore dummy;
    forEachArray(dummy, d.v, [&](auto& hv, auto*& dp, int per, bool) {
      using T = typename std::decay_t<decltype(hv)>::value_type;
      T* st = reinterpret_cast<T*>(d.stage.reserve(d.cap * static_cast<size_t>(per) * sizeof(T)));
      forEachDevice(kept * per, GatherKeptBody<T>{dp, st, dk, kept, d.v.slot_stride}, d.stream);
      ICEDEM_CUDA_CHECK(cudaMemcpy2DAsync(
          dp, d.cap * sizeof(T), st, d.cap * sizeof(T), static_cast<size_t>(kept) * sizeof(T),
          static_cast<size_t>(per), cudaMemcpyDeviceToDevice, d.stream));
    });
  }
  d.v.n_owned = d.v.n_total = kept;
  const int arriving = static_cast<int>(arrivals.size() / kParticleRecordWords);
  if (arriving > 0) {
    d.grow(kept + arriving);
    const double* buf = d.toDevice(arrivals, d.records_pinned, d.records);
    forEachDevice(arriving, UnpackParticles{d.v, kept, buf}, d.stream);
  }
  d.v.n_owned = d.v.n_total = kept + arriving;
  d.last_touching = -1;
  d.sync();
}

void ParticleSystemGPU::resizeGhosts(int n_ghosts) {
  ensureDevice();
  Device& d = *m_d;
  Timed timed(d, kResizeGhosts);
  d.grow(d.v.n_owned + n_ghosts);
  d.v.n_total = d.v.n_owned + n_ghosts;
}

void ParticleSystemGPU::kickDrift(const StepParams& s, double speed_mid) {
  ensureDevice();
  Timed timed(*m_d, kKickDrift);
  m_d->phys->kickDrift(m_d->v, s, speed_mid, m_d->stream);
}

void ParticleSystemGPU::computeForces(const StepParams& s, ForcePart part) {
  ensureDevice();
  Device& d = *m_d;
  Timed timed(d, kForces);
  d.last_touching = -1;
  const int32_t* list = nullptr;  // null: every owned particle
  int n = d.v.n_owned;
  if (part != ForcePart::All) {
    const int k = forcePartIndex(part);
    n = d.part_count[k];
    if (n == 0) return;
    list = d.part_list[k].p;
  }
  if (d.force_bounds > 0)
    d.phys->computeForcesBounded(d.v, s, d.force_bounds, d.force_split, list, n, d.stream);
  else
    d.phys->computeForces(d.v, s, d.force_shape, list, n, d.stream);
}

std::vector<int32_t> ParticleSystemGPU::forcePartList(ForcePart part) {
  ensureDevice();
  Device& d = *m_d;
  if (part == ForcePart::All) return ParticleSystem::forcePartList(part);
  const int k = forcePartIndex(part);
  std::vector<int32_t> out(static_cast<size_t>(d.part_count[k]));
  if (!out.empty()) {
    ICEDEM_CUDA_CHECK(cudaMemcpyAsync(out.data(), d.part_list[k].p, out.size() * sizeof(int32_t),
                                      cudaMemcpyDeviceToHost, d.stream));
    d.sync();
  }
  return out;
}

void ParticleSystemGPU::kick(const StepParams& s) {
  ensureDevice();
  Timed timed(*m_d, kKick);
  m_d->phys->kick(m_d->v, s, m_d->stream);
}

double ParticleSystemGPU::maxOfScratch(int n) {
  Device& d = *m_d;
  double* out = d.scratch.p;
  d.cub([&](void* t, size_t& b) {
    return cub::DeviceReduce::Max(t, b, out, d.reduce_out.p, n, d.stream);
  });
  ICEDEM_CUDA_CHECK(cudaMemcpyAsync(d.h_reduce.p, d.reduce_out.p, sizeof(double),
                                    cudaMemcpyDeviceToHost, d.stream));
  d.sync();
  return d.h_reduce.p[0];
}

double ParticleSystemGPU::maxDisplacementSq() {
  ensureDevice();
  Device& d = *m_d;
  Timed timed(d, kDisplacement);
  const int n = d.v.n_owned;
  if (n == 0) return 0.0;
  d.phys->displacementSq(d.v, d.scratch.reserve(static_cast<size_t>(n)), d.stream);
  return maxOfScratch(n);
}

double ParticleSystemGPU::maxSpeedSq() {
  ensureDevice();
  Device& d = *m_d;
  Timed timed(d, kDisplacement);
  const int n = d.v.n_owned;
  if (n == 0) return 0.0;
  // Not a physics launch (no FMA variant needed): the guard's maximum only.
  forEachDevice(n, SpeedSq{d.v, d.scratch.reserve(static_cast<size_t>(n))}, d.stream);
  return maxOfScratch(n);
}

StepCounts ParticleSystemGPU::counts() {
  ensureDevice();
  Device& d = *m_d;
  Timed timed(d, kCounts);
  StepCounts c;
  const int n = d.v.n_owned;
  if (n == 0) {
    d.last_touching = 0;
    return c;
  }
  // Counts are non-negative: unsigned 64-bit atomics on the int64 sums.
  unsigned long long* out = reinterpret_cast<unsigned long long*>(d.sums.p);
  ICEDEM_CUDA_CHECK(cudaMemsetAsync(out, 0, kStepCounts * sizeof(int64_t), d.stream));
  forEachDevice(n, StepCountsBody{d.v.failures, d.v.overflow, d.v.missing, d.v.pile_touch, out},
                d.stream);
  ICEDEM_CUDA_CHECK(cudaMemcpyAsync(d.h_sums.p, d.sums.p, kStepCounts * sizeof(int64_t),
                                    cudaMemcpyDeviceToHost, d.stream));
  d.sync();
  c.failures = d.h_sums.p[0];
  c.overflow = d.h_sums.p[1];
  c.missing = d.h_sums.p[2];
  c.touching = d.h_sums.p[3];
  c.failures_shear = d.h_sums.p[4];
  c.failures_instant = d.h_sums.p[5];
  d.last_touching = c.touching;
  return c;
}

std::vector<PileContribution> ParticleSystemGPU::pileContributions() {
  ensureDevice();
  Device& d = *m_d;
  Timed timed(d, kPile);
  std::vector<PileContribution> out;
  const int n = d.v.n_owned;
  if (n == 0 || d.last_touching == 0) return out;
  int32_t* sel = d.sel_idx.reserve(static_cast<size_t>(n));
  const int32_t* flags = d.v.pile_touch;
  int* num = d.num_selected.p;
  d.cub([&](void* t, size_t& b) {
    return cub::DeviceSelect::Flagged(t, b, thrust::counting_iterator<int32_t>(0), flags, sel, num,
                                      n, d.stream);
  });
  int count = static_cast<int>(d.last_touching);
  if (count < 0) {  // counts() not called since the forces: ask the device
    ICEDEM_CUDA_CHECK(
        cudaMemcpyAsync(d.h_sums.p, num, sizeof(int), cudaMemcpyDeviceToHost, d.stream));
    d.sync();
    std::memcpy(&count, d.h_sums.p, sizeof(int));
  }
  if (count == 0) return out;
  PileContribution* dev = d.pile.reserve(static_cast<size_t>(count));
  forEachDevice(count, GatherPileBody{d.v, sel, dev}, d.stream);
  PileContribution* host = d.h_pile.reserve(static_cast<size_t>(count));
  ICEDEM_CUDA_CHECK(cudaMemcpyAsync(host, dev,
                                    static_cast<size_t>(count) * sizeof(PileContribution),
                                    cudaMemcpyDeviceToHost, d.stream));
  d.sync();
  out.assign(host, host + count);
  std::sort(out.begin(), out.end(),
            [](const PileContribution& a, const PileContribution& b) { return a.gid < b.gid; });
  return out;
}

int64_t ParticleSystemGPU::buildNeighbors(const NeighborBuild& nb) {
  const double cutoff = nb.cutoff;
  ensureDevice();
  Device& d = *m_d;
  Timed timed(d, kNeighbors);
  ParticleView& v = d.v;
  const int nt = v.n_total, no = v.n_owned;

  // Global-id map and bond partners.
  int32_t* lg = d.local_of_gid.p;
  ICEDEM_CUDA_CHECK(
      cudaMemsetAsync(lg, 0xFF, static_cast<size_t>(m_global_count) * sizeof(int32_t), d.stream));
  forEachDevice(nt, MapGlobalIds{v, lg}, d.stream);
  forEachDevice(no, ResolveBondPartners{v, lg}, d.stream);

  // Bounding box (min and max are exact: the CPU's grid, bit for bit).
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  if (nt > 0) {
    const double* c[3] = {v.x, v.y, v.z};
    for (int k = 0; k < 3; ++k) {
      const double* in = c[k];
      double* mn = d.reduce_out.p + k;
      double* mx = d.reduce_out.p + 3 + k;
      d.cub([&](void* t, size_t& b) { return cub::DeviceReduce::Min(t, b, in, mn, nt, d.stream); });
      d.cub([&](void* t, size_t& b) { return cub::DeviceReduce::Max(t, b, in, mx, nt, d.stream); });
    }
    ICEDEM_CUDA_CHECK(cudaMemcpyAsync(d.h_reduce.p, d.reduce_out.p, 6 * sizeof(double),
                                      cudaMemcpyDeviceToHost, d.stream));
    d.sync();
    for (int k = 0; k < 3; ++k) {
      lo[k] = d.h_reduce.p[k];
      hi[k] = d.h_reduce.p[3 + k];
    }
  }
  // The grid exactly as ParticleSystem::buildNeighbors makes it.
  CellGridView g = makeCellGrid(lo, hi, cutoff, nt);
  const int ncell = g.nx * g.ny * g.nz;

  // Sort (cell, index) pairs: CUB's radix sort is stable, so equal cells
  // keep index order, as the CPU's counting sort does.
  const size_t snt = static_cast<size_t>(std::max(nt, 1));
  uint32_t* cell = d.cell.reserve(snt);
  uint32_t* sorted_cell = d.sorted_cell.reserve(snt);
  int32_t* idx = d.cell_idx.reserve(snt);
  int32_t* sorted_idx = d.sorted_idx.reserve(snt);
  int32_t* start = d.cell_start.reserve(static_cast<size_t>(ncell) + 1);
  d.phys->cellIndex(v, g, reinterpret_cast<int32_t*>(cell), d.stream);
  forEachDevice(nt, IotaBody{idx}, d.stream);
  int end_bit = 1;
  while (end_bit < 32 && (static_cast<int64_t>(1) << end_bit) < ncell) ++end_bit;
  if (nt > 0)
    d.cub([&](void* t, size_t& b) {
      return cub::DeviceRadixSort::SortPairs(t, b, cell, sorted_cell, idx, sorted_idx, nt, 0,
                                             end_bit, d.stream);
    });
  forEachDevice(ncell + 1, CellStartsBody{sorted_cell, nt, start}, d.stream);
  g.cell_start = start;
  g.cell_particles = sorted_idx;
  d.phys->buildNeighbors(v, g, cutoff * cutoff, d.stream);
  d.phys->rebuildAllowance(v, g, nb, d.stream);

  // The force parts: particles that read a ghost (Halo) and those that do
  // not (Interior), each compacted in ascending order.
  d.part_count[0] = d.part_count[1] = 0;
  if (no > 0) {
    const size_t sno = static_cast<size_t>(no);
    forEachDevice(no,
                  MarkHaloDependent{v, d.part_mark[1].reserve(sno), d.part_mark[0].reserve(sno)},
                  d.stream);
    for (int k = 0; k < 2; ++k) {
      int32_t* out = d.part_list[k].reserve(sno);
      const int32_t* flags = d.part_mark[k].p;
      int* num = d.num_selected.p + 1 + k;
      d.cub([&](void* t, size_t& b) {
        return cub::DeviceSelect::Flagged(t, b, thrust::counting_iterator<int32_t>(0), flags, out,
                                          num, no, d.stream);
      });
    }
    ICEDEM_CUDA_CHECK(cudaMemcpyAsync(d.h_sums.p + 6, d.num_selected.p + 1, 2 * sizeof(int),
                                      cudaMemcpyDeviceToHost, d.stream));
  }

  int64_t over = 0;
  if (no > 0) {
    int64_t* out = d.sums.p + 4;
    const int32_t* in = v.overflow;
    d.cub([&](void* t, size_t& b) { return cub::DeviceReduce::Sum(t, b, in, out, no, d.stream); });
    ICEDEM_CUDA_CHECK(
        cudaMemcpyAsync(d.h_sums.p + 4, out, sizeof(int64_t), cudaMemcpyDeviceToHost, d.stream));
    // The Simulation's load balance reads the neighbour counts on the host.
    d.nbr_count_host.resize(static_cast<size_t>(no));
    ICEDEM_CUDA_CHECK(cudaMemcpyAsync(d.nbr_count_host.data(), v.nbr_count,
                                      static_cast<size_t>(no) * sizeof(int32_t),
                                      cudaMemcpyDeviceToHost, d.stream));
    d.sync();
    over = d.h_sums.p[4];
    std::memcpy(d.part_count, d.h_sums.p + 6, 2 * sizeof(int));
  }
  d.last_touching = -1;
  return over;
}

double* ParticleSystemGPU::Device::packGhostRecords(int side, const std::vector<int32_t>& idx) {
  const size_t n = idx.size(), words = std::max<size_t>(n * kGhostRecordWords, 1);
  double* buf = ghost_side_out[side & 1].reserve(words);
  if (n > 0) forEachDevice(static_cast<int>(n), PackGhosts{v, ghostIndex(idx), buf}, stream);
  return buf;
}

void ParticleSystemGPU::Device::unpackGhostRecords(int first, int n, const double* in) {
  if (first < v.n_owned || first + n > v.n_total)
    throw std::logic_error("ParticleSystemGPU: ghost records outside the ghost range");
  forEachDevice(n, UnpackGhosts{v, first, in}, stream);
}

// A rebuild's ghost records (counts new): through the side-0 buffers.
void ParticleSystemGPU::packGhosts(const std::vector<int32_t>& idx, std::vector<double>& out) {
  ensureDevice();
  Device& d = *m_d;
  Timed timed(d, kPackGhosts);
  const double* buf = d.packGhostRecords(0, idx);
  d.toHost(buf, idx.size() * kGhostRecordWords, d.ghost_pinned_out[0], out);
}

void ParticleSystemGPU::unpackGhosts(int first, const std::vector<double>& in) {
  ensureDevice();
  Device& d = *m_d;
  Timed timed(d, kUnpackGhosts);
  const int n = static_cast<int>(in.size() / kGhostRecordWords);
  if (n == 0) return;
  d.unpackGhostRecords(first, n, d.toDevice(in, d.ghost_pinned_in[0], d.ghost_side_in[0]));
}

bool ParticleSystemGPU::deviceMemoryIsHostMemory() const {
#ifdef ICEDEM_FAKE_CUDA
  return true;
#else
  return false;
#endif
}

void ParticleSystemGPU::setGhostRefreshOnDevice(bool on) { m_d->refresh_on_device = on; }

// The per-step refresh: device buffers for a CUDA-aware MPI, otherwise
// pinned host buffers per side that MPI reads and writes directly (no copy
// into a vector). The upload of what arrived is queued behind the Interior
// forces, so the host never waits for them here.
const double* ParticleSystemGPU::packGhostRefresh(int side, const std::vector<int32_t>& idx) {
  ensureDevice();
  Device& d = *m_d;
  Timed timed(d, kPackGhosts);
  side &= 1;
  const double* buf = d.packGhostRecords(side, idx);
  if (d.refresh_on_device) {
    d.sync();  // MPI reads the buffer outside the stream
    return buf;
  }
  const size_t words = idx.size() * kGhostRecordWords;
  double* pin = d.ghost_pinned_out[side].reserve(std::max<size_t>(words, 1));
  if (words > 0)
    ICEDEM_CUDA_CHECK(
        cudaMemcpyAsync(pin, buf, words * sizeof(double), cudaMemcpyDeviceToHost, d.stream));
  d.sync();
  return pin;
}

double* ParticleSystemGPU::ghostRefreshBuffer(int side, int n) {
  Device& d = *m_d;
  const size_t words = std::max<size_t>(static_cast<size_t>(n) * kGhostRecordWords, 1);
  d.sync();  // the buffer may still feed the previous step's upload or unpack
  return d.refresh_on_device ? d.ghost_side_in[side & 1].reserve(words)
                             : d.ghost_pinned_in[side & 1].reserve(words);
}

void ParticleSystemGPU::unpackGhostRefresh(int side, int first, int n) {
  ensureDevice();
  Device& d = *m_d;
  Timed timed(d, kUnpackGhosts);
  if (n == 0) return;
  side &= 1;
  const size_t words = static_cast<size_t>(n) * kGhostRecordWords;
  double* dev = d.ghost_side_in[side].reserve(words);
  if (!d.refresh_on_device)
    ICEDEM_CUDA_CHECK(cudaMemcpyAsync(dev, d.ghost_pinned_in[side].p, words * sizeof(double),
                                      cudaMemcpyHostToDevice, d.stream));
  d.unpackGhostRecords(first, n, dev);
}

int gpuDeviceCount() {
  int n = 0;
  if (cudaGetDeviceCount(&n) != cudaSuccess) {
    cudaGetLastError();  // clear the sticky "no device / no driver" error
    return 0;
  }
  return n;
}

std::unique_ptr<ParticleSystem> makeParticleSystemGPU(int64_t global_count, int local_rank) {
  int n = 0;
  const cudaError_t e = cudaGetDeviceCount(&n);
  if (e != cudaSuccess || n == 0) {
    std::string why = e != cudaSuccess
                          ? std::string(cudaGetErrorName(e)) + ": " + cudaGetErrorString(e)
                          : std::string("no device");
    cudaGetLastError();
    throw std::runtime_error("run.backend = cuda: no usable CUDA device on this machine (" + why +
                             "); run on a GPU node or set run.backend = \"cpu\"");
  }
  return std::make_unique<ParticleSystemGPU>(global_count, local_rank % n);
}

}  // namespace icedem
