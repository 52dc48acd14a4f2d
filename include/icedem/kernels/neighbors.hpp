#pragma once
/// \file neighbors.hpp
/// Broad phase on a uniform cell grid (cell edge >= cutoff = 2r + skin):
/// per-particle bodies for binning and for the neighbour search, shared by
/// the CPU backend and the CUDA backend (which sorts by cell with CUB).
#include <cmath>
#include <cstdint>

#include "icedem/core/hd.hpp"
#include "icedem/kernels/bond_copies.hpp"
#include "icedem/particle_view.hpp"
#include "icedem/physics/bond_state.hpp"

namespace icedem {

/// A cell grid over one rank's particles (owned and ghosts).
struct CellGridView {
  double ox, oy, oz;                        ///< origin [m]
  double inv_cell;                          ///< 1 / cell edge [1/m]
  int nx, ny, nz;                           ///< cells per axis
  const int32_t* cell_start = nullptr;      ///< [nx*ny*nz + 1] offsets into cell_particles
  const int32_t* cell_particles = nullptr;  ///< particle indices sorted by cell

  ICEDEM_HD int axisCell(double v, double o, int n) const {
    int c = static_cast<int>((v - o) * inv_cell);
    if (c < 0) c = 0;
    if (c >= n) c = n - 1;
    return c;
  }
  ICEDEM_HD int cellOf(double x, double y, double z) const {
    return (axisCell(z, oz, nz) * ny + axisCell(y, oy, ny)) * nx + axisCell(x, ox, nx);
  }
  /// Calls f(j) for every particle j in the cells up to k cells each way
  /// from the one holding (x, y, z), z outermost, each cell in index order.
  /// Every particle within k cell edges is visited (positions beyond the
  /// grid are clamped into its edge cells, so those hold them too).
  template <class F>
  ICEDEM_HD void forEachNear(double x, double y, double z, int k, F&& f) const {
    const int cx = axisCell(x, ox, nx), cy = axisCell(y, oy, ny), cz = axisCell(z, oz, nz);
    for (int zc = cz - k; zc <= cz + k; ++zc) {
      if (zc < 0 || zc >= nz) continue;
      for (int yc = cy - k; yc <= cy + k; ++yc) {
        if (yc < 0 || yc >= ny) continue;
        for (int xc = cx - k; xc <= cx + k; ++xc) {
          if (xc < 0 || xc >= nx) continue;
          const int c = (zc * ny + yc) * nx + xc;
          for (int m = cell_start[c]; m < cell_start[c + 1]; ++m) f(cell_particles[m]);
        }
      }
    }
  }
};

/// The grid over a bounding box [lo, hi] of n_total particles: cell edge =
/// cutoff, at most 2^20 cells per axis, and z coarsened when scattered
/// fragments would make the grid far larger than the particle count. The
/// CPU and the GPU backend build the same grid, so their neighbour lists
/// agree. Cell arrays are filled by the caller.
inline CellGridView makeCellGrid(const double lo[3], const double hi[3], double cutoff,
                                 int n_total) {
  CellGridView g{};
  g.ox = lo[0];
  g.oy = lo[1];
  g.oz = lo[2];
  g.inv_cell = 1.0 / cutoff;
  int dims[3];
  for (int d = 0; d < 3; ++d) {
    const int c = static_cast<int>((hi[d] - lo[d]) / cutoff) + 1;
    dims[d] = c < 1 ? 1 : (c > (1 << 20) ? (1 << 20) : c);
  }
  g.nx = dims[0];
  g.ny = dims[1];
  g.nz = dims[2];
  const int64_t ncell = static_cast<int64_t>(g.nx) * g.ny * g.nz;
  const double limit = 64.0 * (n_total + 1024);
  if (static_cast<double>(ncell) > limit) {
    const int nz = static_cast<int>(g.nz * limit / static_cast<double>(ncell));
    g.nz = nz < 1 ? 1 : nz;
  }
  return g;
}

/// Cell index of every particle (owned and ghosts).
struct CellIndex {
  ParticleView p;
  CellGridView g;
  int32_t* cell;
  ICEDEM_HD void operator()(int i) const { cell[i] = g.cellOf(p.x[i], p.y[i], p.z[i]); }
};

/// Neighbours of owned particle i within the cutoff, sorted by global id so
/// that force sums have the same order on any number of ranks. Records the
/// build position for the skin criterion.
struct BuildNeighbors {
  ParticleView p;
  CellGridView g;
  double cutoff2;
  ICEDEM_HD void operator()(int i) const {
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i];
    int count = 0, over = 0;
    g.forEachNear(xi, yi, zi, 1, [&](int j) {
      if (j == i) return;
      const double ddx = p.x[j] - xi, ddy = p.y[j] - yi, ddz = p.z[j] - zi;
      if (ddx * ddx + ddy * ddy + ddz * ddz >= cutoff2) return;
      if (count == kMaxNeighbors) {
        ++over;
        return;
      }
      // Insertion by gid.
      const int64_t gj = p.gid[j];
      int pos = count;
      while (pos > 0) {
        const int prev = p.nbr[neighborSlot(p, i, pos - 1)];
        if (!(p.gid[prev] > gj)) break;
        p.nbr[neighborSlot(p, i, pos)] = prev;
        --pos;
      }
      p.nbr[neighborSlot(p, i, pos)] = j;
      ++count;
    });
    p.nbr_count[i] = count;
    p.overflow[i] = over;
    p.xr[i] = xi;
    p.yr[i] = yi;
    p.zr[i] = zi;
  }
};

