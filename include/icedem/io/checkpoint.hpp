#pragma once
/// \file checkpoint.hpp
/// Checkpoints: the whole state of a run in one parallel HDF5 file,
/// `OUT/checkpoints/ckpt_<step, 12 digits>.h5` (schema in
/// docs/output-format.md). Every per-particle dataset has one row per global
/// id, so a checkpoint does not depend on the rank count that wrote it and a
/// run can continue on any number of ranks, bit for bit on the CPU.
///
/// A checkpoint is written to `ckpt_X.h5.tmp` by all ranks (MPI-IO,
/// collective), closed, and renamed by rank 0: a file with the final name is
/// always complete. The last `output.checkpoint_keep` are kept. Every
/// dataset and the header carry a checksum, verified on reading: a file
/// whose bytes changed on disk is refused, never continued.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "icedem/comm/communicator.hpp"
#include "icedem/config.hpp"
#include "icedem/particle_store.hpp"

namespace icedem {

class Simulation;

/// A checkpoint that cannot be used: one line saying why (exit code 2).
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Layout version of checkpoint files (root attribute `format_version`).
/// Raise it whenever a dataset is added, removed or changes meaning.
/// Version 2 added the checksums and the failure totals by cause; version 1
/// files are still read, unverified, their totals by cause taken as 0.
constexpr int64_t kCheckpointFormatVersion = 2;
constexpr int64_t kCheckpointOldestReadable = 1;

/// FNV-1a 64-bit hash of the configuration's TOML (toTomlString) with the
/// keys that may legitimately differ on a restart normalised: time.end_time,
/// every output.* key and run.backend.
uint64_t configHash(const Config& c);
/// Whether a checkpoint's stored hash is case c's: configHash, or the hash
/// of the binaries e012c23 to 2e2e88f, which took the run-time guard's keys
/// in (their checkpoints continue without --force).
bool configHashMatches(uint64_t stored, const Config& c);
/// 16 lower-case hex digits.
std::string hashHex(uint64_t h);

/// What a checkpoint holds besides the particles.
struct CheckpointInfo {
  std::string path;
  int64_t format_version = 0;
  std::string icedem_version;
  int64_t step = 0;
  double time = 0.0;       ///< [s] = step * dt
  double time_step = 0.0;  ///< [s] dt of the run that wrote it
  int64_t failures_total = 0, failures_since_sample = 0;
  int64_t failures_shear_total = 0, failures_instant_total = 0;  ///< by cause (physics.md §5)
  int64_t rank_count = 0;                                        ///< ranks that wrote it
  int64_t particles = 0;           ///< N: rows of every particle dataset
  std::string config;              ///< resolved configuration (TOML) of the run
  uint64_t config_hash = 0;        ///< configHash of that configuration
  std::vector<double> pile_state;  ///< Pile::pack()
  std::vector<double> cuts;        ///< slab cuts, rank_count + 1 values
  /// ice.feed (physics.md §10): FeedState as shift, columns_fed, fed,
  /// removed, particles; empty without feed. Rows are then the live
  /// particles in gid order (gids have gaps), dataset gid names each row's.
  std::vector<double> feed_state;
  bool checksummed = false;         ///< format 2: the checksums below are verified
  std::vector<uint64_t> checksums;  ///< of each particle dataset, in field order
};

/// A checkpoint read and verified: its header and this rank's block of particles.
struct LoadedCheckpoint {
  CheckpointInfo info;
  ParticleStore particles;
};

/// Bytes of a checkpoint of `particles` elements (state rows and metadata).
double checkpointBytes(int64_t particles);

/// Writes the checkpoints of one run.
class CheckpointWriter {
 public:
  /// `dir`: OUT/checkpoints (created by rank 0; stale `.tmp` files left by a
  /// killed run are removed). `keep` <= 0 keeps every checkpoint. Collective.
  /// Checkpoints later than `current_step` belong to a continuation this run
  /// replaces (their history rows are gone): they are removed, so that the
  /// folder's latest checkpoint is always one of this run.
  CheckpointWriter(std::string dir, int keep, const Communicator& comm, int64_t current_step = 0);

  /// Collective: writes the state of `sim` at its current step; returns the
  /// final path. If the file cannot be written (no room for it: checked
  /// first, or a write that fails) every rank throws OutputError together;
  /// the `.tmp` is removed and the earlier checkpoints stay.
  std::string write(Simulation& sim);

  int64_t written() const { return m_written; }
  /// Checkpoints later than the start step removed by the constructor (rank 0).
  int64_t removedLater() const { return m_removed_later; }
  int64_t lastStep() const { return m_last_step; }
  double seconds() const { return m_seconds; }  ///< wall time spent writing [s]
  double lastBytes() const { return m_last_bytes; }
  double lastSeconds() const { return m_last_seconds; }

  /// `ckpt_<step 12 digits>.h5`.
  static std::string fileName(int64_t step);
  /// True for a name fileName gives (a complete checkpoint's).
  static bool isFileName(const std::string& name);

 private:
  std::string m_dir;
  int m_keep;
  Communicator m_comm;
  int64_t m_written = 0, m_last_step = -1, m_removed_later = 0;
  double m_seconds = 0.0, m_last_bytes = 0.0, m_last_seconds = 0.0;
};

/// Complete checkpoints (`ckpt_<12 digits>.h5`, never `.tmp`) in `dir`, oldest first.
std::vector<std::string> listCheckpoints(const std::string& dir);

/// A checkpoint path as given on the command line: a file, or a folder (a
/// run's OUT or OUT/checkpoints) meaning its latest complete checkpoint.
/// Throws CheckpointError if there is none.
std::string resolveCheckpointPath(const std::string& path_or_dir);

/// The checkpoints a command-line argument offers, best first: a file is
/// itself (`*named_file` true); a folder gives its complete checkpoints,
/// newest first (a restart falls back to an older one that verifies).
/// Throws CheckpointError for a folder without any.
std::vector<std::string> checkpointCandidates(const std::string& path_or_dir, bool* named_file);

/// Collective: opens the checkpoint and reads everything but the particles.
/// Refuses (CheckpointError) a file that is missing, truncated, not HDF5,
/// of another format_version, or lacks a dataset. Every rank gets the same
/// result (rank 0 checks, then broadcasts).
CheckpointInfo readCheckpointInfo(const std::string& path, const Communicator& comm);

/// Refuses (CheckpointError) a checkpoint that cannot continue the case `c`
/// whose lattice has `particles` elements: another particle count always,
/// another configuration hash unless `force`.
void checkCheckpointFits(const CheckpointInfo& info, const Config& c, int64_t particles,
                         bool force);

/// Collective: reads this rank's block of gids [N r/P, N (r+1)/P) of every
/// particle dataset into `store` (owned = the block, no ghosts), and
/// verifies each dataset's checksum over all ranks: CheckpointError names
/// the first dataset that differs.
void readCheckpointParticles(const CheckpointInfo& info, const Communicator& comm,
                             ParticleStore& store);

/// Collective: readCheckpointInfo and readCheckpointParticles.
LoadedCheckpoint loadCheckpoint(const std::string& path, const Communicator& comm);

/// Collective, before Simulation::setup(): reads `info`'s particles into the
/// simulation and restores step, counters, pile and cuts.
void restoreCheckpoint(Simulation& sim, const CheckpointInfo& info);
/// The same from a checkpoint already loaded (its particles are moved in);
/// the step is `step` (the checkpoint's, unless a restart with another
/// time step renumbers it).
void restoreCheckpoint(Simulation& sim, LoadedCheckpoint& ck, int64_t step);

}  // namespace icedem
