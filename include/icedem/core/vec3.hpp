#pragma once
/// \file vec3.hpp
/// A 3-vector of doubles usable on host and device (no STL).
#include <cmath>

#include "icedem/core/hd.hpp"

namespace icedem {

struct Vec3 {
  double x, y, z;
};

ICEDEM_HD ICEDEM_INLINE Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
ICEDEM_HD ICEDEM_INLINE Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
ICEDEM_HD ICEDEM_INLINE Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
ICEDEM_HD ICEDEM_INLINE Vec3 operator*(double s, Vec3 a) { return {s * a.x, s * a.y, s * a.z}; }
ICEDEM_HD ICEDEM_INLINE Vec3 operator*(Vec3 a, double s) { return {s * a.x, s * a.y, s * a.z}; }
ICEDEM_HD ICEDEM_INLINE Vec3& operator+=(Vec3& a, Vec3 b) {
  a.x += b.x;
  a.y += b.y;
  a.z += b.z;
  return a;
}
ICEDEM_HD ICEDEM_INLINE Vec3& operator-=(Vec3& a, Vec3 b) {
  a.x -= b.x;
  a.y -= b.y;
  a.z -= b.z;
  return a;
}
ICEDEM_HD ICEDEM_INLINE double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
ICEDEM_HD ICEDEM_INLINE Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
ICEDEM_HD ICEDEM_INLINE double norm(Vec3 a) { return sqrt(dot(a, a)); }

/// Removes the component along the unit vector n and restores the original
/// magnitude: how a stored tangential history follows a rotating contact
/// plane (physics.md §3, "rotated into the current tangent plane"). The scale
/// |v| / |t| is formed as sqrt(|v|^2 / |t|^2): one square root instead of
/// two, the same factor to round-off (|t| <= |v|, so the ratio is >= 1 and
/// overflows only for a v within 1e-154 rad of n, never met: a step turns a
/// pair by ~1e-5 rad).
ICEDEM_HD ICEDEM_INLINE Vec3 rotateIntoPlane(Vec3 v, Vec3 n) {
  const double before2 = dot(v, v);
  const Vec3 t = v - dot(v, n) * n;
  const double after2 = dot(t, t);
  if (after2 <= 0.0 || before2 <= 0.0) return {0.0, 0.0, 0.0};
  return sqrt(before2 / after2) * t;
}

}  // namespace icedem
