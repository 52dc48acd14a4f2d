#pragma once
/// \file particle_system.hpp
/// One rank's particles and the per-step work on them: the CPU backend. The
/// CUDA backend (ParticleSystemGPU) derives from it and overrides only the
/// hot methods; both run the same kernel bodies (include/icedem/kernels).
/// Communication is not done here: the Simulation moves packed records
/// between ranks and hands them in.
#include <cstdint>
#include <vector>

#include "icedem/kernels/feed.hpp"
#include "icedem/kernels/neighbors.hpp"
#include "icedem/kernels/step_params.hpp"
#include "icedem/pair_lists.hpp"
#include "icedem/particle_store.hpp"
#include "icedem/physics/pile_motion.hpp"
#include "icedem/rebuild_check.hpp"

namespace icedem {

struct FusedForces;  // kernels/pair_forces.hpp: the CPU-only passes

/// Per-step sums a rank reports (integers are exact in any order).
struct StepCounts {
  int64_t failures = 0;          ///< bonds failed this step
  int64_t failures_shear = 0;    ///< of which shear-dominated (BondFailure)
  int64_t failures_instant = 0;  ///< of which failed with no softening step
  int64_t overflow = 0;          ///< contacts or neighbours beyond the slots
  int64_t missing = 0;           ///< intact bonds whose partner is absent (must be 0)
  int64_t touching = 0;          ///< particles touching the pile
};

/// One particle's load on the pile, keyed by gid for an order-free sum.
struct PileContribution {
  int64_t gid;
  double fx, fy, mz;
};

/// The lists of one feed event's FeedEdit, on the host (the same on every rank).
struct FeedEditLists {
  std::vector<int64_t> removed;               ///< ascending
  std::vector<int64_t> add_gid, add_partner;  ///< by add_gid, then partner
  int64_t release_lo = 0, release_hi = 0;     ///< gids of the released row
  int layers = 1, row_lo = 0, row_hi = 0;     ///< its interior rows
};

/// Which owned particles a force evaluation covers. The per-step ghost
/// refresh overlaps the Interior part (particles that read no ghost); the
/// Halo part follows once the ghosts have arrived. A particle's forces do
/// not depend on the part it is computed in (each is computed alone, from
/// the same inputs): All equals Interior followed by Halo, bit for bit.
enum class ForcePart { All, Interior, Halo };
/// Index of a part's list (Interior 0, Halo 1); not for ForcePart::All.
inline int forcePartIndex(ForcePart part) { return part == ForcePart::Interior ? 0 : 1; }

class ParticleSystem {
 public:
  explicit ParticleSystem(int64_t global_count);
  virtual ~ParticleSystem() = default;

  /// Host state: authoritative on the CPU; on the GPU a copy, valid after
  /// syncToHost (checkpoints, snapshots) until the next step.
  ParticleStore& host() { return m_host; }
  /// GPU: copies the device state into host() (the device stays
  /// authoritative). CPU: nothing to do.
  virtual void syncToHost() {}
  /// GPU: makes host() the device state (after host() was written: lattice,
  /// restart, tests). The first step uploads by itself. CPU: nothing to do.
  virtual void syncToDevice() {}

  /// Owned particles [0, nOwned()) and owned + ghosts, wherever the state is.
  virtual int nOwned() { return m_host.nOwned(); }
  virtual int nTotal() { return m_host.nTotal(); }

