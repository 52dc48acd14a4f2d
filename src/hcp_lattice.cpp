#include "icedem/hcp_lattice.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "icedem/physics/hydro.hpp"

namespace icedem {

HcpLattice::HcpLattice(const Config& c, const ModelParameters& m) {
  m_d = c.ice.diameter;
  m_dy = m_d * std::sqrt(3.0) / 2.0;
  m_dz = m_d * std::sqrt(2.0 / 3.0);
  m_width = c.ice.width;
  m_nb = c.ice.boundary_rows;
  m_tolerance = 1e-6 * m_d;
  // Interior points on [0, L] x [0, W]; boundary rows added outside on x-,
  // y- and y+ (the paper's 608,790 suggests rows outside 20 m x 10 m).
  const int nx_interior = static_cast<int>(std::floor(c.ice.length / m_d + 1e-9)) + 1;
  m_ny_interior = static_cast<int>(std::floor(c.ice.width / m_dy + 1e-9)) + 1;
  m_nx = nx_interior + m_nb;
  m_ny = m_ny_interior + 2 * m_nb;
  // Layers: ModelParameters::layers (ice.layers, or the count whose lattice
  // thickness is nearest H: 5 for Bohai).
  m_nz = m.layers;

  // Hydrostatic equilibrium of a column: sum of submerged volumes equals the
  // column's weight over rho_w g (bisection on the bottom-layer height).
  const double r = m.radius;
  const double vol = 4.0 / 3.0 * M_PI * r * r * r;
  const double target = m_nz * vol * c.ice.density / c.water.density;
  double lo = c.water.level - r - (m_nz - 1) * m_dz - r, hi = c.water.level + r;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    double sub = 0.0;
    for (int k = 0; k < m_nz; ++k) sub += submergedVolume(r, mid + k * m_dz, c.water.level);
    if (sub > target)
      lo = mid;  // too deep: raise
    else
      hi = mid;
  }
  m_z_base = 0.5 * (lo + hi);
}

void HcpLattice::position(int ix, int iy, int iz, double& x, double& y, double& z) const {
  const bool odd_row = (iy & 1) != 0, b_layer = (iz & 1) != 0;
  x = (ix - m_nb) * m_d + (odd_row ? 0.5 * m_d : 0.0) + (b_layer ? 0.5 * m_d : 0.0);
  y = (iy - m_nb) * m_dy + (b_layer ? m_d * std::sqrt(3.0) / 6.0 : 0.0);
  z = m_z_base + iz * m_dz;
}

bool HcpLattice::isBoundary(int ix, int iy) const {
  return ix < m_nb || iy < m_nb || iy >= m_nb + m_ny_interior;
}

double HcpLattice::xMin() const { return -m_nb * m_d; }
double HcpLattice::xMax() const { return (m_nx - 1 - m_nb) * m_d + m_d; }

namespace {
struct Site {
  int64_t gid;
  double x, y, z;
  bool boundary;
};
}  // namespace

