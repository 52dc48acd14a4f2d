#pragma once
/// \file vec3.hpp
/// A 3-vector usable on host and device (no STL), over a scalar type R:
/// double everywhere (Vec3), and on the CPU also lanes::Double2, two
/// vectors at a time (core/packed_double.hpp), so that a law written once over R
/// runs on both (physics/parallel_bond.hpp).
#include <cmath>

#include "icedem/core/hd.hpp"

namespace icedem {

template <class R>
struct Vec3T {
  R x, y, z;
};
using Vec3 = Vec3T<double>;

/// The scalar in `s * v` takes v's type without being deduced from s, so a
/// double (or an int) scales a Vec3T of any R, as it did a Vec3.
template <class T>
struct NonDeduced {
  using type = T;
};

/// c ? a : b, the scalar form of lanes::select: a law written over R says
/// select(cond, a, b) where a scalar law would say cond ? a : b.
ICEDEM_HD ICEDEM_INLINE double select(bool c, double a, double b) { return c ? a : b; }

template <class R>
ICEDEM_HD ICEDEM_INLINE Vec3T<R> operator+(Vec3T<R> a, Vec3T<R> b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
template <class R>
ICEDEM_HD ICEDEM_INLINE Vec3T<R> operator-(Vec3T<R> a, Vec3T<R> b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
template <class R>
ICEDEM_HD ICEDEM_INLINE Vec3T<R> operator-(Vec3T<R> a) {
  return {-a.x, -a.y, -a.z};
}
template <class R>
ICEDEM_HD ICEDEM_INLINE Vec3T<R> operator*(typename NonDeduced<R>::type s, Vec3T<R> a) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class R>
ICEDEM_HD ICEDEM_INLINE Vec3T<R> operator*(Vec3T<R> a, typename NonDeduced<R>::type s) {
  return {s * a.x, s * a.y, s * a.z};
}
template <class R>
ICEDEM_HD ICEDEM_INLINE Vec3T<R>& operator+=(Vec3T<R>& a, Vec3T<R> b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
template <class R>
ICEDEM_HD ICEDEM_INLINE Vec3T<R>& operator-=(Vec3T<R>& a, Vec3T<R> b) {
  a.x -= b.x;
  a.y -= b.y;
  a.z -= b.z;
  return a;
}
template <class R>
ICEDEM_HD ICEDEM_INLINE R dot(Vec3T<R> a, Vec3T<R> b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class R>
ICEDEM_HD ICEDEM_INLINE Vec3T<R> cross(Vec3T<R> a, Vec3T<R> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class R>
ICEDEM_HD ICEDEM_INLINE R norm(Vec3T<R> a) {
  return sqrt(dot(a, a));
}

/// Removes the component along the unit vector n and restores the original
/// magnitude: how a stored tangential history follows a rotating contact
/// plane (physics.md §3, "rotated into the current tangent plane"). The scale
/// |v| / |t| is formed as sqrt(|v|^2 / |t|^2): one square root instead of
/// two, the same factor to round-off (|t| <= |v|, so the ratio is >= 1 and
/// overflows only for a v within 1e-154 rad of n, never met: a step turns a
/// pair by ~1e-5 rad). A zero v, or one along n, gives exactly zero: chosen
/// per component (select), not branched on, so that two lanes can take
/// different sides.
template <class R>
ICEDEM_HD ICEDEM_INLINE Vec3T<R> rotateIntoPlane(Vec3T<R> v, Vec3T<R> n) {
  const R before2 = dot(v, v);
  const Vec3T<R> t = v - dot(v, n) * n;
  const R after2 = dot(t, t);
  const auto degenerate = after2 <= R(0.0) || before2 <= R(0.0);
  const R scale = sqrt(before2 / after2);
  return {select(degenerate, R(0.0), scale * t.x), select(degenerate, R(0.0), scale * t.y),
          select(degenerate, R(0.0), scale * t.z)};
}

}  // namespace icedem