/// What a neighbour-list build needs besides the particles (Simulation fills
/// it from the model and the slab decomposition).
struct NeighborBuild {
  double cutoff;         ///< list radius 2r + skin [m]
  double contact_range;  ///< 2r: only pairs closer than this interact [m]
  double half_skin;      ///< the standard rebuild allowance [m]
  /// Squared speed above which a particle gets the wider search of
  /// RebuildAllowance [m^2/s^2]; infinity turns it off.
  double fast_speed2;
  double cut_lo, cut_hi;  ///< slab cuts towards ranks that take ghosts; -inf / +inf where none
  double ghost_width;     ///< ghosts sent are those within this of a cut [m]
};

/// Cells searched each way for RebuildAllowance: the nearest particle
/// outside the list is found within kAllowanceCells cutoffs.
constexpr int kAllowanceCells = 4;

/// A larger rebuild allowance for fast particles far from everything outside
/// their list (debris thrown clear of the crushing zone), so one of them no
/// longer forces a rebuild every few steps. Results do not depend on when
/// lists are rebuilt (neighbours are in gid order, contact history is keyed
/// by gid, only pairs closer than 2r interact), so the allowance changes the
/// rebuild count alone, provided no pair outside the lists can come within
/// 2r before the next rebuild. That holds when a_i + a_j <= d_ij - 2r for
/// every unlisted pair (d_ij at the build, >= cutoff). With g_i the distance
/// from i to its nearest unlisted particle, a_i = max(h, (g_i - 2r) / 2)
/// gives it: two such particles sum to at most d_ij - 2r, and with a
/// standard partner (a_j = h = skin / 2, d_ij >= 2r + skin) the sum is
/// (g_i - 2r) / 2 + h <= (d_ij - 2r) / 2 + (d_ij - 2r) / 2. Particles of
/// the next rank that are not ghosts here are not in g_i: i keeps at least
/// as far from a cut as a particle at the standard allowance can get
/// (ghost width - h), so such pairs stay as far apart as the standard rule
/// keeps them, and i cannot leave its slab before the next rebuild.
/// Writes slack2 = a_i^2 - h^2 (0 for most particles): the rebuild test
/// compares |x - x_build|^2 - slack2 with h^2.
struct RebuildAllowance {
  ParticleView p;
  CellGridView g;
  NeighborBuild b;
  ICEDEM_HD void operator()(int i) const {
    p.slack2[i] = 0.0;
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    // Only where it pays (fast), and never where the list itself lost pairs.
    if (!(v2 > b.fast_speed2) || p.overflow[i] > 0) return;
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i];
    const double cut2 = b.cutoff * b.cutoff;
    // Every particle within kAllowanceCells cell edges (each >= cutoff) is
    // visited.
    const double reach = kAllowanceCells * b.cutoff;
    double near2 = reach * reach;
    g.forEachNear(xi, yi, zi, kAllowanceCells, [&](int j) {
      const double ddx = p.x[j] - xi, ddy = p.y[j] - yi, ddz = p.z[j] - zi;
      const double d2 = ddx * ddx + ddy * ddy + ddz * ddz;
      // Listed pairs (d2 < cutoff^2, BuildNeighbors' test) need no allowance.
      if (d2 >= cut2 && d2 < near2) near2 = d2;
    });
    double a = 0.5 * (sqrt(near2) - b.contact_range);
    const double from_lo = xi - b.cut_lo - b.ghost_width + b.half_skin;
    const double from_hi = b.cut_hi - xi - b.ghost_width + b.half_skin;
    if (from_lo < a) a = from_lo;
    if (from_hi < a) a = from_hi;
    if (a > b.half_skin) p.slack2[i] = a * a - b.half_skin * b.half_skin;
  }
};

