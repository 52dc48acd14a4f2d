#pragma once
/// \file neighbors.hpp
/// Broad phase on a uniform cell grid (cell edge >= cutoff = 2r + skin):
/// per-particle bodies for binning and for the neighbour search, shared by
/// the CPU backend and the CUDA backend (which sorts by cell with CUB).
#include <cstdint>

#include "icedem/core/hd.hpp"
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
    const int cx = g.axisCell(xi, g.ox, g.nx), cy = g.axisCell(yi, g.oy, g.ny),
              cz = g.axisCell(zi, g.oz, g.nz);
    int count = 0, over = 0;
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = cz + dz;
      if (z < 0 || z >= g.nz) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = cy + dy;
        if (y < 0 || y >= g.ny) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx;
          if (x < 0 || x >= g.nx) continue;
          const int c = (z * g.ny + y) * g.nx + x;
          for (int m = g.cell_start[c]; m < g.cell_start[c + 1]; ++m) {
            const int j = g.cell_particles[m];
            if (j == i) continue;
            const double ddx = p.x[j] - xi, ddy = p.y[j] - yi, ddz = p.z[j] - zi;
            if (ddx * ddx + ddy * ddy + ddz * ddz >= cutoff2) continue;
            if (count == kMaxNeighbors) {
              ++over;
              continue;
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
          }
        }
      }
    }
    p.nbr_count[i] = count;
    p.overflow[i] = over;
    p.xr[i] = xi;
    p.yr[i] = yi;
    p.zr[i] = zi;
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

/// Refreshes each intact bond's partner index after an exchange.
struct ResolveBondPartners {
  ParticleView p;
  const int32_t* local_of_gid;
  ICEDEM_HD void operator()(int i) const {
    for (int s = 0; s < kMaxBonds; ++s) {
      const int slot = bondSlot(p, i, s);
      const int64_t g = p.bond_partner[slot];
      p.bond_local[slot] = (g >= 0 && p.bond_status[slot] == kBondIntact) ? local_of_gid[g] : -1;
    }
  }
};

}  // namespace icedem
