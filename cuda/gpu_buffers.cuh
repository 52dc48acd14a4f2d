#pragma once
/// \file gpu_buffers.cuh
/// Allocations of the CUDA backend that only grow: device memory
/// (cudaMalloc) and page-locked host memory (cudaMallocHost), one template
/// with the allocator as its parameter. Contents are not kept on growth.
#include <cuda_runtime.h>

#include <algorithm>
#include <cstddef>

#include "cuda_check.cuh"

namespace icedem {
namespace gpu {

struct DeviceMemory {
  static cudaError_t allocate(void** p, size_t bytes) { return cudaMalloc(p, bytes); }
  static cudaError_t release(void* p) { return cudaFree(p); }
};

struct PinnedMemory {
  static cudaError_t allocate(void** p, size_t bytes) { return cudaMallocHost(p, bytes); }
  static cudaError_t release(void* p) { return cudaFreeHost(p); }
};

template <class T, class Memory>
struct GrowingBuffer {
  T* p = nullptr;
  size_t n = 0;
  GrowingBuffer() = default;
  GrowingBuffer(const GrowingBuffer&) = delete;
  GrowingBuffer& operator=(const GrowingBuffer&) = delete;
  ~GrowingBuffer() {
    if (p) Memory::release(p);
  }
  T* reserve(size_t k) {
    if (k <= n && p) return p;
    if (p) {
      // Work queued on a stream may still read the old buffer (growth is rare).
      ICEDEM_CUDA_CHECK(cudaDeviceSynchronize());
      ICEDEM_CUDA_CHECK(Memory::release(p));
    }
    p = nullptr;
    n = 0;
    const size_t want = std::max<size_t>(k + k / 4, 64);
    void* q = nullptr;
    ICEDEM_CUDA_CHECK(Memory::allocate(&q, want * sizeof(T)));
    p = static_cast<T*>(q);
    n = want;
    return p;
  }
};

template <class T>
using DeviceArray = GrowingBuffer<T, DeviceMemory>;
template <class T>
using PinnedArray = GrowingBuffer<T, PinnedMemory>;

}  // namespace gpu
}  // namespace icedem
