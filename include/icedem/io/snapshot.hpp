#pragma once
/// \file snapshot.hpp
/// Particle snapshots for visualisation: every `output.snapshot_interval`
/// seconds of simulated time, `OUT/snapshots/snap_<index, 6 digits>.h5`
/// (schema in docs/output-format.md) with one row per global id, written
/// collectively by all ranks, and the XDMF index `OUT/snapshots.xdmf` (a
/// temporal collection of Polyvertex grids) that ParaView opens directly,
/// rewritten by rank 0 after each snapshot.
#include <cstdint>
#include <string>
#include <vector>

#include "icedem/comm/communicator.hpp"

namespace icedem {

class Simulation;

class SnapshotWriter {
 public:
  /// `out_dir` = OUT. Snapshots fall on steps that are multiples of
  /// round(snapshot_interval / dt) (index = step / that), so a restart
  /// continues the series; snapshots of a killed run later than the
  /// current time are removed and the index is rebuilt from the files.
  /// Collective.
  SnapshotWriter(std::string out_dir, const Simulation& sim);

  /// True when the current step is a snapshot step.
  bool due(const Simulation& sim) const;
  /// Collective: writes the snapshot of the current step and the index.
  void write(Simulation& sim);

  int64_t stepsPerSnapshot() const { return m_every; }
  int64_t written() const { return m_written; }
  double seconds() const { return m_seconds; }  ///< wall time spent writing [s]

  /// `snap_<index 6 digits>.h5`.
  static std::string fileName(int64_t index);
  /// True for a name fileName gives; then `*index` (if given) is its index.
  static bool isFileName(const std::string& name, int64_t* index = nullptr);

 private:
  struct Entry {
    int64_t index;
    double time;
    int64_t particles;
    bool vertex;  ///< connectivity in /vertex (ice.feed), else /gid
  };
  void writeIndex() const;

  std::string m_out, m_dir;
  Communicator m_comm;
  int64_t m_every = 1;
  std::vector<Entry> m_entries;  ///< rank 0: snapshots on disk, by index
  int64_t m_written = 0;
  double m_seconds = 0.0;
};

}  // namespace icedem
