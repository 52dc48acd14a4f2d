#pragma once
/// \file packed_double.hpp
/// N doubles computed as one (the CPU's packed doubles: two in SSE2 on
/// x86-64 or NEON on AArch64, four in AVX where the translation unit is
/// built for it, src/cpu/fused_sweep_avx2.cpp), so that the CPU's bond pass
/// can run the one bond law (physics/parallel_bond.hpp, written over a
/// scalar type R) on two or four bonds at a time. Host only: the GPU runs
/// the law on R = double.
///
/// Why the bits are those of the scalar law: every operation here is one
/// IEEE-754 operation per lane, the same as the scalar instruction (add,
/// subtract, multiply, divide and square root correctly rounded; negation,
/// fabs and select only move bits), and the build forbids contraction into
/// fused multiply-adds (-ffp-contract=off, and no -mfma for the AVX2 file,
/// CMakeLists.txt), for packed operations as for scalar ones. So lane k of a
/// packed evaluation is the scalar evaluation of lane k's inputs, bit for
/// bit, for every input (NaN payloads aside, which no law produces).
///
/// Without AVX a 4-lane vector is two SSE2 halves: the same bits, but no
/// faster than two lanes (measured, docs/benchmarks.md), so only the AVX2
/// build of the sweep uses Double4.
#if defined(__CUDACC__)
#error "packed_double.hpp is host-only: the GPU evaluates the bond law on double"
#endif
#include <cmath>
#include <cstdint>
#if defined(__AVX__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#elif defined(__aarch64__)
#include <arm_neon.h>
#endif

namespace icedem {
namespace lanes {

/// GCC/Clang vector types of N doubles and of N 64-bit masks.
template <int N>
struct VectorOf {
  typedef double D __attribute__((vector_size(8 * N)));
  typedef int64_t I __attribute__((vector_size(8 * N)));
};

/// A lane mask: all ones where a comparison held, zero elsewhere.
template <int N>
struct MaskN {
  typename VectorOf<N>::I m;
  friend MaskN operator||(MaskN a, MaskN b) { return {a.m | b.m}; }
};

/// N doubles. The operators are hidden friends (functions, not templates),
/// so that a run constant (a double) converts implicitly and the law's text
/// reads the same for R = double and R = PackedDouble<N>.
template <int N>
struct PackedDouble {
  using V = typename VectorOf<N>::D;
  using I = typename VectorOf<N>::I;
  V v;
  PackedDouble() = default;
  /// A run constant of a law (a stiffness, dt, 0.0) in every lane.
  PackedDouble(double s) : v(V{} + s) {}  // NOLINT(google-explicit-constructor)
  explicit PackedDouble(V x) : v(x) {}
  template <class... A>
  static PackedDouble of(A... a) {
    static_assert(sizeof...(A) == N, "one value a lane");
    return PackedDouble(V{a...});
  }
  double lane0() const { return v[0]; }
  double lane1() const { return v[1]; }

  friend PackedDouble operator+(PackedDouble a, PackedDouble b) { return PackedDouble(a.v + b.v); }
  friend PackedDouble operator-(PackedDouble a, PackedDouble b) { return PackedDouble(a.v - b.v); }
  friend PackedDouble operator*(PackedDouble a, PackedDouble b) { return PackedDouble(a.v * b.v); }
  friend PackedDouble operator/(PackedDouble a, PackedDouble b) { return PackedDouble(a.v / b.v); }
  friend PackedDouble operator-(PackedDouble a) { return PackedDouble(-a.v); }
  friend PackedDouble& operator+=(PackedDouble& a, PackedDouble b) {
    a.v += b.v;
    return a;
  }
  friend MaskN<N> operator<(PackedDouble a, PackedDouble b) { return {a.v < b.v}; }
  friend MaskN<N> operator>(PackedDouble a, PackedDouble b) { return {a.v > b.v}; }
  friend MaskN<N> operator<=(PackedDouble a, PackedDouble b) { return {a.v <= b.v}; }
  friend MaskN<N> operator>=(PackedDouble a, PackedDouble b) { return {a.v >= b.v}; }

  /// Lane-wise c ? a : b (bits moved, nothing computed).
  friend PackedDouble select(MaskN<N> c, PackedDouble a, PackedDouble b) {
    return PackedDouble((V)((c.m & (I)a.v) | (~c.m & (I)b.v)));
  }
  /// |a|: the sign bit cleared, as the scalar fabs does.
  friend PackedDouble fabs(PackedDouble a) {
    const I sign = I{} + INT64_MIN;
    return PackedDouble((V)((I)a.v & ~sign));
  }
  /// The correctly rounded square root of each lane: one instruction where
  /// the lanes fill a register, else lane by lane (the same IEEE operation).
  friend PackedDouble sqrt(PackedDouble a) {
#if defined(__SSE2__)
    if constexpr (N == 2) return PackedDouble(_mm_sqrt_pd(a.v));
#endif
#if defined(__AVX__)
    if constexpr (N == 4) return PackedDouble(_mm256_sqrt_pd(a.v));
#endif
#if defined(__aarch64__)
    if constexpr (N == 2) return PackedDouble((V)vsqrtq_f64((float64x2_t)a.v));
#endif
    PackedDouble r;
    for (int k = 0; k < N; ++k) r.v[k] = std::sqrt(a.v[k]);
    return r;
  }
};

using Double2 = PackedDouble<2>;
using Double4 = PackedDouble<4>;

}  // namespace lanes
}  // namespace icedem
