// The CUDA backend (see particle_system_gpu.hpp): construction, the
// whole-state copies and the step's methods. The rest of the backend is split
// by job (gpu_device.cuh lists the files). Only launch, memory, sort and
// reduction glue lives in cuda/; every per-particle body is the CPU's
// (include/icedem/kernels), launched through forEachDevice.
#include <thrust/iterator/counting_iterator.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cub/device/device_reduce.cuh>
#include <cub/device/device_select.cuh>
#include <string>
#include <vector>

#include "gpu_backend.hpp"
#include "gpu_device.cuh"
#include "icedem/kernels/bond_copies.hpp"
#include "icedem/kernels/integrate.hpp"
#include "icedem/kernels/pile_update.hpp"

namespace icedem {

namespace {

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

}  // namespace

ParticleSystemGPU::ParticleSystemGPU(int64_t global_count, int device)
    : ParticleSystem(global_count), m_d(std::make_unique<Device>()) {
  Device& d = *m_d;
  d.device = device;
  ICEDEM_CUDA_CHECK(cudaSetDevice(device));
  ICEDEM_CUDA_CHECK(cudaGetDeviceProperties(&d.prop, device));
  ICEDEM_CUDA_CHECK(cudaStreamCreateWithFlags(&d.stream, cudaStreamNonBlocking));
  d.tune = gpu::GpuTuning::fromEnvironment();
  d.phys = d.tune.phys;
  d.prof.on = d.tune.profile;
  d.reduce_out.reserve(8);
  d.sums.reserve(8);
  d.tally.reserve(8);
  ICEDEM_CUDA_CHECK(cudaMemsetAsync(d.tally.p, 0, kStepCounts * sizeof(int64_t), d.stream));
  d.pile_state.reserve(1);
  d.h_pile_state.reserve(1);
  ICEDEM_CUDA_CHECK(cudaMemsetAsync(d.pile_state.p, 0, sizeof(PileState), d.stream));
  d.num_selected.reserve(1);
  d.h_reduce.reserve(8);
  d.h_sums.reserve(8);
  d.local_of_gid.reserve(static_cast<size_t>(std::max<int64_t>(global_count, 1)));
}

ParticleSystemGPU::~ParticleSystemGPU() {
  Device& d = *m_d;
  if (d.prof.on) {
    std::fprintf(stderr, "gpu profile: device %d (%s), ", d.device, d.prop.name);
    d.tune.describe(stderr);
    d.prof.report(stderr);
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
std::string ParticleSystemGPU::forceLaunch() const { return m_d->tune.force.name(); }
const std::string& ParticleSystemGPU::forceLaunchDecision() const { return m_d->tune.line; }
void ParticleSystemGPU::retuneForces() {
  m_d->tune.decided = false;
  m_d->tune.line.clear();
}

void ParticleSystemGPU::syncToDevice() {
  Device& d = *m_d;
  gpu::Timed timed(d.prof, d.stream, gpu::kToDevice);
  const auto t0 = gpu::Clock::now();
  const int no = m_host.nOwned(), nt = m_host.nTotal();
  d.ensureCapacity(nt);
  double bytes = 0;
  gpu::forEachArray(m_host, d.v, [&](auto& hv, auto*& dp, int per, bool owned) {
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
    forEachDevice(static_cast<int>(n), gpu::ToSlotMajorBody<T>{st, dp, per, d.v.slot_stride},
                  d.stream);
  });
  d.v.n_owned = no;
  d.v.n_total = nt;
  d.sync();
  d.current = true;
  d.bonds_split = false;  // the host's bonds have both copies level
  d.last_touching = -1;
  ++d.copies_to_device;
  d.to_device_s = gpu::secondsSince(t0);
  d.sync_bytes = bytes;
}

void ParticleSystemGPU::syncToHost() {
  Device& d = *m_d;
  if (!d.current) return;  // nothing uploaded yet: the host holds the state
  d.settleBonds();
  gpu::Timed timed(d.prof, d.stream, gpu::kToHost);
  const auto t0 = gpu::Clock::now();
  const int no = d.v.n_owned, nt = d.v.n_total;
  m_host.resize(no, nt);
  double bytes = 0;
  gpu::forEachArray(m_host, d.v, [&](auto& hv, auto*& dp, int per, bool owned) {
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
    forEachDevice(static_cast<int>(n), gpu::ToParticleMajorBody<T>{dp, st, per, d.v.slot_stride},
                  d.stream);
    ICEDEM_CUDA_CHECK(
        cudaMemcpyAsync(hv.data(), st, n * sizeof(T), cudaMemcpyDeviceToHost, d.stream));
  });
  d.sync();
  ++d.copies_to_host;
  d.to_host_s = gpu::secondsSince(t0);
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

void ParticleSystemGPU::kickDrift(const StepParams& s, double speed_mid) {
  ensureDevice();
  gpu::Timed timed(m_d->prof, m_d->stream, gpu::kKickDrift);
  m_d->phys->kickDrift(m_d->v, s, speed_mid, m_d->stream);
}

void ParticleSystemGPU::computeForces(const StepParams& s, ForcePart part) {
  ensureDevice();
  Device& d = *m_d;
  // The first evaluation (after the first neighbour build) decides the
  // launch, measuring it unless told otherwise: outside the profile's time.
  if (!d.tune.decided) d.tuneForces(s);
  if (!d.tune.force.once) d.settleBonds();  // it reads every slot's own copy
  gpu::Timed timed(d.prof, d.stream, gpu::kForces);
  d.last_touching = -1;
  const int32_t* list = nullptr;  // null: every owned particle
  int n = d.v.n_owned;
  if (part != ForcePart::All) {
    const int k = forcePartIndex(part);
    n = d.part_count[k];
    if (n == 0) return;
    list = d.part_list[k].p;
  }
  d.launchForces(d.tune.force, d.v, s, list, n);
  if (d.tune.force.once) d.bonds_split = true;
  // A step's Interior and Halo parts share one parity.
  if (part != ForcePart::Interior) d.bond_parity ^= 1;
}

void ParticleSystemGPU::Device::settleBonds() {
  if (!bonds_split) return;
  forEachDevice(v.n_owned, SettleBondCopies{v, bond_parity ^ 1}, stream);
  bonds_split = false;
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
  gpu::Timed timed(m_d->prof, m_d->stream, gpu::kKick);
  m_d->phys->kick(m_d->v, s, m_d->stream);
}

void ParticleSystemGPU::maxOfAsync(const double* in, int n, int slot) {
  Device& d = *m_d;
  d.cub([&](void* t, size_t& b) {
    return cub::DeviceReduce::Max(t, b, in, d.reduce_out.p + slot, n, d.stream);
  });
}

double ParticleSystemGPU::maxOf(const double* in, int n) {
  Device& d = *m_d;
  maxOfAsync(in, n, 0);
  ICEDEM_CUDA_CHECK(cudaMemcpyAsync(d.h_reduce.p, d.reduce_out.p, sizeof(double),
                                    cudaMemcpyDeviceToHost, d.stream));
  d.sync();
  return d.h_reduce.p[0];
}

RebuildCheck ParticleSystemGPU::rebuildCheck(double half_skin) {
  ensureDevice();
  Device& d = *m_d;
  gpu::Timed timed(d.prof, d.stream, gpu::kDisplacement);
  const int n = d.v.n_owned;
  RebuildCheck c;
  if (n == 0) {
    c.overrun = -HUGE_VAL;
    return c;
  }
  // Four maxima queued on the stream, one copy, one wait: the check's only
  // round trip. The displacement is the exact physics build's (it decides a
  // rebuild); the other three only schedule the next check.
  const size_t un = static_cast<size_t>(n);
  double* out = d.scratch.reserve(4 * un);
  d.phys->displacementSq(d.v, out, d.stream);
  forEachDevice(n, AllowanceOverrun{d.v, half_skin * half_skin, out + un}, d.stream);
  forEachDevice(n, SpeedSq{d.v, out + 2 * un}, d.stream);
  forEachDevice(n, ForceSq{d.v, out + 3 * un}, d.stream);
  for (int k = 0; k < 4; ++k) maxOfAsync(out + k * un, n, k);
  ICEDEM_CUDA_CHECK(cudaMemcpyAsync(d.h_reduce.p, d.reduce_out.p, 4 * sizeof(double),
                                    cudaMemcpyDeviceToHost, d.stream));
  d.sync();
  c.excess2 = d.h_reduce.p[0];
  c.overrun = d.h_reduce.p[1];
  c.speed2 = d.h_reduce.p[2];
  c.force2 = d.h_reduce.p[3];
  return c;
}

double ParticleSystemGPU::maxDisplacementSq() {
  ensureDevice();
  Device& d = *m_d;
  gpu::Timed timed(d.prof, d.stream, gpu::kDisplacement);
  const int n = d.v.n_owned;
  if (n == 0) return 0.0;
  double* out = d.scratch.reserve(static_cast<size_t>(n));
  d.phys->displacementSq(d.v, out, d.stream);
  return maxOf(out, n);
}

double ParticleSystemGPU::maxSpeedSq() {
  ensureDevice();
  Device& d = *m_d;
  gpu::Timed timed(d.prof, d.stream, gpu::kDisplacement);
  const int n = d.v.n_owned;
  if (n == 0) return 0.0;
  // Not a physics launch (no FMA variant needed): the guard's maximum only.
  double* out = d.scratch.reserve(static_cast<size_t>(n));
  forEachDevice(n, SpeedSq{d.v, out}, d.stream);
  return maxOf(out, n);
}

StepCounts ParticleSystemGPU::counts() {
  ensureDevice();
  Device& d = *m_d;
  gpu::Timed timed(d.prof, d.stream, gpu::kCounts);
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

// The step's counts stay on the device: tallyCounts only queues the sum
// into the tally (touching, this step's alone, is zeroed first), and the
// host reads it at history samples, checkpoints and the end (takeCounts).
void ParticleSystemGPU::tallyCounts() {
  ensureDevice();
  Device& d = *m_d;
  gpu::Timed timed(d.prof, d.stream, gpu::kCounts);
  unsigned long long* out = reinterpret_cast<unsigned long long*>(d.tally.p);
  ICEDEM_CUDA_CHECK(cudaMemsetAsync(out + 3, 0, sizeof(int64_t), d.stream));
  const int n = d.v.n_owned;
  if (n > 0)
    forEachDevice(n, StepCountsBody{d.v.failures, d.v.overflow, d.v.missing, d.v.pile_touch, out},
                  d.stream);
}

StepCounts ParticleSystemGPU::takeCounts() {
  ensureDevice();
  Device& d = *m_d;
  gpu::Timed timed(d.prof, d.stream, gpu::kCounts);
  ICEDEM_CUDA_CHECK(cudaMemcpyAsync(d.h_sums.p, d.tally.p, kStepCounts * sizeof(int64_t),
                                    cudaMemcpyDeviceToHost, d.stream));
  // Zero the sums; touching (slot 3) is a state and stays.
  ICEDEM_CUDA_CHECK(cudaMemsetAsync(d.tally.p, 0, 3 * sizeof(int64_t), d.stream));
  ICEDEM_CUDA_CHECK(cudaMemsetAsync(d.tally.p + 4, 0, 2 * sizeof(int64_t), d.stream));
  d.sync();
  StepCounts c;
  c.failures = d.h_sums.p[0];
  c.overflow = d.h_sums.p[1];
  c.missing = d.h_sums.p[2];
  c.touching = d.h_sums.p[3];
  c.failures_shear = d.h_sums.p[4];
  c.failures_instant = d.h_sums.p[5];
  return c;
}

const PileState* ParticleSystemGPU::pileState() { return m_d->pile_state.p; }

void ParticleSystemGPU::setPileState(const PileState& s) {
  Device& d = *m_d;
  d.sync();  // the pinned copy may still feed the previous upload
  *d.h_pile_state.p = s;
  ICEDEM_CUDA_CHECK(cudaMemcpyAsync(d.pile_state.p, d.h_pile_state.p, sizeof(PileState),
                                    cudaMemcpyHostToDevice, d.stream));
}

PileState ParticleSystemGPU::readPileState() {
  Device& d = *m_d;
  ICEDEM_CUDA_CHECK(cudaMemcpyAsync(d.h_pile_state.p, d.pile_state.p, sizeof(PileState),
                                    cudaMemcpyDeviceToHost, d.stream));
  d.sync();
  return *d.h_pile_state.p;
}

// One rank: the touching particles compacted in local (= gid) order, their
// count left on the device, and one thread sums and advances the pile (the
// physics launcher: the exact build's arithmetic, as the host's).
void ParticleSystemGPU::advancePile(double dt_finish, double dt_begin) {
  ensureDevice();
  Device& d = *m_d;
  gpu::Timed timed(d.prof, d.stream, gpu::kPile);
  const int n = d.v.n_owned;
  int32_t* sel = d.sel_idx.reserve(static_cast<size_t>(std::max(n, 1)));
  int* num = d.num_selected.p;
  if (n > 0) {
    const int32_t* flags = d.v.pile_touch;
    d.cub([&](void* t, size_t& b) {
      return cub::DeviceSelect::Flagged(t, b, thrust::counting_iterator<int32_t>(0), flags, sel,
                                        num, n, d.stream);
    });
  } else {
    ICEDEM_CUDA_CHECK(cudaMemsetAsync(num, 0, sizeof(int), d.stream));
  }
  d.phys->advancePile(d.v, sel, num, d.pile_state.p, dt_finish, dt_begin, d.stream);
}

std::vector<PileContribution> ParticleSystemGPU::pileContributions() {
  ensureDevice();
  Device& d = *m_d;
  gpu::Timed timed(d.prof, d.stream, gpu::kPile);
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
