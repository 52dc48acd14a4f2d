/// \file damped_stability.cpp
/// Bloch analysis of the damped, bonded HCP lattice under the code's
/// velocity Verlet (damped_stability.hpp, physics.md §2). Eigen does the
/// small dense eigenproblems: 12 degrees of freedom a wave vector (two
/// elements of the HCP basis, 3 translations and 3 rotations each).
#include "icedem/damped_stability.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace icedem {
namespace {

using Mat3 = Eigen::Matrix3d;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using CMat = Eigen::MatrixXcd;

/// A neighbour of basis element `from`: the basis element `to` at offset d.
struct Neighbour {
  int from, to;
  Eigen::Vector3d d;
};

/// The 12 neighbours of each of the two HCP basis elements, as
/// HcpLattice::position places them (rows D sqrt(3)/2 apart, B layers
/// shifted by (D/2, D sqrt(3)/6), layers D sqrt(2/3) apart).
std::vector<Neighbour> hcpNeighbours(double d) {
  const double dy = d * std::sqrt(3.0) / 2.0, dz = d * std::sqrt(2.0 / 3.0);
  const Eigen::Vector3d a1(d, 0, 0), a2(0.5 * d, dy, 0), a3(0, 0, 2.0 * dz);
  const Eigen::Vector3d basis[2] = {{0, 0, 0}, {0.5 * d, d * std::sqrt(3.0) / 6.0, dz}};
  std::vector<Neighbour> out;
  for (int from = 0; from < 2; ++from)
    for (int to = 0; to < 2; ++to)
      for (int i = -2; i <= 2; ++i)
        for (int j = -2; j <= 2; ++j)
          for (int k = -1; k <= 1; ++k) {
            const Eigen::Vector3d v = basis[to] + i * a1 + j * a2 + k * a3 - basis[from];
            if (std::fabs(v.norm() - d) < 1e-9 * d) out.push_back({from, to, v});
          }
  if (out.size() != 24) throw std::logic_error("HCP neighbour count is not 12 per element");
  return out;
}

Mat3 crossMatrix(const Eigen::Vector3d& n) {
  Mat3 m;
  m << 0, -n.z(), n.y(), n.z(), 0, -n.x(), -n.y(), n.x(), 0;
  return m;
}

/// Stiffness and damping of one pair (a, b) in the coordinates
/// [u_a, r theta_a, u_b, r theta_b] (rotations scaled by r so every block is
/// of one size), linearised from the laws as forces.hpp applies them: the
/// relative displacement of the contact point Delta = u_b - u_a + n x
/// (r theta_a + r theta_b) carries the bond's and the contact's normal and
/// shear springs and dashpots in parallel; the relative rotation carries the
/// bond's twist and bending springs (no dashpot).
void pairMatrices(const LatticeLaws& L, const Eigen::Vector3d& n, Mat12& k, Mat12& c) {
  const Mat3 nn = n * n.transpose();
  const Mat3 pt = Mat3::Identity() - nn;
  const Mat3 nx = crossMatrix(n);
  Eigen::Matrix<double, 3, 12> b = Eigen::Matrix<double, 3, 12>::Zero();
  b.block<3, 3>(0, 0) = -Mat3::Identity();
  b.block<3, 3>(0, 3) = nx;
  b.block<3, 3>(0, 6) = Mat3::Identity();
  b.block<3, 3>(0, 9) = nx;
  Eigen::Matrix<double, 3, 12> g = Eigen::Matrix<double, 3, 12>::Zero();
  g.block<3, 3>(0, 3) = -Mat3::Identity() / L.radius;
  g.block<3, 3>(0, 9) = Mat3::Identity() / L.radius;
  const BondLaw& bl = L.bond;
  const double w = L.bonds ? 1.0 : 0.0;
  const double k_n = L.contact.kn + w * bl.knb * bl.area;
  const double k_s = L.contact.ks + w * bl.ksb * bl.area;
  const double c_n = L.contact.cn + w * bl.cn;
  const double c_s = L.contact.cs + w * bl.cs;
  const Mat3 kc = k_n * nn + k_s * pt;
  const Mat3 cc = c_n * nn + c_s * pt;
  const Mat3 kr = w * (bl.ksb * bl.polar * nn + bl.knb * bl.inert * pt);
  k = b.transpose() * kc * b + g.transpose() * kr * g;
  c = b.transpose() * cc * b;
}

struct Lattice {
  std::vector<CMat> k, c;    ///< per wave vector, 12 x 12
  Eigen::VectorXd inv_mass;  ///< diagonal of M^-1 in the scaled coordinates
};

Lattice assemble(const LatticeLaws& laws) {
  const double d = 2.0 * laws.radius;
  const std::vector<Neighbour> nb = hcpNeighbours(d);
  std::vector<Mat12> kp(nb.size()), cp(nb.size());
  for (size_t q = 0; q < nb.size(); ++q) pairMatrices(laws, nb[q].d.normalized(), kp[q], cp[q]);
  // Reciprocal vectors of a1, a2, a3 (a_i . b_j = 2 pi delta_ij).
  const double dy = d * std::sqrt(3.0) / 2.0, dz = d * std::sqrt(2.0 / 3.0);
  Eigen::Matrix3d a;
  a.col(0) = Eigen::Vector3d(d, 0, 0);
  a.col(1) = Eigen::Vector3d(0.5 * d, dy, 0);
  a.col(2) = Eigen::Vector3d(0, 0, 2.0 * dz);
  const Eigen::Matrix3d recip = 2.0 * M_PI * a.inverse().transpose();
  Lattice lat;
  constexpr int kGrid = 6;  // fractions 0, 1/6, ..., 5/6: Gamma, the zone boundary (1/2) between
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j)
      for (int l = 0; l <= kGrid / 2; ++l) {  // k and -k have the same spectrum
        const Eigen::Vector3d kv =
            recip * Eigen::Vector3d(double(i) / kGrid, double(j) / kGrid, double(l) / kGrid);
        CMat kk = CMat::Zero(12, 12), cc = CMat::Zero(12, 12);
        for (size_t q = 0; q < nb.size(); ++q) {
          const int fa = 6 * nb[q].from, tb = 6 * nb[q].to;
          const std::complex<double> ph = std::polar(1.0, kv.dot(nb[q].d));
          kk.block(fa, fa, 6, 6) += kp[q].block<6, 6>(0, 0).cast<std::complex<double>>();
          kk.block(fa, tb, 6, 6) += ph * kp[q].block<6, 6>(0, 6).cast<std::complex<double>>();
          cc.block(fa, fa, 6, 6) += cp[q].block<6, 6>(0, 0).cast<std::complex<double>>();
          cc.block(fa, tb, 6, 6) += ph * cp[q].block<6, 6>(0, 6).cast<std::complex<double>>();
        }
        lat.k.push_back(kk);
        lat.c.push_back(cc);
      }
  // Scaled rotations r theta: the rotational mass is I / r^2 = 0.4 m.
  lat.inv_mass.resize(12);
  const double rot_mass = laws.inertia / (laws.radius * laws.radius);
  for (int e = 0; e < 2; ++e)
    for (int q = 0; q < 3; ++q) {
      lat.inv_mass(6 * e + q) = 1.0 / laws.mass;
      lat.inv_mass(6 * e + 3 + q) = 1.0 / rot_mass;
    }
  return lat;
}

