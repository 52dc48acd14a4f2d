#pragma once
/// \file slab_communicator.hpp
/// Everything one rank's particles exchange with the other ranks (HOOMD's
/// Communicator): migration and the ghost exchange at a rebuild, the
/// per-step ghost update in two halves, and the step's typed messages (the
/// pile's load, the rebuild check, the counts). The Simulation calls these;
/// physics code never sees MPI. The records are packed and unpacked by the
/// backend (ParticleSystem), wherever its state lives; this decides who
/// sends what to whom.
#include <cstdint>
#include <memory>
#include <vector>

#include "icedem/comm/communicator.hpp"
#include "icedem/comm/halo_exchange.hpp"
#include "icedem/comm/slab_decomposition.hpp"
#include "icedem/particle_system.hpp"
#include "icedem/rebuild_check.hpp"

namespace icedem {

class SlabCommunicator {
 public:
  SlabCommunicator(const Communicator& comm, const SlabDecomposition& decomp,
                   ParticleSystem& particles);
  SlabCommunicator(const SlabCommunicator&) = delete;
  SlabCommunicator& operator=(const SlabCommunicator&) = delete;

  /// Sends every owned particle outside this rank's slab to the slab's
  /// owner and takes in those sent here; returns the arrivals. Ghosts are
  /// dropped (exchangeGhosts makes the new ones).
  int64_t migrate();
  /// The rebuild's ghost exchange: every owned particle within `width` of a
  /// cut goes to that neighbour (counts are new and travel with the
  /// records). The lists are kept for the per-step updates until the next.
  void exchangeGhosts(double width);
  /// The per-step ghost refresh between rebuilds (counts fixed since the
  /// last exchangeGhosts, so no size round): begin packs and posts it,
  /// finish waits and unpacks. Between them the Interior forces run.
  void beginGhostUpdate();
  void finishGhostUpdate();

  /// The pile message of a step: every rank's loads on the pile, to every
  /// rank, in gid order (each rank then sums them in that order and
  /// advances its copy of the pile: the same bits everywhere, no broadcast).
  std::vector<PileContribution> allgatherPile(const std::vector<PileContribution>& mine) const;
  /// The maxima of a rebuild check over all ranks (one message).
  RebuildCheck agree(const RebuildCheck& mine) const;
  /// Counts summed over all ranks (exact; one message).
  StepCounts sum(const StepCounts& mine) const;

 private:
  Communicator m_comm;
  const SlabDecomposition& m_decomp;
  ParticleSystem& m_ps;
  std::vector<int32_t> m_ghost_left, m_ghost_right;  ///< owned indices sent as ghosts
  int m_ghosts_from_left = 0;
  /// A rebuild's ghost records to and from the left and right neighbours,
  /// kept between rebuilds so they allocate only when the counts grow.
  std::vector<double> m_ghost_to_l, m_ghost_to_r, m_ghost_from_l, m_ghost_from_r;
  std::unique_ptr<HaloExchange> m_halo;  ///< the per-step refresh in flight
};

}  // namespace icedem
