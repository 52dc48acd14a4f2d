#pragma once
/// \file ice_feed.hpp
/// Endless ice (physics.md §10, `ice.feed`): as the driven x- rows advance
/// by one lattice column spacing D, a new column of intact bonded elements
/// is created behind them (continuing the HCP lattice) and driven, the
/// oldest driven column is released into the sheet, and elements that have
/// left the interaction region are removed. Every rank computes the same
/// event from the same scalars (the drift, the counts), so a history is the
/// same on any number of ranks.
#include <cstdint>
#include <vector>

#include "icedem/comm/communicator.hpp"
#include "icedem/comm/slab_decomposition.hpp"
#include "icedem/config.hpp"
#include "icedem/hcp_lattice.hpp"
#include "icedem/model_parameters.hpp"
#include "icedem/particle_system.hpp"

namespace icedem {

/// What a feed run carries from step to step (and in its checkpoints).
struct FeedState {
  double shift = 0.0;       ///< [m] drift of the driven rows since t = 0, sum of dt V(t+dt/2)
  int64_t columns_fed = 0;  ///< columns created
  int64_t fed = 0;          ///< elements created
  int64_t removed = 0;      ///< elements removed
  int64_t particles = 0;    ///< elements in the domain
};

class IceFeed {
 public:
  IceFeed(const Config& c, const ModelParameters& m, const HcpLattice& lat, double axis_x,
          double axis_y);

  /// The driven rows drifted dx this step (the same dt V(t+dt/2) they move by).
  void advance(double dx) { m_state.shift += dx; }
  /// A column is due once the rows have moved one spacing per column fed.
  bool due() const { return m_state.shift >= m_d * static_cast<double>(m_state.columns_fed + 1); }
  /// Collective: creates the due column on the ranks owning its elements,
  /// removes the cleared elements, edits the partners' bonds and the
  /// released row. `speed`: V now, the new column's x velocity [m/s]. The
  /// caller migrates and rebuilds after it.
  void feed(ParticleSystem& ps, const SlabDecomposition& dec, const Communicator& comm,
            double speed);

  /// Gids in use so far: [0, gidCount()) (the gid map's size).
  int64_t gidCount() const;
  const FeedState& state() const { return m_state; }
  void restore(const FeedState& s) { m_state = s; }
  /// The clearing rule (downstream, lateral, fragment region; x_up as at
  /// the next feed event, feedZoneEdge()).
  ClearRule rule() const;
  /// [m] At the next feed event, no element that is not driven may lie
  /// upstream of this x: the new column's most downstream site plus D, so
  /// within D of a new element there are only the driven rows, which meet
  /// it at the lattice spacing. An element thrown into the feed zone from
  /// the crushing zone would overlap a new element by up to D and be thrown
  /// out at hundreds of m/s (docs/validation.md, "The compliant wind
  /// turbine on the CPU"); it has left the interaction region and is
  /// cleared instead.
  double feedZoneEdge() const;

  /// Gid of lattice site (ix, iy, iz); ix < 0: fed column -ix.
  int64_t gidOf(int ix, int iy, int iz) const;

 private:
  /// The removed gids, ascending, the same on every rank, and this rank's
  /// owned indices to keep.
  std::vector<int64_t> clearing(ParticleSystem& ps, const Communicator& comm,
                                std::vector<int32_t>& keep) const;

  const HcpLattice& m_lat;
  double m_d, m_tolerance;
  int m_ny, m_nz, m_nb;
  int m_fragment_size;
  ClearRule m_rule{};
  FeedState m_state;
};

/// The x extent a run needs [m]: without feed the sheet must hold all the
/// ice the run crushes, L >= V t_end + 2 Dp (physics.md §7); with feed the
/// domain is the sheet L plus the region down to the clearing line,
/// whatever t_end.
double domainLengthWithoutFeed(const Config& c);
double domainLengthWithFeed(const Config& c);

}  // namespace icedem