/// Largest modulus of the amplification factors of one step at dt, over
/// the wave vectors `which`. State (x, dt v) so that every block is O(1):
/// x' = x + dt v; dt v' = dt v - A x' - B dt v, A = dt^2 M^-1 K, B = dt M^-1 C.
double spectralRadius(const Lattice& lat, double dt, const std::vector<size_t>& which) {
  double worst = 0.0;
  CMat g(24, 24);
  Eigen::ComplexEigenSolver<CMat> es;
  const CMat id = CMat::Identity(12, 12);
  for (size_t q : which) {
    const CMat am = (dt * dt) * (lat.inv_mass.asDiagonal() * lat.k[q]);
    const CMat bm = dt * (lat.inv_mass.asDiagonal() * lat.c[q]);
    // Rows as written: x' = x + y, y' = -A x + (I - B - A) y with y = dt v.
    g.block(0, 0, 12, 12) = id;
    g.block(0, 12, 12, 12) = id;
    g.block(12, 0, 12, 12) = -am;
    g.block(12, 12, 12, 12) = id - bm - am;
    es.compute(g, false);
    for (int e = 0; e < 24; ++e) worst = std::max(worst, std::abs(es.eigenvalues()(e)));
  }
  return worst;
}

/// Rigid translation at k = 0 is a double eigenvalue 1 (a Jordan block),
/// perturbed by ~1e-8 in doubles: stable means every factor <= 1 + kTol.
constexpr double kTol = 1e-6;

