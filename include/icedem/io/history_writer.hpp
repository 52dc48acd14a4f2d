#pragma once
/// \file history_writer.hpp
/// The load and vibration history (docs/output-format.md): one row per
/// sample, appended to extendible datasets; written by rank 0 only, flushed
/// every 256 rows and at least every kFlushSeconds of wall time, so a killed
/// run keeps what it had computed. A write that cannot be done (a full disk)
/// is never begun: each flush first checks the free space, and after a
/// failure the writer writes nothing more, so the rows already on disk stay
/// readable; the run stops on error() (OutputControl).
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace icedem {

/// One row of /history.
struct HistorySample {
  double time = 0, force_x = 0, force_y = 0, moment_z = 0;
  double pile_x = 0, pile_y = 0, pile_rotation = 0, pile_vx = 0, pile_vy = 0, pile_omega = 0;
  double ice_speed = 0, relative_velocity = 0;
  int64_t bond_failures = 0, bond_failures_total = 0, pile_contacts = 0;
  int64_t bond_failures_shear_total = 0, bond_failures_instant_total = 0;
  /// Elements in the domain, and fed and removed since the start (ice.feed, physics.md §10).
  int64_t particles = 0, particles_fed_total = 0, particles_removed_total = 0;
  double removed_mass_total = 0;  ///< [kg] of the removed elements
  /// [m/s] the fastest element at the sample, over all ranks (the run-time
  /// guard's value, physics.md §2.1): squeezed fragments, or an instability
  double max_element_speed = 0;
};

/// Root attributes of the history file.
struct HistoryAttributes {
  std::string version, config, case_name, failure_model;
  int64_t rank_count = 1, pile_fixed = 1, particles = 0, bonds = 0;
  double time_step = 0, sample_interval = 0, ice_speed = 0, ice_thickness = 0;
  double ice_compressive_strength = 0, pile_diameter = 0, pile_mass = 0, pile_stiffness = 0;
  double pile_damping_ratio = 0, pile_natural_frequency_hz = 0;
  double ice_lattice_thickness = 0, ice_mass_thickness = 0;  ///< the sheet's (physics.md 1)
};

/// The configuration (resolved TOML) stored in the history file at `path`;
/// empty when the file has none or cannot be read.
std::string storedHistoryConfig(const std::string& path);

class HistoryWriter {
 public:
  /// Wall time between flushes at most [s].
  static constexpr double kFlushSeconds = 2.0;
  /// Free space a flush leaves at least [bytes]: far more than a flush
  /// writes (a few chunks and their index), so HDF5 never meets a full disk.
  static constexpr double kReserveBytes = 1 << 20;

  /// Creates `path` (truncating), or with `resume_time` >= 0 opens it and
  /// drops the rows after resume_time (a restart continues without
  /// duplicated or missing samples). Throws std::runtime_error (one line:
  /// the file and the cause) if it cannot; a file it created is removed then.
  HistoryWriter(const std::string& path, const HistoryAttributes& attrs, double resume_time = -1.0);
  ~HistoryWriter();
  HistoryWriter(const HistoryWriter&) = delete;
  HistoryWriter& operator=(const HistoryWriter&) = delete;

  void append(const HistorySample& s);
  /// Writes buffered rows and flushes the file (nothing after a failure).
  void flush();
  int64_t rows() const { return m_rows + static_cast<int64_t>(m_buffer.size()); }
  /// Rows on disk.
  int64_t rowsWritten() const { return m_rows; }
  /// Time of the last row on disk [s] (-1: none).
  double lastTimeWritten() const { return m_last_time; }
  /// Why the history stopped being written; empty while it is fine.
  const std::string& error() const { return m_error; }

 private:
  void fail(const std::string& why);

  struct Impl;
  std::unique_ptr<Impl> m_impl;
  std::string m_path;
  std::vector<HistorySample> m_buffer;
  int64_t m_rows = 0;
  double m_last_time = -1.0;
  std::string m_error;
  std::chrono::steady_clock::time_point m_last_flush;
};

}  // namespace icedem