void HcpLattice::generate(double xlo, double xhi, ParticleStore& store) const {
  // Candidate columns: a site's x lies within [ix-nb, ix-nb+1] D; take one
  // extra column each side to find the bonded partners of edge particles.
  const double span = (m_nx + 4.0) * m_d;  // clamp infinite bounds before the cast
  const double xl = std::max(xlo, -span), xh = std::min(xhi, span);
  const int ix_lo = std::max(0, static_cast<int>(std::floor(xl / m_d)) + m_nb - 2);
  const int ix_hi = std::min(m_nx - 1, static_cast<int>(std::ceil(xh / m_d)) + m_nb + 2);
  std::vector<Site> sites;
  if (ix_hi >= ix_lo) sites.reserve(static_cast<size_t>(ix_hi - ix_lo + 1) * m_ny * m_nz);
  for (int ix = ix_lo; ix <= ix_hi; ++ix)
    for (int iy = 0; iy < m_ny; ++iy)
      for (int iz = 0; iz < m_nz; ++iz) {
        Site s;
        s.gid = gidOf(ix, iy, iz);
        position(ix, iy, iz, s.x, s.y, s.z);
        s.boundary = isBoundary(ix, iy);
        sites.push_back(s);
      }
  // Dense cell grid over the candidates (counting sort). Cell edge a little
  // above D: partners exactly D apart never land two cells apart by rounding.
  const double cell = 1.05 * m_d;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const Site& q : sites) {
    const double c[3] = {q.x, q.y, q.z};
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], c[d]);
      hi[d] = std::max(hi[d], c[d]);
    }
  }
  int dims[3] = {1, 1, 1};
  if (!sites.empty())
    for (int d = 0; d < 3; ++d) dims[d] = static_cast<int>((hi[d] - lo[d]) / cell) + 1;
  auto cellAxis = [&](double v, int d) { return static_cast<int>((v - lo[d]) / cell); };
  auto cellOf = [&](const Site& q) {
    return (static_cast<int64_t>(cellAxis(q.z, 2)) * dims[1] + cellAxis(q.y, 1)) * dims[0] +
           cellAxis(q.x, 0);
  };
  const int64_t ncell = static_cast<int64_t>(dims[0]) * dims[1] * dims[2];
  std::vector<int> start(static_cast<size_t>(ncell) + 1, 0), order(sites.size());
  for (const Site& q : sites) ++start[static_cast<size_t>(cellOf(q)) + 1];
  for (int64_t c = 0; c < ncell; ++c)
    start[static_cast<size_t>(c) + 1] += start[static_cast<size_t>(c)];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int k = 0; k < static_cast<int>(sites.size()); ++k)
      order[static_cast<size_t>(fill[static_cast<size_t>(cellOf(sites[k]))]++)] = k;
  }

  std::vector<int> owned;
  for (int k = 0; k < static_cast<int>(sites.size()); ++k)
    if (sites[k].x >= xlo && sites[k].x < xhi) owned.push_back(k);
  const int n = static_cast<int>(owned.size());
  store.resize(0, 0);
  store.resize(n, n);
  for (int o = 0; o < n; ++o) {
    const Site& s = sites[owned[o]];
    store.gid[o] = s.gid;
    store.flags[o] = s.boundary ? kFlagBoundary : 0;
    store.x[o] = store.x0[o] = s.x;
    store.y[o] = store.y0[o] = s.y;
    store.z[o] = store.z0[o] = s.z;
    // Every touching pair (distance D within the tolerance) is bonded.
    std::vector<int64_t> partners;
    const int cx = cellAxis(s.x, 0), cy = cellAxis(s.y, 1), cz = cellAxis(s.z, 2);
    for (int z = std::max(0, cz - 1); z <= std::min(dims[2] - 1, cz + 1); ++z)
      for (int y = std::max(0, cy - 1); y <= std::min(dims[1] - 1, cy + 1); ++y)
        for (int x = std::max(0, cx - 1); x <= std::min(dims[0] - 1, cx + 1); ++x) {
          const int64_t c = (static_cast<int64_t>(z) * dims[1] + y) * dims[0] + x;
          for (int m = start[static_cast<size_t>(c)]; m < start[static_cast<size_t>(c) + 1]; ++m) {
            const Site& t = sites[static_cast<size_t>(order[static_cast<size_t>(m)])];
            if (t.gid == s.gid) continue;
            const double d = std::sqrt((t.x - s.x) * (t.x - s.x) + (t.y - s.y) * (t.y - s.y) +
                                       (t.z - s.z) * (t.z - s.z));
            if (std::fabs(d - m_d) <= m_tolerance) partners.push_back(t.gid);
          }
        }
    std::sort(partners.begin(), partners.end());
    for (int b = 0; b < static_cast<int>(partners.size()) && b < kMaxBonds; ++b) {
      store.bond_partner[o * kMaxBonds + b] = partners[b];
      store.bond_status[o * kMaxBonds + b] = kBondIntact;
    }
  }
}

void HcpLattice::countAll(int64_t& bonds, int64_t& boundary) const {
  ParticleStore s;
  generate(-1e300, 1e300, s);
  int64_t slots = 0;
  boundary = 0;
  for (int i = 0; i < s.nOwned(); ++i) {
    for (int b = 0; b < kMaxBonds; ++b) slots += s.bond_status[i * kMaxBonds + b] == kBondIntact;
    boundary += (s.flags[i] & kFlagBoundary) != 0;
  }
  bonds = slots / 2;
}

}  // namespace icedem
