// The CUDA backend's neighbour-list pipeline (ParticleSystemGPU::buildNeighbors):
// gid map and bond partners, bounding box, cell sort (CUB, stable, as the
// CPU's counting sort), cell starts, the lists and rebuild allowances, the
// force parts. The grid and every list come out as the CPU's, bit for bit.
#include <thrust/iterator/counting_iterator.h>

#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_reduce.cuh>
#include <cub/device/device_select.cuh>

#include "gpu_device.cuh"
#include "icedem/kernels/neighbors.hpp"

namespace icedem {

namespace {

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

/// Sets *out when an owned particle's gid is not below the next one's
/// (a plain store of 1 from any thread that finds one), item i < n_owned - 1.
struct GidOrderBody {
  const int64_t* gid;
  int* out;
  __device__ void operator()(int i) const {
    if (gid[i] >= gid[i + 1]) *out = 1;
  }
};

}  // namespace

int64_t ParticleSystemGPU::buildNeighbors(const NeighborBuild& nb) {
  const double cutoff = nb.cutoff;
  ensureDevice();
  Device& d = *m_d;
  d.settleBonds();  // before the partner refresh changes the pair codes
  gpu::Timed timed(d.prof, d.stream, gpu::kNeighbors);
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
    // Owned particles in gid order (ownedInGidOrder): the pile's sum order.
    int* unordered = d.num_selected.p + 3;
    ICEDEM_CUDA_CHECK(cudaMemsetAsync(unordered, 0, sizeof(int), d.stream));
    if (no > 1) forEachDevice(no - 1, GidOrderBody{v.gid, unordered}, d.stream);
    ICEDEM_CUDA_CHECK(
        cudaMemcpyAsync(d.h_sums.p + 7, unordered, sizeof(int), cudaMemcpyDeviceToHost, d.stream));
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
    int unordered_host = 0;
    std::memcpy(&unordered_host, d.h_sums.p + 7, sizeof(int));
    m_owned_in_gid_order = unordered_host == 0;
  } else {
    m_owned_in_gid_order = true;
  }
  d.last_touching = -1;
  return over;
}

}  // namespace icedem
