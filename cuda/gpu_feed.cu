// The CUDA backend's side of a feed event (endless ice, physics.md §10):
// the clearing marks, and the edits to the elements that stay, in place on
// the device. Only the marks (4 bytes an owned particle) and the event's
// short lists cross PCIe; creation and removal go through replaceOwned
// (gpu_migration.cu) like a migration's arrivals and departures.
#include <cstring>
#include <vector>

#include "gpu_device.cuh"
#include "icedem/kernels/feed.hpp"

namespace icedem {

void ParticleSystemGPU::clearMarks(const ClearRule& r, std::vector<int32_t>& marks) {
  ensureDevice();
  Device& d = *m_d;
  d.settleBonds();
  const int n = d.v.n_owned;
  marks.resize(static_cast<size_t>(n));
  if (n == 0) return;
  int32_t* dm = d.feed_marks.reserve(static_cast<size_t>(n));
  forEachDevice(n, ClearMark{d.v, r, dm}, d.stream);
  int32_t* pin = d.feed_marks_pinned.reserve(static_cast<size_t>(n));
  ICEDEM_CUDA_CHECK(cudaMemcpyAsync(pin, dm, static_cast<size_t>(n) * sizeof(int32_t),
                                    cudaMemcpyDeviceToHost, d.stream));
  d.sync();
  std::memcpy(marks.data(), pin, static_cast<size_t>(n) * sizeof(int32_t));
}

void ParticleSystemGPU::applyFeedEdit(const FeedEditLists& e) {
  ensureDevice();
  Device& d = *m_d;
  d.settleBonds();
  const int64_t* rm = d.toDevice(e.removed, d.feed_pinned[0], d.feed_list[0]);
  const int64_t* ag = d.toDevice(e.add_gid, d.feed_pinned[1], d.feed_list[1]);
  const int64_t* ap = d.toDevice(e.add_partner, d.feed_pinned[2], d.feed_list[2]);
  forEachDevice(d.v.n_owned,
                FeedEdit{d.v, rm, static_cast<int>(e.removed.size()), ag, ap,
                         static_cast<int>(e.add_gid.size()), e.release_lo, e.release_hi, e.layers,
                         e.row_lo, e.row_hi},
                d.stream);
  d.sync();
}

void ParticleSystemGPU::growGidSpace(int64_t n) {
  if (n <= m_global_count) return;
  m_global_count = n;
  m_d->local_of_gid.reserve(static_cast<size_t>(n));
}

}  // namespace icedem