  virtual void kickDrift(const StepParams& s, double speed_mid);
  /// Forces of the owned particles of `part` (the parts are those of the
  /// last buildNeighbors). The CPU evaluates each pair once: a Halo call
  /// must follow the Interior call of the same step (pairs of an Interior
  /// and a Halo particle are evaluated in the Interior part).
  virtual void computeForces(const StepParams& s, ForcePart part);
  void computeForces(const StepParams& s) { computeForces(s, ForcePart::All); }
  /// The CPU's evaluation: the fused sweep (default, or ICEDEM_CPU_FUSED=1)
  /// or the two passes (0); `chunks` > 0 fixes the sweep's chunk count
  /// (kernels/pair_forces.hpp; tests), 0 takes one a thread. The same bits.
  void setFusedForces(bool fused, int chunks = 0) {
    m_fused = fused;
    m_fused_chunks = chunks;
  }
  /// The fused sweep's bonds 1, 2 or 4 at a time in packed doubles
  /// (ICEDEM_CPU_LANES; default the widest this processor runs: 4 with AVX2,
  /// else 2). The same bits whichever; 4 where fusedSweepAvx2Runs() only.
  void setBondLanes(int lanes);
  int bondLanes() const { return m_lanes; }
  /// The owned particles of a part, ascending, on the host (tests, counts).
  virtual std::vector<int32_t> forcePartList(ForcePart part);
  virtual void kick(const StepParams& s);
  /// Largest squared displacement of an owned particle since the last build.
  virtual double maxDisplacementSq();
  /// Largest squared speed of an owned particle; +infinity where a velocity
  /// is not finite (the run-time guard, physics.md §2).
  virtual double maxSpeedSq();
  /// The four maxima of a rebuild check over the owned particles (the
  /// DisplacementSq, AllowanceOverrun at half skin `half_skin`, SpeedSq and
  /// ForceSq bodies; overrun -infinity for none); on the GPU in one round trip.
  virtual RebuildCheck rebuildCheck(double half_skin);
  /// This step's counts (after computeForces).
  virtual StepCounts counts();
  /// Adds this step's counts to the backend's tally (on the GPU a launch:
  /// nothing comes to the host); `touching` is this step's, not a sum.
  virtual void tallyCounts();
  /// The tally since the last take, and a fresh one (on the GPU the one
  /// read back: at history samples, checkpoints and the end of a run);
  /// `touching` stays (the last step's).
  virtual StepCounts takeCounts();
  /// Loads on the pile of the touching particles, sorted by gid.
  virtual std::vector<PileContribution> pileContributions();

  // --- The pile, in the backend's memory (StepParams::pile points at it).
  /// Where the pile's state lives for the kernels (device memory on the GPU).
  virtual const PileState* pileState() { return &m_pile; }
  /// Replaces the backend's pile state (the host advanced it: several ranks).
  virtual void setPileState(const PileState& s) { m_pile = s; }
  /// The backend's pile state, on the host (on the GPU a copy back).
  virtual PileState readPileState() { return m_pile; }
  /// True when the owned particles are in ascending gid order (as of the
  /// last buildNeighbors): then their local order is the gid order of the
  /// pile load's sum, and advancePile may do it here.
  bool ownedInGidOrder() const { return m_owned_in_gid_order; }
  /// One rank: sums this step's pile load over the touching particles (in
  /// local order, which ownedInGidOrder() makes the gid order) and advances
  /// the backend's pile (AdvancePile, one thread; on the GPU it stays there).
  virtual void advancePile(double dt_finish, double dt_begin);

  /// After migration and ghost exchange: gid map, bond partners, cell grid,
  /// neighbour lists (cutoff 2r + skin) and rebuild allowances. Returns
  /// neighbour overflows.
  virtual int64_t buildNeighbors(const NeighborBuild& nb);

  /// Neighbour counts of the owned particles at the last buildNeighbors, on
  /// the host (the decomposition's cost; valid until particles move ranks).
  virtual const int32_t* neighborCounts() { return m_host.nbr_count.data(); }

  // --- Rebuild: migration and ghost exchange, wherever the state lives. The
  // Simulation decides who goes where (it alone talks MPI); these move the
  // state, so the GPU never copies its whole state to the host to rebuild.

