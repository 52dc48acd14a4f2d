#pragma once
// A host emulation of the few CUDA runtime calls the CUDA backend makes, so
// that its glue (mirrors, syncs, sorting, ghost staging, the state machine)
// is tested by the host compiler where there is no GPU. Device memory is
// plain heap memory, filled with 0x7F bytes on allocation (1.4e306 as a
// double, 2139062143 as an int) so a field that was never uploaded shows.
// Everything is synchronous: races are not emulated.
#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <cstring>

#define ICEDEM_FAKE_CUDA 1
#define __global__
#define __device__
#define __host__
#define __launch_bounds__(...)
#define __forceinline__ inline

enum cudaError_t { cudaSuccess = 0, cudaErrorMemoryAllocation = 2, cudaErrorNoDevice = 100 };
using cudaStream_t = void*;
enum cudaMemcpyKind {
  cudaMemcpyHostToHost,
  cudaMemcpyHostToDevice,
  cudaMemcpyDeviceToHost,
  cudaMemcpyDeviceToDevice
};
constexpr unsigned cudaStreamNonBlocking = 1;
struct cudaDeviceProp {
  char name[256];
  int multiProcessorCount;
  int l2CacheSize;
  int major, minor;
};
struct FakeDim3 {
  unsigned x = 0, y = 0, z = 0;
};
static const FakeDim3 blockIdx{}, blockDim{}, gridDim{}, threadIdx{};

inline const char* cudaGetErrorName(cudaError_t e) { return e == cudaSuccess ? "cudaSuccess" : "cudaErrorFake"; }
inline const char* cudaGetErrorString(cudaError_t e) { return e == cudaSuccess ? "no error" : "fake error"; }
inline cudaError_t cudaGetLastError() { return cudaSuccess; }

/// Bytes currently allocated (tests can check for leaks).
inline long long& fakeCudaLiveAllocations() {
  static long long n = 0;
  return n;
}

template <class T>
cudaError_t cudaMalloc(T** p, size_t bytes) {
  void* q = std::malloc(bytes ? bytes : 1);
  if (!q) return cudaErrorMemoryAllocation;
  std::memset(q, 0x7F, bytes);
  *p = static_cast<T*>(q);
  ++fakeCudaLiveAllocations();
  return cudaSuccess;
}
inline cudaError_t cudaFree(void* p) {
  if (p) --fakeCudaLiveAllocations();
  std::free(p);
  return cudaSuccess;
}
template <class T>
cudaError_t cudaMallocHost(T** p, size_t bytes) {
  return cudaMalloc(p, bytes);
}
inline cudaError_t cudaFreeHost(void* p) { return cudaFree(p); }
inline cudaError_t cudaMemcpyAsync(void* dst, const void* src, size_t bytes, cudaMemcpyKind, cudaStream_t = nullptr) {
  if (bytes) std::memmove(dst, src, bytes);
  return cudaSuccess;
}
inline cudaError_t cudaMemcpy2DAsync(void* dst, size_t dpitch, const void* src, size_t spitch,
                                     size_t width, size_t height, cudaMemcpyKind, cudaStream_t = nullptr) {
  for (size_t r = 0; r < height; ++r)
    std::memmove(static_cast<char*>(dst) + r * dpitch, static_cast<const char*>(src) + r * spitch, width);
  return cudaSuccess;
}
// Everything runs serially: an atomic is a plain read-modify-write.
inline unsigned long long atomicAdd(unsigned long long* p, unsigned long long v) {
  const unsigned long long old = *p;
  *p = old + v;
  return old;
}
inline cudaError_t cudaMemcpy(void* dst, const void* src, size_t bytes, cudaMemcpyKind k) {
  return cudaMemcpyAsync(dst, src, bytes, k);
}
inline cudaError_t cudaMemsetAsync(void* p, int v, size_t bytes, cudaStream_t = nullptr) {
  std::memset(p, v, bytes);
  return cudaSuccess;
}
inline cudaError_t cudaStreamSynchronize(cudaStream_t) { return cudaSuccess; }
inline cudaError_t cudaDeviceSynchronize() { return cudaSuccess; }
inline cudaError_t cudaStreamCreateWithFlags(cudaStream_t* s, unsigned) {
  static int token = 0;
  *s = &token;
  return cudaSuccess;
}
inline cudaError_t cudaStreamDestroy(cudaStream_t) { return cudaSuccess; }
// Events (the launch tuner's timing): everything is synchronous, so an
// event's time is the host's clock when it is recorded.
struct FakeCudaEvent {
  std::chrono::steady_clock::time_point t;
};
using cudaEvent_t = FakeCudaEvent*;
inline cudaError_t cudaEventCreate(cudaEvent_t* e) {
  *e = new FakeCudaEvent;
  return cudaSuccess;
}
inline cudaError_t cudaEventDestroy(cudaEvent_t e) {
  delete e;
  return cudaSuccess;
}
inline cudaError_t cudaEventRecord(cudaEvent_t e, cudaStream_t = nullptr) {
  e->t = std::chrono::steady_clock::now();
  return cudaSuccess;
}
inline cudaError_t cudaEventSynchronize(cudaEvent_t) { return cudaSuccess; }
inline cudaError_t cudaEventElapsedTime(float* ms, cudaEvent_t a, cudaEvent_t b) {
  *ms = std::chrono::duration<float, std::milli>(b->t - a->t).count();
  return cudaSuccess;
}
inline cudaError_t cudaSetDevice(int) { return cudaSuccess; }
enum cudaFuncAttribute { cudaFuncAttributePreferredSharedMemoryCarveout = 9 };
inline cudaError_t cudaGetDeviceCount(int* n) {
  *n = 1;
  return cudaSuccess;
}
inline cudaError_t cudaGetDeviceProperties(cudaDeviceProp* p, int) {
  std::memset(p, 0, sizeof *p);
  std::strcpy(p->name, "host emulation (fake CUDA)");
  p->multiProcessorCount = 1;
  return cudaSuccess;
}