/// local_of_gid[gid] = local index, for every particle on the rank.
struct MapGlobalIds {
  ParticleView p;
  int32_t* local_of_gid;
  ICEDEM_HD void operator()(int i) const { local_of_gid[p.gid[i]] = i; }
};

struct UnmapGlobalIds {
  const int64_t* gid;
  int32_t* local_of_gid;
  ICEDEM_HD void operator()(int i) const { local_of_gid[gid[i]] = -1; }
};

/// Refreshes each intact bond's partner index after an exchange, and its
/// pair code (kernels/bond_copies.hpp): which end has the lower gid and,
/// for an owned partner, the partner's slot of the bond (the GPU's shared
/// copies; the CPU, whose pair lists write both copies, skips the search).
struct ResolveBondPartners {
  ParticleView p;
  const int32_t* local_of_gid;
  bool find_partner_slots = true;
  ICEDEM_HD void operator()(int i) const {
    const int64_t gi = p.gid[i];
    for (int s = 0; s < kMaxBonds; ++s) {
      const int slot = bondSlot(p, i, s);
      const int64_t g = p.bond_partner[slot];
      const int j = (g >= 0 && p.bond_status[slot] == kBondIntact) ? local_of_gid[g] : -1;
      p.bond_local[slot] = j;
      int rs = kBondPairOwnCopy;
      if (find_partner_slots && j >= 0 && j < p.n_owned)
        for (int m = 0; m < kMaxBonds; ++m) {
          const int q = bondSlot(p, j, m);
          if (p.bond_partner[q] == gi && p.bond_status[q] == kBondIntact) rs = m;
        }
      p.bond_pair[slot] = bondPairCode(rs, gi < g);
    }
  }
};

/// Whether an owned particle's forces read a ghost: an intact bond partner
/// or a listed neighbour beyond the owned range. Those particles wait for
/// the per-step ghost refresh; the others' forces are computed while it
/// travels (Simulation::step). Marked after BuildNeighbors; bonds that
/// break later only remove reads, so the marks stay valid to the next build.
struct MarkHaloDependent {
  ParticleView p;
  int32_t* halo;      ///< [n_owned] 1: reads a ghost
  int32_t* interior;  ///< [n_owned] 1 - halo
  ICEDEM_HD void operator()(int i) const {
    int dep = 0;
    for (int k = 0; k < kMaxBonds; ++k) {
      const int slot = bondSlot(p, i, k);
      if (p.bond_status[slot] == kBondIntact && p.bond_local[slot] >= p.n_owned) dep = 1;
    }
    const int nn = p.nbr_count[i];
    for (int k = 0; k < nn; ++k)
      if (p.nbr[neighborSlot(p, i, k)] >= p.n_owned) dep = 1;
    halo[i] = dep;
    interior[i] = 1 - dep;
  }
};

/// A per-particle body run over a list of particle indices (one part of the
/// owned particles: ForcePart).
template <class Body>
struct OverList {
  const int32_t* list;
  Body body;
  ICEDEM_HD void operator()(int k) const { body(list[k]); }
};

}  // namespace icedem
