#pragma once
/// \file for_each_host.hpp
/// The CPU launch of a per-item body: an OpenMP loop. The CUDA backend
/// launches the same bodies as kernels (cuda/for_each.cuh).
namespace icedem {

/// Loops over more items than this run on OpenMP threads; shorter ones are
/// not worth a parallel region.
constexpr int kHostParallelMin = 8192;

template <class Body>
void forEachHost(int n, const Body& body) {
#pragma omp parallel for schedule(static) if (n > kHostParallelMin)
  for (int i = 0; i < n; ++i) body(i);
}

}  // namespace icedem