/// Largest stable dt over the wave vectors `which`, by bisection in
/// [lo, hi] (lo stable) to a relative 1e-5 (the step is a safety factor
/// below it: more digits buy nothing).
double bisect(const Lattice& lat, const std::vector<size_t>& which, double lo, double hi) {
  while (spectralRadius(lat, hi, which) <= 1.0 + kTol) {
    lo = hi;
    hi *= 1.5;
  }
  while (hi - lo > 1e-5 * hi) {
    const double mid = 0.5 * (lo + hi);
    if (spectralRadius(lat, mid, which) <= 1.0 + kTol)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

DampedStabilityBound compute(const LatticeLaws& laws) {
  const Lattice lat = assemble(laws);
  DampedStabilityBound out;
  // Undamped spectrum (M^-1/2 K M^-1/2 is Hermitian) and, per wave vector,
  // the one-mode damped estimate (2 / omega)(sqrt(1 + zeta^2) - zeta) of its
  // modes, zeta from the mode's projection of C: the estimate ranks the
  // wave vectors, the amplification matrix decides.
  const Eigen::VectorXd s = lat.inv_mass.cwiseSqrt();
  std::vector<double> estimate(lat.k.size(), 0.0);
  for (size_t q = 0; q < lat.k.size(); ++q) {
    const CMat h = s.asDiagonal() * lat.k[q] * s.asDiagonal();
    const CMat hc = s.asDiagonal() * lat.c[q] * s.asDiagonal();
    Eigen::SelfAdjointEigenSolver<CMat> es(h);
    double best = HUGE_VAL;
    for (int m = 0; m < 12; ++m) {
      const double w = std::sqrt(std::max(es.eigenvalues()(m), 0.0));
      if (w <= 0.0) continue;
      const Eigen::VectorXcd psi = es.eigenvectors().col(m);
      const double z = (psi.adjoint() * hc * psi)(0).real() / (2.0 * w);
      best = std::min(best, (2.0 / w) * (std::sqrt(1.0 + z * z) - z));
      if (w > out.omega_max) {
        out.omega_max = w;
        out.zeta_top = z;
      }
    }
    estimate[q] = best;
  }
  out.dt_undamped = 2.0 / out.omega_max;
  const double z = out.zeta_top;
  out.dt_one_mode = out.dt_undamped * (std::sqrt(1.0 + z * z) - z);
  // Bisect over the wave vectors whose estimate is within 3 % of the
  // lowest, then check the result on all of them; where another one is
  // unstable at it, bisect over all.
  const double low = *std::min_element(estimate.begin(), estimate.end());
  std::vector<size_t> all, few;
  for (size_t q = 0; q < lat.k.size(); ++q) {
    all.push_back(q);
    if (estimate[q] <= 1.03 * low) few.push_back(q);
  }
  double lo = 0.7 * low;
  if (spectralRadius(lat, lo, few) > 1.0 + kTol) lo = 0.0;
  if (std::getenv("ICEDEM_DEBUG_STABILITY"))
    std::fprintf(stderr, "stability: %zu of %zu wave vectors bisected\n", few.size(), all.size());
  double dt = bisect(lat, few, lo, 1.2 * low);
  if (spectralRadius(lat, dt, all) > 1.0 + kTol) dt = bisect(lat, all, 0.0, dt);
  out.dt_critical = dt;
  return out;
}

}  // namespace

DampedStabilityBound dampedStabilityBound(const LatticeLaws& laws) {
  // deriveModel runs for every Simulation and `info`: cache per input.
  using Key = std::array<double, 18>;
  static std::vector<std::pair<Key, DampedStabilityBound>> cache;
  const BondLaw& b = laws.bond;
  const ContactLaw& c = laws.contact;
  const Key key = {laws.mass,
                   laws.inertia,
                   laws.radius,
                   c.kn,
                   c.cn,
                   c.ks,
                   c.cs,
                   b.rb,
                   b.area,
                   b.inert,
                   b.polar,
                   b.knb,
                   b.ksb,
                   b.cn,
                   b.cs,
                   b.length,
                   laws.bonds ? 1.0 : 0.0,
                   c.mu};
  for (const auto& e : cache)
    if (e.first == key) return e.second;
  const DampedStabilityBound r = compute(laws);
  if (cache.size() > 64) cache.erase(cache.begin());
  cache.emplace_back(key, r);
  return r;
}

}  // namespace icedem
