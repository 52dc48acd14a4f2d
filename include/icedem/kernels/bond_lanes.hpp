#pragma once
/// \file bond_lanes.hpp
/// Packing two or four bonds' vectors into the lanes of lanes::Double2 or
/// lanes::Double4 and taking one bond's values back out, for the CPU's bond
/// pass several bonds at a time (BondPairPass::two and four,
/// kernels/pair_forces.hpp). Host only. Moving a double in or out of a lane
/// moves its bits: nothing here rounds.
#include "icedem/core/packed_double.hpp"
#include "icedem/core/vec3.hpp"
#include "icedem/physics/parallel_bond.hpp"

namespace icedem {
namespace lanes {

inline Vec3T<Double2> pack(const Vec3& a, const Vec3& b) {
  return {Double2::of(a.x, b.x), Double2::of(a.y, b.y), Double2::of(a.z, b.z)};
}

inline Vec3T<Double4> pack(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return {Double4::of(a.x, b.x, c.x, d.x), Double4::of(a.y, b.y, c.y, d.y),
          Double4::of(a.z, b.z, c.z, d.z)};
}

/// Lane k of a packed vector, load or forces (D: Double2 or Double4).
template <class D>
inline Vec3 lane(const Vec3T<D>& v, int k) {
  return {v.x.v[k], v.y.v[k], v.z.v[k]};
}

template <class D>
inline BondLoad lane(const BondLoadT<D>& L, int k) {
  BondLoad o;
  o.fn_a = lane(L.fn_a, k);
  o.fs_a = lane(L.fs_a, k);
  o.m_b = lane(L.m_b, k);
  o.fn = L.fn.v[k];
  o.sigma = L.sigma.v[k];
  o.tau = L.tau.v[k];
  o.sigma_c = L.sigma_c.v[k];
  o.open_n = L.open_n.v[k];
  o.open_s = L.open_s.v[k];
  return o;
}

template <class D>
inline BondForces lane(const BondForcesT<D>& F, int k) {
  return {lane(F.force_a, k), lane(F.torque_a, k), lane(F.torque_b, k)};
}

}  // namespace lanes
}  // namespace icedem
