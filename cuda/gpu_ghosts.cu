// The CUDA backend's ghost staging: a rebuild's ghost records through host
// vectors, and the per-step refresh in device buffers (CUDA-aware MPI) or
// pinned host buffers, with the upload queued behind the Interior forces.
#include <vector>

#include "gpu_device.cuh"
#include "icedem/kernels/pack.hpp"

namespace icedem {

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
  gpu::Timed timed(d.prof, d.stream, gpu::kPackGhosts);
  const double* buf = d.packGhostRecords(0, idx);
  d.toHost(buf, idx.size() * kGhostRecordWords, d.ghost_pinned_out[0], out);
}

void ParticleSystemGPU::unpackGhosts(int first, const std::vector<double>& in) {
  ensureDevice();
  Device& d = *m_d;
  gpu::Timed timed(d.prof, d.stream, gpu::kUnpackGhosts);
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
  gpu::Timed timed(d.prof, d.stream, gpu::kPackGhosts);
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
  gpu::Timed timed(d.prof, d.stream, gpu::kUnpackGhosts);
  if (n == 0) return;
  side &= 1;
  const size_t words = static_cast<size_t>(n) * kGhostRecordWords;
  double* dev = d.ghost_side_in[side].reserve(words);
  if (!d.refresh_on_device)
    ICEDEM_CUDA_CHECK(cudaMemcpyAsync(dev, d.ghost_pinned_in[side].p, words * sizeof(double),
                                      cudaMemcpyHostToDevice, d.stream));
  d.unpackGhostRecords(first, n, dev);
}

}  // namespace icedem
