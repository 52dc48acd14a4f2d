#pragma once
/// \file pile_update.hpp
/// The pile's step on the backend that holds the particles (one rank): its
/// load summed over the touching particles and its three degrees of freedom
/// advanced (pile_motion.hpp), by one thread, so that on the GPU nothing of
/// it crosses to the host. The sum runs in the order of `touching`, which
/// the caller keeps ascending in gid (the owned particles are in gid order):
/// the same order, hence the same bits, as the gathered sum of several ranks.
#include "icedem/core/hd.hpp"
#include "icedem/particle_view.hpp"
#include "icedem/physics/pile_motion.hpp"

namespace icedem {

struct AdvancePile {
  ParticleView p;
  const int32_t* touching;  ///< owned indices of the particles touching the pile, ascending
  const int* count;         ///< how many (device memory on the GPU: the host never reads it)
  PileState* pile;
  double dt_finish;  ///< the second half kick of this step (0 at t = 0: only the load is taken)
  double dt_begin;   ///< the first half kick and drift of the next
  ICEDEM_HD void operator()(int) const {
    PileLoad load;
    const int n = *count;
    for (int k = 0; k < n; ++k) {
      const int i = touching[k];
      load.fx += p.pile_fx[i];
      load.fy += p.pile_fy[i];
      load.mz += p.pile_mz[i];
    }
    pileFinishStep(*pile, load, dt_finish);
    pileBeginStep(*pile, dt_begin);
  }
};

}  // namespace icedem
