#pragma once
/// \file double2.hpp
/// Two doubles computed as one (the CPU's packed doubles: SSE2 on x86-64,
/// NEON on AArch64), so that the CPU's bond pass can run the one bond law
/// (physics/parallel_bond.hpp, written over a scalar type R) on two bonds at
/// a time. Host only: the GPU runs the law on R = double.
///
/// Why the bits are those of the scalar law: every operation here is one
/// IEEE-754 operation per lane, the same as the scalar instruction (add,
/// subtract, multiply, divide and square root correctly rounded; negation,
/// fabs and select only move bits), and the build forbids contraction into
/// fused multiply-adds (-ffp-contract=off, CMakeLists.txt), for packed
/// operations as for scalar ones. So lane k of a packed evaluation is the
/// scalar evaluation of lane k's inputs, bit for bit, for every input
/// (NaN payloads aside, which no law produces).
#if defined(__CUDACC__)
#error "double2.hpp is host-only: the GPU evaluates the bond law on double"
#endif
#include <cmath>
#include <cstdint>
#if defined(__SSE2__)
#include <emmintrin.h>
#elif defined(__aarch64__)
#include <arm_neon.h>
#endif

namespace icedem {
namespace lanes {

typedef double V2d __attribute__((vector_size(16)));
typedef int64_t V2i __attribute__((vector_size(16)));

/// A lane mask: all ones where a comparison held, zero elsewhere.
struct Mask2 {
  V2i m;
};

struct Double2 {
  V2d v;
  Double2() = default;
  /// A run constant of a law (a stiffness, dt, 0.0) in both lanes. Implicit,
  /// so that the law's text reads the same for R = double and R = Double2.
  Double2(double s) : v{s, s} {}  // NOLINT(google-explicit-constructor)
  explicit Double2(V2d x) : v(x) {}
  static Double2 of(double a, double b) { return Double2(V2d{a, b}); }
  double lane0() const { return v[0]; }
  double lane1() const { return v[1]; }
};

inline Double2 operator+(Double2 a, Double2 b) { return Double2(a.v + b.v); }
inline Double2 operator-(Double2 a, Double2 b) { return Double2(a.v - b.v); }
inline Double2 operator*(Double2 a, Double2 b) { return Double2(a.v * b.v); }
inline Double2 operator/(Double2 a, Double2 b) { return Double2(a.v / b.v); }
inline Double2 operator-(Double2 a) { return Double2(-a.v); }
inline Double2& operator+=(Double2& a, Double2 b) {
  a.v += b.v;
  return a;
}

inline Mask2 operator<(Double2 a, Double2 b) { return {a.v < b.v}; }
inline Mask2 operator>(Double2 a, Double2 b) { return {a.v > b.v}; }
inline Mask2 operator<=(Double2 a, Double2 b) { return {a.v <= b.v}; }
inline Mask2 operator>=(Double2 a, Double2 b) { return {a.v >= b.v}; }
inline Mask2 operator||(Mask2 a, Mask2 b) { return {a.m | b.m}; }

/// Lane-wise c ? a : b (bits moved, nothing computed).
inline Double2 select(Mask2 c, Double2 a, Double2 b) {
  return Double2((V2d)((c.m & (V2i)a.v) | (~c.m & (V2i)b.v)));
}

inline Double2 sqrt(Double2 a) {
#if defined(__SSE2__)
  return Double2(_mm_sqrt_pd(a.v));
#elif defined(__aarch64__)
  return Double2((V2d)vsqrtq_f64((float64x2_t)a.v));
#else
  return Double2::of(std::sqrt(a.v[0]), std::sqrt(a.v[1]));
#endif
}

/// |a|: the sign bit cleared, as the scalar fabs does.
inline Double2 fabs(Double2 a) {
  const V2i sign = {INT64_MIN, INT64_MIN};
  return Double2((V2d)((V2i)a.v & ~sign));
}

}  // namespace lanes
}  // namespace icedem
