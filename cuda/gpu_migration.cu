// The CUDA backend's side of a rebuild's migration: the owned x for the
// decomposition, packing the migrants' records, the stable compaction of the
// particles that stay and the unpacking of arrivals, all on the device.
#include <vector>

#include "gpu_device.cuh"
#include "icedem/kernels/pack.hpp"

namespace icedem {

const double* ParticleSystemGPU::ownedX() {
  ensureDevice();
  Device& d = *m_d;
  gpu::Timed timed(d.prof, d.stream, gpu::kOwnedX);
  d.toHost(d.v.x, static_cast<size_t>(d.v.n_owned), d.x_pinned, d.x_host);
  return d.x_host.data();
}

void ParticleSystemGPU::packParticles(const std::vector<int32_t>& idx, std::vector<double>& out) {
  ensureDevice();
  Device& d = *m_d;
  d.settleBonds();
  gpu::Timed timed(d.prof, d.stream, gpu::kPackParticles);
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
  d.settleBonds();
  gpu::Timed timed(d.prof, d.stream, gpu::kReplaceOwned);
  const int kept = static_cast<int>(keep.size());
  bool identity = kept <= d.v.n_owned;
  for (int k = 0; identity && k < kept; ++k) identity = keep[static_cast<size_t>(k)] == k;
  if (!identity && kept > 0) {
    // Stable compaction, array by array through the staging buffer.
    const int32_t* dk = d.toDevice(keep, d.move_idx_pinned, d.move_idx);
    ParticleStore dummy;
    gpu::forEachArray(dummy, d.v, [&](auto& hv, auto*& dp, int per, bool) {
      using T = typename std::decay_t<decltype(hv)>::value_type;
      T* st = reinterpret_cast<T*>(d.stage.reserve(d.cap * static_cast<size_t>(per) * sizeof(T)));
      forEachDevice(kept * per, gpu::GatherKeptBody<T>{dp, st, dk, kept, d.v.slot_stride},
                    d.stream);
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
  gpu::Timed timed(d.prof, d.stream, gpu::kResizeGhosts);
  d.grow(d.v.n_owned + n_ghosts);
  d.v.n_total = d.v.n_owned + n_ghosts;
}

}  // namespace icedem
