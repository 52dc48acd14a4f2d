#pragma once
/// \file bond_lanes.hpp
/// Packing two bonds' vectors into the lanes of lanes::Double2 and taking
/// one bond's values back out, for the CPU's bond pass two bonds at a time
/// (BondPairPass::two, kernels/pair_forces.hpp). Host only. Moving a double
/// in or out of a lane moves its bits: nothing here rounds.
#include "icedem/core/double2.hpp"
#include "icedem/core/vec3.hpp"
#include "icedem/physics/parallel_bond.hpp"

namespace icedem {
namespace lanes {

inline Vec3T<Double2> pack(const Vec3& a, const Vec3& b) {
  return {Double2::of(a.x, b.x), Double2::of(a.y, b.y), Double2::of(a.z, b.z)};
}

inline Vec3 lane(const Vec3T<Double2>& v, int k) { return {v.x.v[k], v.y.v[k], v.z.v[k]}; }

inline BondLoad lane(const BondLoadT<Double2>& L, int k) {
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

inline BondForces lane(const BondForcesT<Double2>& F, int k) {
  return {lane(F.force_a, k), lane(F.torque_a, k), lane(F.torque_b, k)};
}

}  // namespace lanes
}  // namespace icedem
