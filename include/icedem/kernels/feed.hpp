#pragma once
/// \file feed.hpp
/// Per-particle bodies of the feed and the clearing of endless ice
/// (physics.md §10): which owned elements are cleared, and the edits a feed
/// event makes to elements that stay (new bonds to the fed row, bonds to
/// removed elements, the released boundary row). Run by either backend over
/// its own memory, so the GPU edits its state in place.
#include <cstdint>

#include "icedem/core/hd.hpp"
#include "icedem/particle_view.hpp"

namespace icedem {

/// Where elements are cleared: downstream of x_down, laterally outside
/// [y_lo, y_hi], or, not driven, upstream of x_up (the feed zone: debris
/// thrown there would be hit by the column about to be created);
/// fragment candidates: downstream of the pile axis and farther than frag_r
/// from it.
struct ClearRule {
  double x_down;          ///< [m] elements with x > x_down are removed
  double y_lo, y_hi;      ///< [m] elements with y outside are removed
  double x_up;            ///< [m] elements not driven with x < x_up are removed
  double axis_x, axis_y;  ///< [m] pile axis
  double frag_r;  ///< [m] fragment candidates: x > axis_x and distance from the axis > frag_r
};

/// out[i]: 1 removed by position, 2 fragment candidate, 0 otherwise.
struct ClearMark {
  ParticleView p;
  ClearRule r;
  int32_t* out;
  ICEDEM_HD void operator()(int i) const {
    const double x = p.x[i], y = p.y[i];
    int m = 0;
    const bool driven = (p.flags[i] & kFlagBoundary) != 0;
    if (x > r.x_down || y < r.y_lo || y > r.y_hi || (x < r.x_up && !driven)) {
      m = 1;
    } else if (x > r.axis_x) {
      const double dx = x - r.axis_x, dy = y - r.axis_y;
      if (dx * dx + dy * dy > r.frag_r * r.frag_r) m = 2;
    }
    out[i] = m;
  }
};

/// Index of g in the ascending list a[0, n), or -1.
ICEDEM_HD ICEDEM_INLINE int findSorted(const int64_t* a, int n, int64_t g) {
  int lo = 0, hi = n;
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (a[mid] < g)
      lo = mid + 1;
    else
      hi = mid;
  }
  return (lo < n && a[lo] == g) ? lo : -1;
}

/// The edits of one feed event to the owned elements that stay, identical
/// on every rank (the lists are the same everywhere):
/// - bonds to removed elements become kBondRemoved (not a failure);
/// - element add_gid[k] gains an intact bond to add_partner[k] in its first
///   empty slot (add_gid ascending, a gid's partners ascending: the slot
///   order is the same on every rank count);
/// - elements with gid in [release_lo, release_hi) whose row index
///   ((gid - release_lo) / layers) lies in [row_lo, row_hi) lose
///   kFlagBoundary: the oldest driven row joins the sheet, its lateral
///   boundary elements stay driven.
struct FeedEdit {
  ParticleView p;
  const int64_t* removed;  ///< removed gids, ascending
  int n_removed;
  const int64_t* add_gid;  ///< elements gaining a bond, ascending (with repeats)
  const int64_t* add_partner;
  int n_add;
  int64_t release_lo, release_hi;
  int layers, row_lo, row_hi;
  ICEDEM_HD void operator()(int i) const {
    const int64_t g = p.gid[i];
    if (n_removed > 0)
      for (int s = 0; s < kMaxBonds; ++s) {
        const int q = bondSlot(p, i, s);
        if (p.bond_status[q] == kBondIntact &&
            findSorted(removed, n_removed, p.bond_partner[q]) >= 0)
          p.bond_status[q] = kBondRemoved;
      }
    int k = findSorted(add_gid, n_add, g);
    while (k > 0 && add_gid[k - 1] == g) --k;  // the first of its entries
    for (int s = 0; k >= 0 && k < n_add && add_gid[k] == g && s < kMaxBonds; ++s) {
      const int q = bondSlot(p, i, s);
      if (p.bond_status[q] != kBondEmpty) continue;
      p.bond_partner[q] = add_partner[k++];
      p.bond_status[q] = kBondIntact;
    }
    if (g >= release_lo && g < release_hi) {
      const int row = static_cast<int>((g - release_lo) / layers);
      if (row >= row_lo && row < row_hi) p.flags[i] &= ~kFlagBoundary;
    }
  }
};

}  // namespace icedem