  /// x of the owned particles, on the host: the slab decomposition's input.
  virtual const double* ownedX() { return m_host.x.data(); }
  /// Full migration records (kParticleRecordWords each) of owned particles idx.
  virtual void packParticles(const std::vector<int32_t>& idx, std::vector<double>& out);
  /// Keeps the owned particles `keep` (ascending local indices) in that
  /// order, appends the records `arrivals` as owned particles, drops the
  /// ghosts. Neighbour lists are invalid until buildNeighbors.
  virtual void replaceOwned(const std::vector<int32_t>& keep, const std::vector<double>& arrivals);
  /// Sets the ghost count behind the owned particles (their fields come from
  /// unpackGhosts).
  virtual void resizeGhosts(int n_ghosts);

  /// Ghost records through vectors, at a rebuild (the ghost counts are new
  /// and travel with them): the fields a pair evaluation reads.
  virtual void packGhosts(const std::vector<int32_t>& idx, std::vector<double>& out);
  virtual void unpackGhosts(int first, const std::vector<double>& in);

  // --- Endless ice (physics.md §10): a feed event, at a rebuild before
  // migration, wherever the state lives.

  /// ClearMark of every owned particle, on the host.
  virtual void clearMarks(const ClearRule& r, std::vector<int32_t>& marks);
  /// FeedEdit over the owned particles.
  virtual void applyFeedEdit(const FeedEditLists& e);
  /// Makes room for gids [0, n) in the gid map (fed elements take new ids).
  virtual void growGidSpace(int64_t n);

  // --- The per-step ghost refresh (counts fixed since the last rebuild), in
  // buffers the backend owns and MPI reads and writes directly: host memory,
  // or device memory for a CUDA-aware MPI (setGhostRefreshOnDevice). Side 0
  // is the left neighbour, 1 the right. The buffers stay valid, and must
  // stay untouched, until unpackGhostRefresh of the same side.

  /// True when the state lives in device memory.
  virtual bool hasDeviceState() const { return false; }
  /// True when that device memory is ordinary host memory (the CUDA
  /// emulation of the tests), so any MPI may read it.
  virtual bool deviceMemoryIsHostMemory() const { return false; }
  /// GPU: true hands device buffers to MPI (run.cuda_aware_mpi), false
  /// stages them through pinned host memory. CPU: host memory either way.
  virtual void setGhostRefreshOnDevice(bool) {}
  /// Packs the ghost records of idx for `side` and returns them, complete.
  virtual const double* packGhostRefresh(int side, const std::vector<int32_t>& idx);
  /// The buffer that receives n ghost records from `side`.
  virtual double* ghostRefreshBuffer(int side, int n);
  /// Unpacks the n records of ghostRefreshBuffer(side) into ghosts from
  /// `first`; the GPU queues it (the Halo forces come after it in order).
  virtual void unpackGhostRefresh(int side, int first, int n);

 protected:
  /// ICEDEM_CPU_LANES, validated (a ConfigError names the choices).
  static int bondLanesFromEnvironment();
  /// The fused sweep over evaluator positions [first, last), in chunks.
  void fusedForces(const FusedForces& body, int first, int last);

  ParticleStore m_host;
  int64_t m_global_count;
  std::vector<int32_t> m_local_of_gid;  ///< dense map gid -> local index (-1 absent)
  std::vector<int32_t> m_cell, m_cell_start, m_cell_particles;
  std::vector<double> m_scratch;
  std::vector<int32_t> m_halo_mark, m_interior_mark;      ///< MarkHaloDependent, per owned particle
  std::vector<int32_t> m_part_list[2];                    ///< Interior, Halo particles (ascending)
  std::vector<double> m_refresh_out[2], m_refresh_in[2];  ///< ghost refresh, per side
  PairLists m_pairs;    ///< the CPU's once-per-pair force evaluation (kernels/pair_forces.hpp)
  bool m_fused = true;  ///< setFusedForces
  int m_fused_chunks = 0;
  int m_lanes = 2;                    ///< setBondLanes
  StepCounts m_tally;                 ///< tallyCounts since takeCounts
  PileState m_pile{};                 ///< the pile (pileState())
  std::vector<int32_t> m_touching;    ///< advancePile's list
  bool m_owned_in_gid_order = false;  ///< at the last buildNeighbors
};

}  // namespace icedem
