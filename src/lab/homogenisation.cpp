/// \file homogenisation.cpp
/// The periodic-cell homogenisation of homogenisation.hpp (docs/calibration.md
/// §1). A cell is a block of HCP sites, periodic along some axes and free
/// along the others; each bond is counted once. The degrees of freedom are
/// the macroscopic displacement gradients (first) and 6 per site (the
/// periodic fluctuation u and the rotation theta).
#include "icedem/lab/homogenisation.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <vector>

namespace icedem {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using Vec = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct CellBond {
  int i, j;
  Vec d;        ///< from i to j, periodic image included [m]
  MatrixXd bm;  ///< relative contact-point displacement per unit macroscopic dof (3 x nm)
  MatrixXd rm;  ///< relative rotation per unit macroscopic dof (3 x nm)
};

/// A macroscopic mode: the displacement and rotation fields it imposes at a
/// point (the periodic fluctuations come on top).
struct MacroMode {
  Mat3 grad;            ///< u = grad p (a homogeneous displacement gradient)
  int axis = -1;        ///< bending: >= 0, the bar's axis a
  int deflect = -1;     ///< bending: the deflection direction t (u_t = kappa p_a^2 / 2)
  double centre = 0.0;  ///< bending: the cross-section's centroid along t [m]
};

struct Cell {
  std::vector<Vec> sites;
  std::vector<CellBond> bonds;
  std::vector<MacroMode> macro;
};

Vec macroDisplacement(const MacroMode& m, const Vec& p) {
  if (m.axis < 0) return m.grad * p;
  Vec u = Vec::Zero();
  const double s = p[m.axis];
  u[m.deflect] = 0.5 * s * s;
  u[m.axis] = -s * (p[m.deflect] - m.centre);
  return u;
}

Vec macroRotation(const MacroMode& m, const Vec& p) {
  if (m.axis < 0) return Vec::Zero();  // a symmetric gradient turns nothing
  Vec ea = Vec::Zero(), et = Vec::Zero();
  ea[m.axis] = 1.0;
  et[m.deflect] = 1.0;
  return p[m.axis] * ea.cross(et);
}

/// Site (ix, iy, iz) of the sheet's lattice (HcpLattice::position without
/// the boundary rows and the floating height).
Vec sitePosition(double d, int ix, int iy, int iz) {
  const double dy = d * std::sqrt(3.0) / 2.0, dz = d * std::sqrt(2.0 / 3.0);
  const bool odd_row = (iy & 1) != 0, b_layer = (iz & 1) != 0;
  return Vec(ix * d + (odd_row ? 0.5 * d : 0.0) + (b_layer ? 0.5 * d : 0.0),
             iy * dy + (b_layer ? d * std::sqrt(3.0) / 6.0 : 0.0), iz * dz);
}

/// Sites n[0] x n[1] x n[2]; along a periodic axis n must be the lattice's
/// period there (1 column, 2 rows, 2 layers).
Cell makeCell(double d, const std::array<int, 3>& n, const std::array<bool, 3>& periodic) {
  Cell c;
  const double spacing[3] = {d, d * std::sqrt(3.0) / 2.0, d * std::sqrt(2.0 / 3.0)};
  for (int ix = 0; ix < n[0]; ++ix)
    for (int iy = 0; iy < n[1]; ++iy)
      for (int iz = 0; iz < n[2]; ++iz) c.sites.push_back(sitePosition(d, ix, iy, iz));
  const int ns = static_cast<int>(c.sites.size());
  const double tol = 1e-6 * d;
  for (int i = 0; i < ns; ++i)
    for (int j = i; j < ns; ++j)
      for (int sx = -1; sx <= 1; ++sx)
        for (int sy = -1; sy <= 1; ++sy)
          for (int sz = -1; sz <= 1; ++sz) {
            const int s[3] = {sx, sy, sz};
            bool ok = true;
            for (int a = 0; a < 3; ++a) ok = ok && (periodic[a] || s[a] == 0);
            if (!ok) continue;
            // A bond to the own image: count s and -s once (s positive first).
            if (i == j) {
              const int first = sx != 0 ? sx : (sy != 0 ? sy : sz);
              if (first <= 0) continue;
            }
            Vec dv = c.sites[j] - c.sites[i];
            for (int a = 0; a < 3; ++a) dv[a] += s[a] * n[a] * spacing[a];
            if (std::fabs(dv.norm() - d) <= tol)
              c.bonds.push_back({i, j, dv, MatrixXd(), MatrixXd()});
          }
  return c;
}

Mat3 crossMatrix(const Vec& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// The laws, linearised: pair normal/shear stiffness (bond, and the
/// contact's again where mult = 2) and the bond's rotational springs.
struct Laws {
  double r, kn, ks, twist, bend;
};

Laws lawsOf(const ModelParameters& m) {
  return Laws{m.radius, m.bond.knb * m.bond.area, m.bond.ksb * m.bond.area,
              m.bond.ksb * m.bond.polar, m.bond.knb * m.bond.inert};
}

/// Strain (B) and rotation (R) operators of a bond: B q is the relative
/// displacement of b's contact point from a's, R q the relative rotation.
void bondOperators(const Cell& c, const CellBond& b, double r, MatrixXd& B, MatrixXd& R) {
  const int nm = static_cast<int>(c.macro.size());
  const int n = nm + 6 * static_cast<int>(c.sites.size());
  B.setZero(3, n);
  R.setZero(3, n);
  const Vec nv = b.d.normalized();
  B.leftCols(nm) = b.bm;
  R.leftCols(nm) = b.rm;
  const int ui = nm + 6 * b.i, uj = nm + 6 * b.j;
  B.block<3, 3>(0, uj) += Mat3::Identity();
  B.block<3, 3>(0, ui) -= Mat3::Identity();
  // v_rel = vb - va + r n x wa + r n x wb (kernels/forces.hpp pairKinematics).
  const Mat3 cn = r * crossMatrix(nv);
  B.block<3, 3>(0, ui + 3) += cn;
  B.block<3, 3>(0, uj + 3) += cn;
  R.block<3, 3>(0, uj + 3) += Mat3::Identity();
  R.block<3, 3>(0, ui + 3) -= Mat3::Identity();
}

MatrixXd stiffness(const Cell& c, const Laws& L, const std::vector<double>& mult) {
  const int nm = static_cast<int>(c.macro.size());
  const int n = nm + 6 * static_cast<int>(c.sites.size());
  MatrixXd K = MatrixXd::Zero(n, n);
  MatrixXd B, R;
  // A bond touches the macroscopic dofs and its two sites' 12: its block is
  // formed on those columns alone and added in place.
  std::vector<int> cols;
  for (size_t k = 0; k < c.bonds.size(); ++k) {
    const CellBond& b = c.bonds[k];
    bondOperators(c, b, L.r, B, R);
    cols.clear();
    for (int q = 0; q < nm; ++q) cols.push_back(q);
    const int sites[2] = {b.i, b.j};
    for (int e = 0; e < (b.i == b.j ? 1 : 2); ++e)
      for (int q = 0; q < 6; ++q) cols.push_back(nm + 6 * sites[e] + q);
    const int m = static_cast<int>(cols.size());
    MatrixXd bc(3, m), rc(3, m);
    for (int q = 0; q < m; ++q) {
      bc.col(q) = B.col(cols[static_cast<size_t>(q)]);
      rc.col(q) = R.col(cols[static_cast<size_t>(q)]);
    }
    const Vec nv = b.d.normalized();
    const Mat3 P = nv * nv.transpose(), T = Mat3::Identity() - P;
    const Mat3 kt = mult[k] * (L.kn * P + L.ks * T);
    const Mat3 kr = L.twist * P + L.bend * T;
    const MatrixXd kb = bc.transpose() * kt * bc + rc.transpose() * kr * rc;
    for (int p = 0; p < m; ++p)
      for (int q = 0; q < m; ++q)
        K(cols[static_cast<size_t>(p)], cols[static_cast<size_t>(q)]) += kb(p, q);
  }
  return K;
}

/// Pseudo-inverse of a small symmetric positive semi-definite matrix (the
/// rigid modes of the fluctuation field, the bar's free rotation).
MatrixXd pseudoInverse(const MatrixXd& a) {
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(a);
  const VectorXd& w = es.eigenvalues();
  const double cut = 1e-10 * w.cwiseAbs().maxCoeff();
  VectorXd inv(w.size());
  for (int k = 0; k < w.size(); ++k) inv[k] = w[k] > cut ? 1.0 / w[k] : 0.0;
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}

/// K^-1 b for the fluctuations' stiffness, whose null space (rigid
/// translations, and a bar's rotation) carries no energy: a shift of 1e-9
/// of its largest diagonal makes it definite, changes the condensed
/// stiffness by about that relative amount, and lets a Cholesky
/// factorisation (LDLT) do in a fraction of the time what an
/// eigendecomposition would.
MatrixXd solveFluctuations(const MatrixXd& k, const MatrixXd& b) {
  MatrixXd shifted = k;
  shifted.diagonal().array() += 1e-9 * k.diagonal().maxCoeff();
  return shifted.ldlt().solve(b);
}

/// Condensed stiffness over the macroscopic dofs, and the map from them to
/// the fluctuations (q_micro = X g).
struct Condensed {
  MatrixXd C, X;
};

Condensed condense(const Cell& c, const Laws& L, const std::vector<double>& mult) {
  const MatrixXd K = stiffness(c, L, mult);
  const int nm = static_cast<int>(c.macro.size()), nu = static_cast<int>(K.rows()) - nm;
  const MatrixXd kmm = K.topLeftCorner(nm, nm), kmu = K.topRightCorner(nm, nu);
  Condensed r;
  r.X = -solveFluctuations(K.bottomRightCorner(nu, nu), kmu.transpose());
  r.C = kmm + kmu * r.X;
  return r;
}

/// Contacts closed on the bonds that shorten under the macroscopic state g.
std::vector<double> activeSet(const Cell& c, const Laws& L, const Condensed& k, const VectorXd& g) {
  VectorXd q(static_cast<int>(c.macro.size()) + k.X.rows());
  q << g, k.X * g;
  std::vector<double> mult(c.bonds.size(), 1.0);
  MatrixXd B, R;
  double scale = 0.0;
  std::vector<double> dn(c.bonds.size());
  for (size_t b = 0; b < c.bonds.size(); ++b) {
    bondOperators(c, c.bonds[b], L.r, B, R);
    dn[b] = c.bonds[b].d.normalized().dot(B * q);
    scale = std::max(scale, std::fabs(dn[b]));
  }
  for (size_t b = 0; b < c.bonds.size(); ++b) mult[b] = dn[b] < -1e-9 * scale ? 2.0 : 1.0;
  return mult;
}

Mat3 unit(int a, int b) {
  Mat3 m = Mat3::Zero();
  m(a, b) = 1.0;
  return m;
}

MacroMode gradient(const Mat3& g) {
  MacroMode m;
  m.grad = g;
  return m;
}

/// Voigt basis: eps_xx, eps_yy, eps_zz, gamma_yz, gamma_xz, gamma_xy.
std::vector<MacroMode> voigtBasis() {
  std::vector<MacroMode> v;
  for (int a = 0; a < 3; ++a) v.push_back(gradient(unit(a, a)));
  const int pairs[3][2] = {{1, 2}, {0, 2}, {0, 1}};
  for (const auto& p : pairs) v.push_back(gradient(0.5 * (unit(p[0], p[1]) + unit(p[1], p[0]))));
  return v;
}

/// Sets the macroscopic operators of every bond from the cell's modes.
void setMacro(Cell& c, double r) {
  const int nm = static_cast<int>(c.macro.size());
  for (CellBond& b : c.bonds) {
    b.bm.setZero(3, nm);
    b.rm.setZero(3, nm);
    const Vec pi = c.sites[static_cast<size_t>(b.i)], pj = pi + b.d, n = b.d.normalized();
    for (int k = 0; k < nm; ++k) {
      const MacroMode& m = c.macro[static_cast<size_t>(k)];
      const Vec ti = macroRotation(m, pi), tj = macroRotation(m, pj);
      b.bm.col(k) =
          macroDisplacement(m, pj) - macroDisplacement(m, pi) + r * n.cross(ti) + r * n.cross(tj);
      b.rm.col(k) = tj - ti;
    }
  }
}

/// The macroscopic state of dof k at unit value with the others free.
VectorXd freeState(const MatrixXd& c, int k) {
  const int n = static_cast<int>(c.rows());
  std::vector<int> rest;
  for (int i = 0; i < n; ++i)
    if (i != k) rest.push_back(i);
  MatrixXd crr(rest.size(), rest.size());
  VectorXd ckr(rest.size());
  for (size_t a = 0; a < rest.size(); ++a) {
    ckr[static_cast<int>(a)] = c(k, rest[a]);
    for (size_t b = 0; b < rest.size(); ++b)
      crr(static_cast<int>(a), static_cast<int>(b)) = c(rest[a], rest[b]);
  }
  const VectorXd gr = -pseudoInverse(crr) * ckr;
  VectorXd g = VectorXd::Zero(n);
  g[k] = 1.0;
  for (size_t a = 0; a < rest.size(); ++a) g[rest[a]] = gr[static_cast<int>(a)];
  return g;
}

/// Stiffness of macroscopic dof k with every other macroscopic dof free:
/// the force on k in the free state (the Schur complement
/// c_kk - c_kr c_rr^+ c_rk).
double freeStiffness(const MatrixXd& c, int k) { return c.row(k).dot(freeState(c, k)); }

}  // namespace

double elementVolume(const ModelParameters& m) {
  const double d = 2.0 * m.radius;
  return d * d * d / std::sqrt(2.0);
}

BulkModuli bulkModuli(const ModelParameters& m) {
  Cell c = makeCell(2.0 * m.radius, {1, 2, 2}, {true, true, true});
  c.macro = voigtBasis();
  setMacro(c, m.radius);
  const Laws L = lawsOf(m);
  const double vol = static_cast<double>(c.sites.size()) * elementVolume(m);
  BulkModuli out{};
  const std::vector<double> ones(c.bonds.size(), 1.0);
  const Condensed k = condense(c, L, ones);
  const MatrixXd S = (k.C / vol).inverse();
  for (int a = 0; a < 3; ++a) {
    out.youngs[a] = 1.0 / S(a, a);
    for (int b = 0; b < 3; ++b) out.poisson[a][b] = a == b ? 0.0 : -S(a, b) / S(a, a);
    out.shear[a] = 1.0 / S(3 + a, 3 + a);
    // Uniaxial compression: iterate the set of closed contacts.
    std::vector<double> mult = ones;
    double e = out.youngs[a];
    for (int it = 0; it < 20; ++it) {
      const Condensed kc = condense(c, L, mult);
      const MatrixXd Sc = (kc.C / vol).inverse();
      VectorXd sigma = VectorXd::Zero(6);
      sigma[a] = -1.0;
      const std::vector<double> next = activeSet(c, L, kc, Sc * sigma);
      e = 1.0 / Sc(a, a);
      if (next == mult) break;
      mult = next;
    }
    out.compression[a] = e;
  }
  out.density = m.mass / elementVolume(m);
  return out;
}

BarStiffness barStiffness(const ModelParameters& m, int axis, int n1, int n2, bool compression) {
  std::array<int, 3> n{};
  std::array<bool, 3> periodic{false, false, false};
  const int period[3] = {1, 2, 2};
  const int other[3][2] = {{1, 2}, {0, 2}, {0, 1}};
  n[static_cast<size_t>(axis)] = period[axis];
  periodic[static_cast<size_t>(axis)] = true;
  n[static_cast<size_t>(other[axis][0])] = n1;
  n[static_cast<size_t>(other[axis][1])] = n2;
  Cell c = makeCell(2.0 * m.radius, n, periodic);
  // The gradient along the axis: the stretch and the two lateral components
  // (shear or rotation of the bar); then the two curvatures, about the
  // cross-section's centroid.
  Vec centroid = Vec::Zero();
  for (const Vec& p : c.sites) centroid += p;
  centroid /= static_cast<double>(c.sites.size());
  for (int b = 0; b < 3; ++b) c.macro.push_back(gradient(unit(b, axis)));
  for (int k = 0; k < 2; ++k) {
    MacroMode mm;
    mm.grad = Mat3::Zero();
    mm.axis = axis;
    mm.deflect = other[axis][k];
    mm.centre = centroid[mm.deflect];
    c.macro.push_back(mm);
  }
  setMacro(c, m.radius);
  const Laws L = lawsOf(m);
  const double spacing[3] = {2.0 * m.radius, std::sqrt(3.0) * m.radius,
                             2.0 * m.radius * std::sqrt(2.0 / 3.0)};
  const double length = period[axis] * spacing[axis];  // the cell's period along the axis
  const double vol = static_cast<double>(c.sites.size()) * elementVolume(m);
  std::vector<double> mult(c.bonds.size(), 1.0);
  BarStiffness out{};
  out.area = vol / length;
  for (int it = 0; it < 20; ++it) {
    const Condensed k = condense(c, L, mult);
    out.youngs = freeStiffness(k.C, axis) / vol;
    if (!compression) break;
    const std::vector<double> next = activeSet(c, L, k, -freeState(k.C, axis));
    if (next == mult) break;
    mult = next;
  }
  // Bending closes the contacts on the compressed side: the bar is stiffer
  // than with its tension modulus throughout (a bimodular beam), and the
  // two senses of a curvature differ where the cross-section is not
  // symmetric (ABAB layers).
  for (int b = 0; b < 2; ++b)
    for (int sense = 0; sense < 2; ++sense) {
      std::vector<double> mb(c.bonds.size(), 1.0);
      double ei = 0.0;
      for (int it = 0; it < 20; ++it) {
        const Condensed k = condense(c, L, mb);
        ei = freeStiffness(k.C, 3 + b) / length;
        const VectorXd g = (sense == 0 ? 1.0 : -1.0) * freeState(k.C, 3 + b);
        const std::vector<double> next = activeSet(c, L, k, g);
        if (next == mb) break;
        mb = next;
      }
      (sense == 0 ? out.bending : out.hogging)[b] = ei;
    }
  return out;
}

}  // namespace icedem
